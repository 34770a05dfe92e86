#include "simulated_camera.h"

#include "camera_renderer.h"

namespace comap::slave {

cv::Mat simulate_camera_image(const sim::World& world, const SlaveCamera& camera,
                              const Eigen::Isometry3d& T_world_sensor, std::uint64_t seed) {
  sim::PinholeCamera pinhole;
  pinhole.width = camera.intrinsics.width;
  pinhole.height = camera.intrinsics.height;
  pinhole.fx = camera.intrinsics.fx;
  pinhole.fy = camera.intrinsics.fy;
  pinhole.cx = camera.intrinsics.cx;
  pinhole.cy = camera.intrinsics.cy;
  return sim::render_image(world, pinhole, T_world_sensor * camera.T_sensor_camera,
                           sim::RenderOptions{}, seed);
}

}  // namespace comap::slave
