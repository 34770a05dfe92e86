#include "landmarks/floor_from_stereo.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace comap::master::landmarks {

namespace floor_from_stereo {

// A plane n . x = -h (n unit and up, h the camera's height above it).
struct FloorPlane {
  Eigen::Vector3d n;
  double h;
  double spread = 0.0;  // RMS extent of its points along their second principal axis (m)
};

double tolerance(const Eigen::Vector3d& p, const FloorFitOptions& o) {
  return o.inlier_distance + o.inlier_per_m * p.z();
}

// Least squares plane of the points, oriented like `up`.
FloorPlane refine(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& up) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (n.dot(up) < 0) n = -n;
  return {n, -n.dot(mean),
          std::sqrt(std::max(0.0, eig.eigenvalues()(1)) / static_cast<double>(pts.size()))};
}

}  // namespace floor_from_stereo

FloorFit fit_floor(const cv::Mat& disparity, const camera::StereoCamera& cam,
                   const Eigen::Isometry3d& T_world_left, double floor_z,
                   const FloorFitOptions& o) {
  using floor_from_stereo::FloorPlane;
  using floor_from_stereo::refine;
  using floor_from_stereo::tolerance;
  FloorFit fit;
  if (disparity.empty() || disparity.type() != CV_32F) return fit;
  // The given floor in the camera frame.
  const Eigen::Vector3d up0 = T_world_left.linear().transpose() * Eigen::Vector3d::UnitZ();
  const double h0 = T_world_left.translation().z() - floor_z;
  const double min_d = cam.disparity_at_depth(o.max_range);
  const double tan_tilt = std::tan(o.max_tilt_error);
  std::vector<Eigen::Vector3d> pts;
  for (int v = disparity.rows / 2; v < disparity.rows; v += o.stride) {
    const float* row = disparity.ptr<float>(v);
    for (int u = 0; u < disparity.cols; u += o.stride) {
      const double d = row[u];
      if (!(d > min_d)) continue;
      const Eigen::Vector3d p = cam.point(u, v, d);
      if (std::abs(up0.dot(p) + h0) <= o.max_height_error + p.norm() * tan_tilt) pts.push_back(p);
    }
  }
  fit.points = static_cast<int>(pts.size());
  if (fit.points < o.min_inliers) return fit;
  std::uint64_t state = 0x9e3779b97f4a7c15ULL;
  const auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::size_t>(state >> 33) % pts.size();
  };
  const double cos_tilt = std::cos(o.max_tilt_error);
  int best_count = 0;
  double best_cost = 0.0;
  FloorPlane best{up0, h0};
  for (int it = 0; it < o.iterations; ++it) {
    const Eigen::Vector3d &a = pts[next()], &b = pts[next()], &c = pts[next()];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    if (n.dot(up0) < 0) n = -n;
    const double h = -n.dot(a);
    if (n.dot(up0) < cos_tilt || std::abs(h - h0) > o.max_height_error) continue;
    // MSAC: inliers score by how well they fit, so a plane tilted to take in the foot of a
    // wall loses to the floor's own.
    double cost = 0.0;
    for (std::size_t i = 0; i < pts.size(); i += 2) {  // every other point scores
      const double tol = tolerance(pts[i], o);
      const double r = (n.dot(pts[i]) + h) / tol;
      cost += std::min(r * r, 1.0);
    }
    if (best_count == 0 || cost < best_cost) {
      best_count = 1;
      best_cost = cost;
      best = {n, h};
    }
  }
  // Least squares on the inliers, three times with the tolerance halved each time: the foot
  // of a wall within the full tolerance of the floor would tilt and lift a single fit; a
  // round that keeps too few inliers ends the shrinking (the last plane stands).
  FloorPlane refined = best;
  std::vector<Eigen::Vector3d> inliers;
  int rounds = 0;
  for (const double scale : {1.0, 0.5, 0.25}) {
    inliers.clear();
    for (const auto& p : pts)
      if (std::abs(refined.n.dot(p) + refined.h) <= scale * tolerance(p, o)) inliers.push_back(p);
    if (static_cast<int>(inliers.size()) < o.min_inliers) break;
    fit.inliers = static_cast<int>(inliers.size());
    refined = refine(inliers, up0);
    ++rounds;
  }
  if (rounds == 0) return fit;
  // A floor extends across the view and away from the camera; points along one line (a row
  // of a wall at the floor's height, a skirting board) fit any plane through it.
  if (refined.spread < o.min_spread) return fit;
  if (refined.n.dot(up0) < cos_tilt || std::abs(refined.h - h0) > o.max_height_error) return fit;
  fit.ok = true;
  fit.normal_camera = refined.n;
  fit.camera_height = refined.h;
  return fit;
}

Eigen::Isometry3d pose_on_floor(const Eigen::Isometry3d& T, const FloorFit& fit, double floor_z) {
  if (!fit.ok) return T;
  // The camera-frame rotation taking the fitted up to the given pose's up; applied first, the
  // fitted up then maps to the world's z.
  const Eigen::Vector3d up0 = T.linear().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(fit.normal_camera, up0);
  Eigen::Isometry3d out = T;
  out.linear() = T.linear() * q.toRotationMatrix();
  out.translation().z() = floor_z + fit.camera_height;
  return out;
}

}  // namespace comap::master::landmarks
