#include "scan_processor.h"

#include "camera/optical_frame.h"

namespace comap::slave {

SlaveCamera SlaveCamera::above_scanner() {
  SlaveCamera camera;
  camera.T_sensor_camera.linear() = camera::R_body_optical();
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
