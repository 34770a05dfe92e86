#pragma once
// The measurement of one region of the segmentation (range_region_growing.h): the side view
// rotated to the front, what Algorithm 2 then compares with the models (model_fit.h).
//
// Plane. The region's points get a least-squares plane (about their centroid), its normal
// turned towards the sensor; rms is the points' distance from it, tilt the normal's angle
// from level. The view angle is the angle between that normal and the direction from the
// region's centre to the sensor.
//
// Frame. The region is measured in the plane's own frame: v is the world's up projected into
// the plane (any in-plane axis for a level plane), u = v x n is "right" as seen from the
// sensor.
//
// Edges. Each edge (left, right, bottom, top) is the median, over the region's boundary
// returns near that side (within twice the median boundary step of the region's extreme
// return on that side), of the midpoint between the boundary return and the point where its
// outside neighbour's beam meets the plane (a sub-sample estimate: the true edge lies
// between the two). With fewer than 3 such returns the extreme return is the edge. Not
// edges, and skipped: a one-return hole, a boundary against a nearer surface (an occluder),
// against a return that neither colour nor intensity can test, and a beam that grazes or
// misses the plane.
//
// Surroundings, for flush models (a door set into its wall). Of the returns just outside the
// left, right and top edges, how many lie (with the return beyond each, as an edge return
// blended with the background may be on the feature itself) within flush_tolerance of the
// plane. The bottom may stand on the floor and is not counted.
//
// Fill. Of the beams that meet the plane inside the measured rectangle (within the region's
// rows and columns), the share that hits the region: a door frame alone, a ring, covers
// little of its rectangle.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "feature_extraction_options.h"
#include "feature_model.h"
#include "range_region_growing.h"

namespace comap::slave {

// One region in its plane frame (sensor coordinates).
struct RegionMeasurement {
  Eigen::Vector3d n, u, v;  // plane normal (towards the sensor), right, up
  Eigen::Vector3d centroid;
  double left = 0, right = 0, bottom = 0, top = 0;  // edges in (u, v) about the centroid
  double rms = 0.0;
  double sin_tilt = 0.0;  // |n . up|
  double view_angle = 0.0;
  double distance = 0.0;
  int edges_observed = 0;
  double fill = 1.0;                   // share of the beams into the rectangle that hit the region
  int around[4] = {0, 0, 0, 0};        // returns just outside each edge (the bottom unused)
  int around_flush[4] = {0, 0, 0, 0};  // of which in the region's plane
  RobustColour colour;                 // mean of its coloured core returns
  std::array<std::uint8_t, 3> mean_rgb{0, 0, 0};

  double width() const { return right - left; }
  double height() const { return top - bottom; }
  Eigen::Vector3d at(double a, double b) const { return centroid + a * u + b * v; }
  Eigen::Vector3d centre() const { return at(0.5 * (left + right), 0.5 * (bottom + top)); }
};

// Measures the regions of one image, keeping its working memory from region to region.
class RegionMeasurer {
 public:
  RegionMeasurer(const TexturedReturns& returns, const RangeRegions& regions,
                 const FeatureExtractionOptions& options);

  // Plane, frame, edges, view angle, distance and surroundings of region `id` (not dropped);
  // `up` is the world's up in the sensor frame. The fill stays 1.
  RegionMeasurement measure(int id, const Eigen::Vector3d& up);
  // The fill of region `id` as measured.
  double fill(int id, const RegionMeasurement& m) const;

 private:
  void fit_plane(const RangeRegion& region, const Eigen::Vector3d& up, RegionMeasurement& s) const;
  void find_extremes(const RangeRegion& region, const RegionMeasurement& s,
                     double extreme[4]) const;
  void collect_boundary(int id, const RegionMeasurement& s);
  void place_edges(const double extreme[4], RegionMeasurement& s);

  const TexturedReturns& returns_;
  const RangeRegions& regions_;
  const FeatureExtractionOptions& options_;
  // Boundary pairs by side (left, right, bottom, top): the midpoint, the boundary return's
  // own coordinate, and whether the outside return lies in the plane (1), off it (0) or is
  // missing (-1).
  std::vector<double> sides_[4], inner_[4];
  std::vector<int> flat_[4];  // not a char type, whose stores would alias everything
  std::vector<double> lengths_, near_;
};

}  // namespace comap::slave
