#include "scan_processor.h"

namespace comap::slave {

SlaveCamera SlaveCamera::above_scanner() {
  SlaveCamera camera;
  Eigen::Matrix3d R;  // columns: camera x, y, z in sensor coordinates
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = -Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitX();
  camera.T_sensor_camera.linear() = R;
  camera.T_sensor_camera.translation() = Eigen::Vector3d(0.0, 0.0, 0.10);
  return camera;
}

ScanProcessor::ScanProcessor(std::vector<FeatureModel> models, const SlaveCamera& camera,
                             const ScanProcessorOptions& options)
    : camera_(camera),
      options_(options),
      texturer_(camera.intrinsics, camera.T_sensor_camera.inverse()),
      extractor_(std::move(models)) {}

ProcessedScan ScanProcessor::process(scan::ScanRecord& scan, const cv::Mat* camera_image) {
  ProcessedScan out;
  scan.mesh_recipe = options_.mesh;
  if (!camera_image) return out;
  out.texture = texturer_.texture(scan.image, *camera_image);
  out.extraction = extractor_.extract(scan.image, scan.T_world_sensor());
  scan.features = out.extraction.features;
  if (options_.texture_only_features) keep_feature_texture(out.extraction, scan.image);
  return out;
}

}  // namespace comap::slave
