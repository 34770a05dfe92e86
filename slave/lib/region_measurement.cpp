#include "region_measurement.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "point_moments.h"

namespace comap::slave {
namespace {

double median(std::vector<double>& v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + mid));
  return m;
}

}  // namespace

RegionMeasurer::RegionMeasurer(const TexturedReturns& returns, const RangeRegions& regions,
                               const FeatureExtractionOptions& options)
    : returns_(returns), regions_(regions), options_(options) {}

RegionMeasurement RegionMeasurer::measure(int id, const Eigen::Vector3d& up) {
  const RangeRegion& region = regions_.regions[id];
  RegionMeasurement s;
  fit_plane(region, up, s);
  double extreme[4];  // the region's own returns: a_min, a_max, b_min, b_max
  find_extremes(region, s, extreme);
  collect_boundary(id, s);
  place_edges(extreme, s);
  const Eigen::Vector3d centre = s.centre();
  s.distance = centre.norm();
  s.view_angle = std::acos(std::clamp(-s.n.dot(centre) / std::max(s.distance, 1e-9), -1.0, 1.0));
  return s;
}

// Centroid, mean colour, plane (normal towards the sensor, rms, tilt) and plane frame.
void RegionMeasurer::fit_plane(const RangeRegion& region, const Eigen::Vector3d& up,
                               RegionMeasurement& s) const {
  const std::vector<int>& order = regions_.order;
  const std::vector<Eigen::Vector3f>& points = returns_.points;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d rgb_sum = Eigen::Vector3d::Zero();
  double cr = 0, cg = 0, cb = 0;
  for (int q = region.begin; q < region.end; ++q) {
    const int i = order[q];
    sum += points[i].cast<double>();
    if (!regions_.core[i]) continue;
    const std::uint8_t* rgb = &returns_.image.colours_rgb[3 * static_cast<std::size_t>(i)];
    rgb_sum += Eigen::Vector3d(rgb[0], rgb[1], rgb[2]);
    cr += returns_.colour[i].r;
    cg += returns_.colour[i].g;
    cb += returns_.colour[i].brightness;
  }
  s.centroid = sum / region.size();
  const double nc = region.coloured;
  s.colour = {static_cast<float>(cr / nc), static_cast<float>(cg / nc),
              static_cast<float>(cb / nc)};
  for (int ch = 0; ch < 3; ++ch)
    s.mean_rgb[ch] = static_cast<std::uint8_t>(std::lround(rgb_sum[ch] / nc));
  PointMoments about_centroid;  // centred first: no cancellation in the covariance
  const Eigen::Vector3f c0 = s.centroid.cast<float>();
  for (int q = region.begin; q < region.end; ++q) about_centroid.add(points[order[q]] - c0);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(about_centroid.covariance());
  s.n = eig.eigenvectors().col(0);
  if (s.n.dot(s.centroid) > 0.0) s.n = -s.n;
  s.rms = std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
  s.sin_tilt = std::abs(s.n.dot(up));
  s.v = up - up.dot(s.n) * s.n;
  if (s.v.norm() < 1e-3) s.v = s.n.unitOrthogonal();  // a level plane: any in-plane axis
  s.v.normalize();
  s.u = s.v.cross(s.n);
}

// Extremes of the region's own returns in the plane frame.
void RegionMeasurer::find_extremes(const RangeRegion& region, const RegionMeasurement& s,
                                   double extreme[4]) const {
  double a_min = 1e30, a_max = -1e30, b_min = 1e30, b_max = -1e30;
  for (int q = region.begin; q < region.end; ++q) {
    const Eigen::Vector3d d = returns_.points[regions_.order[q]].cast<double>() - s.centroid;
    const double a = d.dot(s.u), b = d.dot(s.v);
    a_min = std::min(a_min, a);
    a_max = std::max(a_max, a);
    b_min = std::min(b_min, b);
    b_max = std::max(b_max, b);
  }
  extreme[0] = a_min;
  extreme[1] = a_max;
  extreme[2] = b_min;
  extreme[3] = b_max;
}

