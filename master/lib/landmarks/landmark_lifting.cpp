#include "landmarks/landmark_lifting.h"

namespace comap::master::landmarks {

Corners3d corners_on_plane(const camera::StereoCamera& cam,
                           const std::array<cv::Point2f, 4>& corners_px,
                           const DisparityPlane& plane) {
  Corners3d corners;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2f& p = corners_px[i];
    corners[i] = cam.point(p.x, p.y, plane.at(p.x, p.y));
  }
  return corners;
}

void complete_from_model(const Eigen::Isometry3d& T, const ClassModel& model, bool bottom_unseen,
                         bool top_unseen, Corners3d& corners, std::array<bool, 4>& extrapolated) {
  const double model_bottom = 0.5 * (model.bottom_min + model.bottom_max);
  for (int side = 0; side < 2; ++side) {
    const int top_i = side == 0 ? 0 : 1, bot_i = side == 0 ? 3 : 2;
    const Eigen::Vector3d a = T * corners[top_i], b = T * corners[bot_i];
    const Eigen::Vector3d dir = (b - a).normalized();  // downwards along the edge
    if (!(dir.z() < -0.5)) continue;                   // not an upright edge
    const double bottom_z = bottom_unseen ? model_bottom : b.z();
    const double top_z = top_unseen ? bottom_z + model.size_mean.y() : a.z();
    if (bottom_unseen && b.z() > bottom_z) {
      corners[bot_i] = T.inverse() * (b + dir * ((bottom_z - b.z()) / dir.z()));
      extrapolated[bot_i] = true;
    }
    if (top_unseen && a.z() < top_z) {
      corners[top_i] = T.inverse() * (a + dir * ((top_z - a.z()) / dir.z()));
      extrapolated[top_i] = true;
    }
  }
}

Eigen::Vector3d corners_normal(const Corners3d& corners, const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d nn = (corners[1] - corners[0]).cross(corners[3] - corners[0]);
  return nn.norm() > 1e-9 ? Eigen::Vector3d(nn.normalized()) : fallback;
}

void place_landmark(const Corners3d& corners, Eigen::Vector3d normal, const Eigen::Isometry3d& T,
                    DetectedLandmark& lm) {
  const Eigen::Vector3d centre = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
  if (normal.dot(centre) > 0) normal = -normal;
  lm.size = {0.5 * ((corners[1] - corners[0]).norm() + (corners[2] - corners[3]).norm()),
             0.5 * ((corners[3] - corners[0]).norm() + (corners[2] - corners[1]).norm())};
  for (int i = 0; i < 4; ++i) lm.corners_world[i] = T * corners[i];
  lm.centre_world = T * centre;
  lm.normal_world = T.linear() * normal;
  lm.distance = centre.norm();
}

}  // namespace comap::master::landmarks
