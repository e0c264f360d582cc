#include "results/episode_result.h"

#include <stdexcept>

namespace vigo {

const char* outcomeName(Outcome o) {
  switch (o) {
    case Outcome::Success:
      return "success";
    case Outcome::Collision:
      return "collision";
    case Outcome::Freeze:
      return "freeze";
  }
  return "unknown";
}

Outcome outcomeFromName(const std::string& name) {
  if (name == "success") return Outcome::Success;
  if (name == "collision") return Outcome::Collision;
  if (name == "freeze") return Outcome::Freeze;
  throw std::invalid_argument("unknown outcome '" + name + "'");
}

const char* endEventName(EndEvent e) {
  switch (e) {
    case EndEvent::GoalReached:
      return "goal_reached";
    case EndEvent::StaticContact:
      return "static_contact";
    case EndEvent::MovingContact:
      return "moving_contact";
    case EndEvent::NoPathTimeout:
      return "no_path_timeout";
    case EndEvent::TimeLimit:
      return "time_limit";
  }
  return "unknown";
}

EndEvent endEventFromName(const std::string& name) {
  for (EndEvent e : {EndEvent::GoalReached, EndEvent::StaticContact, EndEvent::MovingContact,
                     EndEvent::NoPathTimeout, EndEvent::TimeLimit})
    if (name == endEventName(e)) return e;
  throw std::invalid_argument("unknown end event '" + name + "'");
}

}  // namespace vigo
