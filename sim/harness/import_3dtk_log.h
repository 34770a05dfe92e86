#pragma once
// A 3DTK scan directory as a scan log the slaves replay (comap-slave --replay): every
// `scanNNN.3d` with its `scanNNN.pose`, in number order, becomes one scan of `robot_id`
// (seq = position in that order, not NNN), imported by slave/lib/import_3dtk.h:
//   image, T_robot_sensor   the fitted fan geometry of the .3d points
//   T_world_robot           the .pose (3DTK's odometry; its .frames registration is not used)
//   stamp                   `epoch_ns` + seq * `scan_interval` (3DTK has no stamps)
//   features, texture       none (no camera image); the mesh recipe of the slave's processor
// The log is written under LOG.partial, renamed when complete, removed on an error. Throws
// slave::Import3dtkError naming the file for a bad scan, a missing .pose or no scans at all.
#include <cstdint>
#include <string>
#include <vector>

#include "scan_processor.h"

namespace comap::sim {

struct Import3dtkLogOptions {
  std::string robot_id = "3dtk";
  std::int64_t epoch_ns = 0;
  double scan_interval = 1.0;  // seconds between consecutive stamps
};

struct Imported3dtkScan {
  std::string source;  // the .3d file
  int rows = 0, cols = 0;
  std::size_t valid_points = 0;
  double fit_rms_m = 0.0;  // the beam model against the file's points
};

// The scanNNN.3d files of `dir`, sorted by NNN.
std::vector<std::string> list_3dtk_scans(const std::string& dir);

std::vector<Imported3dtkScan> import_3dtk_log(const std::string& dir, const std::string& log_path,
                                              slave::ScanProcessor& processor,
                                              const Import3dtkLogOptions& options = {});

}  // namespace comap::sim
