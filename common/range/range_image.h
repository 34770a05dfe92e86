#pragma once
// A RoSi range image: rows are 2D scan lines taken at rotation angle phi, columns are the
// beams of the fan at angle theta. Ranges are metres, 0 marks a missing return.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace comap::range {

struct RangeImage {
  int rows = 0;
  int cols = 0;
  std::vector<float> beam_angles;         // theta per column, rad
  std::vector<float> row_angles;          // phi per row, rad
  std::vector<float> ranges;              // rows*cols, row-major, metres, 0 = no return
  std::vector<std::uint8_t> intensities;  // empty or rows*cols
  // Texture from the slave's camera projected onto the image: empty, or rows*cols RGB
  // triples plus a rows*cols mask (1 = the camera saw this return, 0 = intensity only).
  std::vector<std::uint8_t> colours_rgb;
  std::vector<std::uint8_t> colour_seen;

  float range(int row, int col) const { return ranges[static_cast<std::size_t>(row) * cols + col]; }
  std::size_t size() const { return ranges.size(); }
  // Sizes agree with rows x cols; intensities and colours are absent or complete.
  bool is_consistent() const;
};

// The paper's beam geometry in the sensor frame (x = optical axis):
// x = r cos(theta), y = r sin(theta) cos(phi), z = r sin(theta) sin(phi).
inline Eigen::Vector3f beam_point(float r, float theta, float phi) {
  const float s = std::sin(theta);
  return {r * std::cos(theta), r * s * std::cos(phi), r * s * std::sin(phi)};
}

// Parameters of a RoSi sensor (defaults: SICK LMS 200 turned at 30 deg/s, docs/architecture.md).
struct RosiModel {
  int beams = 400;
  double fan_degrees = 100.0;  // 400 beams at 0.25 deg
  int rows = 120;              // a half turn in 6 s at 20 lines/s
  double rotation_degrees = 180.0;
  double max_range = 8.0;          // indoor working range, metres
  double range_noise = 0.005;      // 1 sigma, metres
  double range_resolution = 0.01;  // metres

  // An image of this model's shape with its beam and row angles filled and no returns.
  RangeImage empty_image() const;
};

// Every valid return as a point in the sensor frame, in row-major order. When
// intensities_out is given it receives the intensity of each returned point (empty when the
// image has none).
std::vector<Eigen::Vector3f> to_points(const RangeImage& image,
                                       std::vector<std::uint8_t>* intensities_out = nullptr);

}  // namespace comap::range
