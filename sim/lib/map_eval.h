#pragma once
// How good is a 3D map of a simulated world: accuracy of its points against the true
// surfaces, completeness against what the scan stations could see, and the map's offset.
//
// Offset: the translation t that best moves the map onto the true surfaces, point to plane.
// Each map point p within cover_radius of a surface has the signed distance s(p) (positive
// in free space, negative inside a solid, below the floor or above the ceiling) and the
// surface normal n = grad s (central differences, 0.1 mm). A map shifted by t from the truth
// has s(p) = n . t, so t = (sum n n^T)^-1 sum s n over up to offset_points points (evenly
// strided). A map of unbiased scans has t ~ 0; a map shifted by 1 cm has |t| ~ 1 cm even when
// its RMS barely moves (only the surfaces facing the shift see it). Only meaningful when the
// map sees surfaces of all three directions: offset_valid needs the least eigenvalue of
// sum n n^T to be offset_min_facing (100 points facing that direction: with 5 mm of noise,
// 0.5 mm of standard error).
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "range/range_image.h"
#include "world.h"

namespace comap::sim {

struct MapEvalOptions {
  double sample_spacing = 0.02;         // world surface samples, metres
  double cover_radius = 0.05;           // a sample is covered by a map point within this distance
  double visibility_tolerance = 0.005;  // a ray may stop this short of a sample and still see it
  std::size_t offset_points = 50000;    // map points used for the offset (strided)
  double offset_min_facing = 100.0;     // the least eigenvalue of sum n n^T for a valid offset
};

struct MapQuality {
  std::size_t num_map_points = 0;
  double rms = 0.0;  // RMS distance from map points to the nearest true surface, metres
  double p95 = 0.0;  // 95th percentile of that distance
  double max = 0.0;
  std::size_t num_samples = 0;          // world surface samples
  std::size_t num_visible = 0;          // samples some station could see
  std::size_t num_covered = 0;          // samples with a map point within cover_radius
  std::size_t num_covered_visible = 0;  // visible samples that are covered
  double completeness_visible = 0.0;    // num_covered_visible / num_visible
  double completeness_world = 0.0;      // num_covered / num_samples
  // The band about the true surfaces that holds 95 % of the map points: 2 x p95, metres.
  double wall_thickness_p95 = 0.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // metres, see above
  std::size_t num_offset_points = 0;
  bool offset_valid = false;
};

// A sample is visible from a station when it lies inside the RoSi cone (fan half-angle
// about the optical axis, over the rotation range), within max_range, faces the sensor and
// the ray to it is unobstructed.
MapQuality evaluate_map(const std::vector<Eigen::Vector3f>& map_points, const World& world,
                        const std::vector<Eigen::Isometry3d>& T_world_sensor_stations,
                        const range::RosiModel& model, const MapEvalOptions& options = {});

// True when a RoSi at T_world_sensor could measure the world point p on a surface with
// outward normal n (the visibility test of evaluate_map).
bool station_sees(const World& world, const Eigen::Isometry3d& T_world_sensor,
                  const range::RosiModel& model, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                  double tolerance = 0.005);

}  // namespace comap::sim
