// MuJoCo process-wide set-up: error and warning handlers that throw instead of waiting for
// Enter and exiting, and loading a model from MJCF text through the virtual file system.
#pragma once

#include <mujoco/mujoco.h>

#include <stdexcept>
#include <string>

namespace vigo {

class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Install the handlers (idempotent). Called by everything that touches MuJoCo.
void installMujocoHandlers();

// Compile MJCF text; throws MujocoError with MuJoCo's message.
mjModel* loadModelFromString(const std::string& xml);

}  // namespace vigo
