#pragma once
// The slave in simulation: its camera image rendered by the sim, and the scan it takes at a
// station (simulated RoSi, then the slave's own processing).
#include <opencv2/core.hpp>

#include "scan/scan_record.h"
#include "scan_processor.h"
#include "scenario.h"
#include "world.h"

namespace comap::sim {

cv::Mat simulate_camera_image(const World& world, const slave::SlaveCamera& camera,
                              const Eigen::Isometry3d& T_world_sensor, std::uint64_t seed);

// The scan `robot` takes at `station`, stamped `start` + the station's offset, with the
// logged pose estimate, processed as a slave does (camera texture and features when
// with_camera, mesh recipe always).
scan::ScanRecord simulate_station_scan(const Scenario& scenario, const World& world,
                                       const RobotSpec& robot, const Station& station,
                                       std::uint32_t seq, Stamp start,
                                       slave::ScanProcessor& processor, bool with_camera = true);

}  // namespace comap::sim
