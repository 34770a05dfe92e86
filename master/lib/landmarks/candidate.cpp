#include "landmarks/candidate.h"

#include <algorithm>
#include <cmath>

namespace comap::master::landmarks {

void measure(const camera::StereoCamera& cam, const Eigen::Isometry3d& T, Candidate& c) {
  // Planar: every corner on the disparity plane.
  Measurement& p = c.planar;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2f& q = c.quad_px[i];
    p.corners_camera[i] = cam.point(q.x, q.y, c.face_plane().at(q.x, q.y));
  }
  // Upright: the vertical plane through the centre, square to the horizontal line of sight.
  Measurement& u = c.upright;
  {
    const double uc = 0.25 * (c.quad_px[0].x + c.quad_px[1].x + c.quad_px[2].x + c.quad_px[3].x);
    const double vc = 0.25 * (c.quad_px[0].y + c.quad_px[1].y + c.quad_px[2].y + c.quad_px[3].y);
    const Eigen::Vector3d centre = cam.point(uc, vc, c.stereo.plane.at(uc, vc));
    const Eigen::Vector3d up = T.linear().transpose() * Eigen::Vector3d::UnitZ();
    Eigen::Vector3d n = -(centre - centre.dot(up) * up);
    n = n.norm() > 1e-9 ? Eigen::Vector3d(n.normalized())
                        : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
    for (int i = 0; i < 4; ++i) {
      const cv::Point2f& q = c.quad_px[i];
      const Eigen::Vector3d ray((q.x - cam.cx) / cam.fx, (q.y - cam.cy) / cam.fy, 1.0);
      const double den = n.dot(ray);
      u.corners_camera[i] =
          std::abs(den) > 1e-9 ? Eigen::Vector3d(ray * (n.dot(centre) / den)) : centre;
    }
    u.normal_camera = n;
  }
  for (Measurement* m : {&p, &u}) {
    const auto& k = m->corners_camera;
    m->size = {0.5 * ((k[1] - k[0]).norm() + (k[2] - k[3]).norm()),
               0.5 * ((k[3] - k[0]).norm() + (k[2] - k[1]).norm())};
    m->centre_camera = 0.25 * (k[0] + k[1] + k[2] + k[3]);
    m->bottom_height = 0.5 * ((T * k[2]).z() + (T * k[3]).z());
    m->top_height = 0.5 * ((T * k[0]).z() + (T * k[1]).z());
  }
  Eigen::Vector3d n =
      (p.corners_camera[1] - p.corners_camera[0]).cross(p.corners_camera[3] - p.corners_camera[0]);
  if (n.norm() > 1e-9) n.normalize();
  if (n.dot(p.centre_camera) > 0) n = -n;
  p.normal_camera = n;
  for (Measurement* m : {&p, &u})
    m->view_angle =
        std::acos(std::clamp(-m->normal_camera.dot(m->centre_camera.normalized()), -1.0, 1.0));
}

}  // namespace comap::master::landmarks