// Boundary pairs: a return of the region and where its outside neighbour's beam meets the
// plane; the edge lies between the two.
void RegionMeasurer::collect_boundary(int id, const RegionMeasurement& s) {
  for (auto& v : sides_) v.clear();
  for (auto& v : inner_) v.clear();
  for (auto& v : flat_) v.clear();
  lengths_.clear();
  // Local copies (registers) of what the loop reads: the pushes below would otherwise
  // reload them.
  const range::BeamGridView grid = returns_.grid.view();
  const std::int32_t* label = regions_.label.data();
  const std::uint8_t* valid = returns_.valid.data();
  const std::uint8_t* seen = returns_.seen.data();
  const Eigen::Vector3f* points = returns_.points.data();
  const float* ranges = returns_.image.ranges.data();
  const range::EdgeContinuity continuity = returns_.continuity;
  const bool with_intensity = returns_.with_intensity;
  const double flush_tolerance = options_.flush_tolerance;
  const Eigen::Vector3d n = s.n, u = s.u, v = s.v, centroid = s.centroid;
  const int cols = grid.cols;
  const RangeRegion& region = regions_.regions[id];
  const double plane_d = n.dot(centroid);  // < 0: the plane faces the sensor
  // Flush: the outside return and the one beyond it (an edge return blended with the
  // background may be on the feature itself) lie in the plane.
  auto on_plane = [&](int k) {
    return std::abs(n.dot(points[k].cast<double>()) - plane_d) <= flush_tolerance;
  };
  range::BeamGridView::Neighbour nb[range::BeamGridView::kMaxNeighbours];
  for (int q = region.begin; q < region.end; ++q) {
    const int i = regions_.order[q];
    const int m = grid.neighbours(i / cols, i % cols, nb);
    for (int j = 0; j < m; ++j) {
      const int o = nb[j].index;
      if (label[o] == id) continue;
      if (valid[o] && !seen[o] && !with_intensity) continue;  // the camera's edge, not its
      const int beyond = grid.beyond(i, o);
      // A hole of one return (the region goes on beyond it) is no edge.
      if (beyond >= 0 && label[beyond] == id) continue;
      const Eigen::Vector3d dir = grid.direction(o / cols, o % cols).cast<double>();
      const double denom = n.dot(dir);
      if (denom > -0.05) continue;  // the beam grazes or misses the plane
      const double t = plane_d / denom;
      if (!(t > 0.0)) continue;
      if (valid[o] && ranges[o] < t - (0.03 + 0.01 * t) &&
          !continuity.joined(points[i], points[o], ranges[i], ranges[o], nb[j].alpha))
        continue;  // a nearer surface hides the edge
      const Eigen::Vector3d pin = points[i].cast<double>() - centroid;
      const Eigen::Vector3d pout = t * dir - centroid;
      const double ai = pin.dot(u), bi = pin.dot(v);
      const double ao = pout.dot(u), bo = pout.dot(v);
      const double da = ao - ai, db = bo - bi;
      lengths_.push_back(std::hypot(da, db));
      const int in_plane =
          valid[o] ? on_plane(o) && (beyond < 0 || !valid[beyond] || on_plane(beyond)) : -1;
      const bool along_u = std::abs(da) >= std::abs(db);
      const int side = along_u ? (da < 0.0 ? 0 : 1) : (db < 0.0 ? 2 : 3);
      sides_[side].push_back(along_u ? 0.5 * (ai + ao) : 0.5 * (bi + bo));
      inner_[side].push_back(along_u ? ai : bi);
      flat_[side].push_back(in_plane);
    }
  }
}

// Each edge from the boundary pairs near the region's extreme on that side, and the returns
// around it.
void RegionMeasurer::place_edges(const double extreme[4], RegionMeasurement& s) {
  const double band = lengths_.empty() ? 0.05 : std::max(0.03, 2.0 * median(lengths_));
  double edge[4];
  for (int side = 0; side < 4; ++side) {
    near_.clear();
    const bool low = side % 2 == 0;
    for (std::size_t p = 0; p < sides_[side].size(); ++p) {
      const double in = inner_[side][p];
      if (low ? in <= extreme[side] + band : in >= extreme[side] - band) {
        near_.push_back(sides_[side][p]);
        if (side != 2 && flat_[side][p] >= 0) {  // the bottom may stand on the floor
          ++s.around[side];
          s.around_flush[side] += flat_[side][p];
        }
      }
    }
    if (near_.size() >= 3) {
      edge[side] = median(near_);
      ++s.edges_observed;
    } else {
      edge[side] = extreme[side];
    }
  }
  s.left = edge[0];
  s.right = std::max(edge[1], edge[0]);
  s.bottom = edge[2];
  s.top = std::max(edge[3], edge[2]);
}

double RegionMeasurer::fill(int id, const RegionMeasurement& s) const {
  const range::BeamGridView grid = returns_.grid.view();
  const std::int32_t* label = regions_.label.data();
  const int* order = regions_.order.data();
  const RangeRegion& region = regions_.regions[id];
  const int rows = grid.rows, cols = grid.cols;
  int r0 = rows, r1 = -1, c0 = cols, c1 = -1;
  for (int q = region.begin; q < region.end; ++q) {
    const int r = order[q] / cols, c = order[q] % cols;
    r0 = std::min(r0, r);
    r1 = std::max(r1, r);
    c0 = std::min(c0, c);
    c1 = std::max(c1, c);
  }
  const Eigen::Vector3d n = s.n, u = s.u, v = s.v, centroid = s.centroid;
  const double left = s.left, right = s.right, bottom = s.bottom, top = s.top;
  const double plane_d = n.dot(centroid);
  int inside = 0, covered = 0;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      const Eigen::Vector3d dir = grid.direction(r, c).cast<double>();
      const double denom = n.dot(dir);
      if (denom > -0.05) continue;
      const Eigen::Vector3d q = (plane_d / denom) * dir - centroid;
      const double a = q.dot(u), b = q.dot(v);
      if (a < left || a > right || b < bottom || b > top) continue;
      ++inside;
      covered += label[r * cols + c] == id;
    }
  return inside > 0 ? static_cast<double>(covered) / inside : 0.0;
}

}  // namespace comap::slave
