#pragma once
// The slave camera's image in simulation: the sim renderer seen from the camera's mount.
#include <opencv2/core.hpp>

#include "scan_processor.h"
#include "world.h"

namespace comap::slave {

cv::Mat simulate_camera_image(const sim::World& world, const SlaveCamera& camera,
                              const Eigen::Isometry3d& T_world_sensor, std::uint64_t seed);

}  // namespace comap::slave
