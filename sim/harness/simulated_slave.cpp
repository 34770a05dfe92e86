#include "simulated_slave.h"

#include "camera_renderer.h"
#include "rosi_simulator.h"

namespace comap::sim {

cv::Mat simulate_camera_image(const World& world, const slave::SlaveCamera& camera,
                              const Eigen::Isometry3d& T_world_sensor, std::uint64_t seed) {
  return render_image(world, camera.intrinsics, T_world_sensor * camera.T_sensor_camera,
                      RenderOptions{}, seed);
}

scan::ScanRecord simulate_station_scan(const Scenario& scenario, const World& world,
                                       const RobotSpec& robot, const Station& station,
                                       std::uint32_t seq, Stamp start,
                                       slave::ScanProcessor& processor, bool with_camera) {
  scan::ScanRecord record;
  record.robot_id = robot.id;
  record.seq = seq;
  record.stamp = start + station.stamp_offset;
  record.T_world_robot = station.T_world_robot_estimate;
  if (station.pose_covariance) record.pose_covariance = *station.pose_covariance;
  record.T_robot_sensor = robot.T_robot_sensor;
  const Eigen::Isometry3d T_world_sensor = station.T_world_robot * robot.T_robot_sensor;
  record.image =
      simulate_scan(world, scenario.rosi, T_world_sensor, scenario.scan_noise, station.scan_seed);
  if (!with_camera) {
    processor.process(record, nullptr);
    return record;
  }
  const cv::Mat image =
      simulate_camera_image(world, processor.camera(), T_world_sensor, station.scan_seed);
  processor.process(record, &image);
  return record;
}

}  // namespace comap::sim
