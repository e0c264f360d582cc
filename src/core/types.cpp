#include "core/types.h"

#include <cmath>

namespace vigo {

double VehicleState::yaw() const {
  const Mat3 r = attitude.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

}  // namespace vigo
