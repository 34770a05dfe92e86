#pragma once
// A landmark map (what comap-query landmarks prints) scored against the world's doors and
// extinguishers, the truth this evaluation uses: each true landmark is matched to the nearest
// found landmark of its class within `gate` metres (a door counts from either face of its
// leaf), each found landmark at most once. Per class: truths, found, matched, missed,
// false positives and the centre errors of the matches.
#include <nlohmann/json.hpp>

#include "world.h"

namespace comap::sim {

// `found` is a JSON array of landmarks with "class", "position" [x, y, z] and "id"; throws
// std::invalid_argument when it is not.
nlohmann::json score_landmark_map(const nlohmann::json& found, const World& world, double gate);

}  // namespace comap::sim
