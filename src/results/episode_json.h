// Lossless JSON form of the failure facts (NaN = never is null), for `vigo episode`, the
// batch's worker-to-parent lines and `vigo failures --format json`.
#pragma once

#include <nlohmann/json.hpp>

#include "results/episode_result.h"

namespace vigo {

// factsFromJson throws nlohmann::json::exception on a malformed object, std::invalid_argument
// on an unknown end event.
nlohmann::ordered_json factsToJson(const EpisodeFacts& facts);
EpisodeFacts factsFromJson(const nlohmann::json& j);

}  // namespace vigo
