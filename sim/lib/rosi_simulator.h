#pragma once
// The simulated RoSi: one range image of a World from a sensor pose, with the paper's beam
// geometry (range/range_image.h), gaussian range noise, dropouts and intensities.
//
// Ranges are float metres quantized to 1 mm (ScanNoise::range_quantum), not to the model's
// 10 mm range_resolution: a 10 mm step would add 10/sqrt(12) = 2.9 mm RMS on top of the
// 5 mm noise, and the wire carries uint16 millimetres anyway, so 1 mm survives transport.
#include <Eigen/Geometry>
#include <cstdint>

#include "range/range_image.h"
#include "world.h"

namespace comap::sim {

// Everything random about a scan except the range sigma, which is the model's range_noise.
struct ScanNoise {
  double range_quantum = 0.001;     // metres; 0 keeps exact float ranges
  double dropout = 0.002;           // probability of a lost return anywhere
  double grazing_dropout = 0.5;     // extra loss probability reached at 90 deg incidence
  double grazing_start_deg = 70.0;  // incidence above which grazing losses start
  double dark_dropout = 0.5;        // extra loss probability reached at reflectivity 0
  double dark_reflectivity = 0.15;  // reflectivity below which dark losses start
  double intensity_sigma = 2.0;     // intensity noise, counts

  // No dropouts, no quantization, no intensity noise (set the model's range_noise to 0 for
  // exact ranges).
  static ScanNoise none() { return {0.0, 0.0, 0.0, 70.0, 0.0, 0.15, 0.0}; }
};

// A full range image (model.rows x model.beams) from T_world_sensor. Rays with no surface
// within model.max_range, or lost to a dropout, have range 0 and intensity 0. Intensities
// (1..255 for returns) grow with reflectivity and cos(incidence) and fall off slowly with
// range. The result is a pure function of its arguments: the same seed gives the same image.
range::RangeImage simulate_scan(const World& world, const range::RosiModel& model,
                                const Eigen::Isometry3d& T_world_sensor, const ScanNoise& noise,
                                std::uint64_t seed);

// The noiseless intensity of a return (before noise and clamping to 1..255).
double return_intensity(double reflectivity, double cos_incidence, double range, double max_range);

}  // namespace comap::sim
