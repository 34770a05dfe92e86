#pragma once
// What a slave does to each scan before sending it (docs/architecture.md, "One scan's walk"):
// texture it from the camera, extract its geometric features (Alg. 1/2) anchored in the world with
// the pose estimate, texture only the accepted regions, and record how it meshes the scan so the
// master can rebuild that mesh exactly.
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "feature_extraction.h"
#include "feature_model.h"
#include "range/row_triangulation.h"
#include "range_texture.h"
#include "scan/scan_record.h"

namespace comap::slave {

// The slave's camera: intrinsics and where it sits on the scanner.
struct SlaveCamera {
  camera::PinholeCamera intrinsics;
  Eigen::Isometry3d T_sensor_camera = Eigen::Isometry3d::Identity();
  // 10 cm above the scanner, looking along its optical axis (sensor x = camera z, sensor
  // y = -camera x, sensor z = -camera y).
  static SlaveCamera above_scanner();
};

struct ScanProcessorOptions {
  bool texture_only_features = true;  // the paper: texture only the accepted regions
  range::TriangulationOptions mesh;
};

struct ProcessedScan {
  TextureStats texture;
  FeatureExtraction extraction;
};

class ScanProcessor {
 public:
  ScanProcessor(std::vector<FeatureModel> models, const SlaveCamera& camera,
                const ScanProcessorOptions& options = {});
  // camera_image: CV_8UC3 BGR of the camera's size, or nullptr when the slave has no image
  // for this scan (then no texture and no features; the scan keeps its intensities).
  ProcessedScan process(scan::ScanRecord& scan, const cv::Mat* camera_image);
  const SlaveCamera& camera() const { return camera_; }

 private:
  SlaveCamera camera_;
  ScanProcessorOptions options_;
  RangeTexturer texturer_;
  FeatureExtractor extractor_;
};

}  // namespace comap::slave
