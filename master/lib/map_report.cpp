#include "map_report.h"

namespace comap::master {

nlohmann::json map_stats(const map::VoxelMap& map,
                         const std::map<std::string, std::uint64_t>& scans_per_robot,
                         const std::map<std::string, std::uint64_t>& rejections) {
  std::uint64_t scans = 0;
  for (const auto& [robot, n] : scans_per_robot) scans += n;
  std::uint64_t rejected = 0;
  for (const auto& [reason, n] : rejections) rejected += n;
  nlohmann::json bounds = nullptr;
  if (!map.empty()) {
    const auto box = map.bounds();
    bounds = {{"min", {box.min().x(), box.min().y(), box.min().z()}},
              {"max", {box.max().x(), box.max().y(), box.max().z()}}};
  }
  return {{"scans", scans},
          {"robots", scans_per_robot.size()},
          {"scans_per_robot", scans_per_robot},
          {"points", map.points_inserted()},
          {"voxels", map.size()},
          {"voxel_size", map.voxel_size()},
          {"bounds", bounds},
          {"rejected", rejected},
          {"rejected_by_reason", rejections}};
}

}  // namespace comap::master
