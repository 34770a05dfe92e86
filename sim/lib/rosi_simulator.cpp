#include "rosi_simulator.h"

#include <algorithm>
#include <cmath>

#include "random.h"

namespace comap::sim {

double return_intensity(double reflectivity, double cos_incidence, double range, double max_range) {
  // Mostly Lambertian with a floor (a real remission channel never reaches zero on a
  // return), and a mild range fall-off: two thirds of the near value at max_range.
  const double incidence = 0.25 + 0.75 * std::clamp(cos_incidence, 0.0, 1.0);
  const double q = max_range > 0.0 ? range / max_range : 0.0;
  return 255.0 * std::clamp(reflectivity, 0.0, 1.0) * incidence / (1.0 + 0.5 * q * q);
}

range::RangeImage simulate_scan(const World& world, const range::RosiModel& model,
                                const Eigen::Isometry3d& T_world_sensor, const ScanNoise& noise,
                                std::uint64_t seed) {
  range::RangeImage image = model.empty_image();
  image.intensities.assign(image.size(), 0);
  const Eigen::Matrix3d R = T_world_sensor.linear();
  const Eigen::Vector3d origin = T_world_sensor.translation();
  const Eigen::Vector3d axis = R.col(0);  // optical axis in the world
  const double max_range = model.max_range;
  const double sigma = model.range_noise;
  const double cos_grazing = std::cos(noise.grazing_start_deg * M_PI / 180.0);

  std::vector<double> cos_theta(image.cols), sin_theta(image.cols);
  for (int c = 0; c < image.cols; ++c) {
    cos_theta[c] = std::cos(static_cast<double>(image.beam_angles[c]));
    sin_theta[c] = std::sin(static_cast<double>(image.beam_angles[c]));
  }

  for (int r = 0; r < image.rows; ++r) {
    const double phi = image.row_angles[r];
    // The fan's lateral direction on this row: sensor (0, cos phi, sin phi) in the world.
    const Eigen::Vector3d lateral = R.col(1) * std::cos(phi) + R.col(2) * std::sin(phi);
    for (int c = 0; c < image.cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * image.cols + c;
      const Eigen::Vector3d dir = axis * cos_theta[c] + lateral * sin_theta[c];
      const std::optional<Hit> hit = world.raycast(origin, dir, max_range);
      if (!hit) continue;

      Rng rng(derive_seed(seed, i));
      const double cos_inc = std::abs(hit->normal.dot(dir));
      double keep = 1.0 - noise.dropout;
      if (noise.grazing_dropout > 0.0 && cos_inc < cos_grazing) {
        const double incidence = std::acos(cos_inc);
        const double start = noise.grazing_start_deg * M_PI / 180.0;
        const double s = std::clamp((incidence - start) / (M_PI / 2 - start), 0.0, 1.0);
        keep *= 1.0 - noise.grazing_dropout * s * s;
      }
      if (noise.dark_dropout > 0.0 && hit->reflectivity < noise.dark_reflectivity) {
        const double s = (noise.dark_reflectivity - hit->reflectivity) / noise.dark_reflectivity;
        keep *= 1.0 - noise.dark_dropout * s;
      }
      const double u_drop = rng.uniform();
      const double n_range = rng.normal();
      const double n_intensity = rng.normal();
      if (u_drop > keep) continue;

      double d = hit->distance + sigma * n_range;
      if (noise.range_quantum > 0.0) d = std::round(d / noise.range_quantum) * noise.range_quantum;
      if (!(d > 0.0) || d > max_range) continue;
      image.ranges[i] = static_cast<float>(d);

      const double value = return_intensity(hit->reflectivity, cos_inc, hit->distance, max_range) +
                           noise.intensity_sigma * n_intensity;
      image.intensities[i] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 1L, 255L));
    }
  }
  return image;
}

}  // namespace comap::sim
