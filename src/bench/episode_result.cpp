#include "bench/episode_result.h"

#include <stdexcept>

namespace vigo {

const char* outcomeName(Outcome o) {
  switch (o) {
    case Outcome::Success: return "success";
    case Outcome::Collision: return "collision";
    case Outcome::Freeze: return "freeze";
  }
  return "unknown";
}

Outcome outcomeFromName(const std::string& name) {
  if (name == "success") return Outcome::Success;
  if (name == "collision") return Outcome::Collision;
  if (name == "freeze") return Outcome::Freeze;
  throw std::invalid_argument("unknown outcome '" + name + "'");
}

}  // namespace vigo
