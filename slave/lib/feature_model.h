#pragma once
// The stored feature models of the learning phase: what a door, a fire extinguisher, ...
// looks like to the slave (size, colour, proportions, where it may be accepted).
//
// Colour space. Camera colours change with the light; their chromaticity much less. A colour
// is compared as (r, g) chromaticity, (R + k, G + k) / (R + G + B + 3k) with k = 3 (so dark,
// noisy pixels tend to neutral grey), plus brightness (R + G + B) / 3 compared as a log
// ratio: a region matches a model when its mean chromaticity is within chroma_tolerance
// (Euclidean, in chromaticity units) of the model's and |ln(brightness / model brightness)|
// is at most brightness_tolerance.
//
// File format (YAML, every key checked; errors are `file:line:col: message`):
//   models:
//     - name: door-red            # unique
//       class: door               # the feature class the model detects
//       size: [0.90, 2.05]        # width, height of the front face, metres
//       colour: [180, 30, 35]     # mean RGB under neutral light
//       # optional, defaults shown:
//       size_tolerance: [0.10, 0.10]   # accepted |measured - size|, metres
//       ratio_threshold: 0.15          # accepted |(h/w) / (H/W) - 1|
//       chroma_tolerance: 0.06
//       brightness_tolerance: 0.7      # ln ratio: 0.7 = a factor of 2
//       distance: [2.0, 8.0]           # accepted sensor-to-centre distance, metres
//       max_plane_rms: 0.02            # flatness of the region's points about their plane, m
//       upright: true                  # stands vertical, taller than wide
//       flush: false                   # set into a wall: the surface around lies in its plane
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace comap::slave {

// Lighting-robust colour coordinates (see above).
struct RobustColour {
  float r = 1.0f / 3.0f;  // chromaticity
  float g = 1.0f / 3.0f;
  float brightness = 0.0f;  // (R + G + B) / 3, 0..255
};

inline RobustColour robust_colour(float red, float green, float blue) {
  constexpr float k = 3.0f;
  const float sum = red + green + blue + 3.0f * k;
  return {(red + k) / sum, (green + k) / sum, (red + green + blue) / 3.0f};
}

inline float chroma_distance(const RobustColour& a, const RobustColour& b) {
  const float dr = a.r - b.r, dg = a.g - b.g;
  return std::sqrt(dr * dr + dg * dg);
}

// |ln(a / b)| of the brightnesses, with a floor of 1 count.
float brightness_log_ratio(const RobustColour& a, const RobustColour& b);

struct FeatureModel {
  std::string name;
  std::string feature_class;
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  // width, height, metres
  Eigen::Vector2d size_tolerance{0.10, 0.10};
  double ratio_threshold = 0.15;
  std::array<std::uint8_t, 3> colour{0, 0, 0};  // RGB
  double chroma_tolerance = 0.06;
  double brightness_tolerance = 0.7;
  double min_distance = 2.0;
  double max_distance = 8.0;
  double max_plane_rms = 0.02;
  bool upright = true;
  bool flush = false;

  RobustColour robust() const { return robust_colour(colour[0], colour[1], colour[2]); }
  bool colour_matches(const RobustColour& c) const;
};

// Parses a models file's text, naming `source_name` in errors; throws config::ConfigError
// (common/config/yaml_fields.h) for a syntax error, an unknown or missing key, a bad value (sizes
// not positive, a tolerance not below its size, distance min >= max, colour outside 0..255)
// or a duplicate model name.
std::vector<FeatureModel> parse_feature_models(const std::string& yaml_text,
                                               const std::string& source_name);
// Reads and parses a file (the one file-reading helper; the extraction itself does no I/O).
std::vector<FeatureModel> load_feature_models(const std::string& path);

}  // namespace comap::slave
