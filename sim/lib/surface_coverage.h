#pragma once
// How much of a world's true surface a team's scans have measured: the exploration
// benchmark's completeness, cheap enough to update after every scan.
//
// The surfaces are sampled on a lattice of `spacing` (World::for_each_surface_sample, buried
// parts dropped). A sample is covered once a scan point, placed at the scan's TRUE pose,
// lies within cover_radius of it: this measures where the robots looked, not how well the
// scans were registered (registration is scored by map_eval.h). The denominator is the
// samples some robot could measure at all: those a reference survey covers (full scans with
// no noise from stations on a lattice of every reachable position, reference_stations) joined
// with every sample a run covered. completeness = covered / that union. Samples nobody can
// see (a cabinet's top, the floor under a desk) count in neither.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "geometry/planar_pose.h"
#include "range/range_image.h"
#include "world.h"

namespace comap::sim {

struct CoverageOptions {
  double spacing = 0.1;       // metres between surface samples
  double cover_radius = 0.1;  // metres

  void validate() const;
};

class SurfaceCoverage {
 public:
  SurfaceCoverage(const World& world, const CoverageOptions& options = {});

  // Marks the samples within cover_radius of the points (world frame); returns how many
  // were newly covered.
  std::size_t cover(const std::vector<Eigen::Vector3f>& points);
  // Marks the samples the reference survey sees (the denominator).
  void add_reference(const std::vector<Eigen::Vector3f>& points);

  std::size_t num_samples() const { return covered_.size(); }
  std::size_t num_covered() const { return num_covered_; }
  std::size_t num_reference() const { return num_reference_; }
  // covered / (reference or covered), 0 when nothing can be seen.
  double completeness() const;
  // Forgets what the runs covered, keeps the reference (the next run of a benchmark).
  void reset_covered();

 private:
  template <typename Mark>
  void for_each_near(const std::vector<Eigen::Vector3f>& points, Mark&& mark);

  CoverageOptions options_;
  std::vector<Eigen::Vector3f> samples_;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<std::uint32_t> cell_start_, cell_items_;  // CSR over cells of cover_radius
  std::vector<std::uint8_t> covered_, reference_;
  std::size_t num_covered_ = 0, num_reference_ = 0, num_union_ = 0;
};

// Sensor poses of the reference survey: every robot position on a lattice of `spacing` that a
// body of robot_radius reaches from `start` (flood fill on a 0.1 m grid) looking along each
// of `headings` yaws, the sensor mounted at T_robot_sensor.
std::vector<Eigen::Isometry3d> reference_stations(const World& world, const Eigen::Vector2d& start,
                                                  double robot_radius, double spacing, int headings,
                                                  const Eigen::Isometry3d& T_robot_sensor);

// Runs the survey into coverage's reference: one noiseless scan of `model` per station.
void survey_reference(SurfaceCoverage& coverage, const World& world,
                      const std::vector<Eigen::Isometry3d>& stations,
                      const range::RosiModel& model);

}  // namespace comap::sim
