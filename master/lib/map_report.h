#pragma once
// What `comap-query stats` shows: the fused map's size and extent, scans per robot and the
// rejected scans by reason.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "map/voxel_map.h"

namespace comap::master {

nlohmann::json map_stats(const map::VoxelMap& map,
                         const std::map<std::string, std::uint64_t>& scans_per_robot,
                         const std::map<std::string, std::uint64_t>& rejections);

}  // namespace comap::master
