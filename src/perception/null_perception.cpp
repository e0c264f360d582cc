#include "perception/null_perception.h"

namespace vigo {

std::unique_ptr<Perception> makeNullPerception(const Box3& world_bounds) {
  return std::make_unique<NullPerception>(world_bounds);
}

}  // namespace vigo
