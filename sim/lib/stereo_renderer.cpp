#include "stereo_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "camera/optical_frame.h"
#include "random.h"

namespace comap::sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRange = 20.0;            // truth considers landmarks up to this far
constexpr double kVisibleTol = 3e-3;       // a sample is reached when nothing stops the ray before
constexpr int kDoorSamples[2] = {12, 24};  // across, up the leaf
constexpr int kExtSamples[2] = {8, 16};    // across, up the visible half of the cylinder

Eigen::Vector3d horizontal(const Eigen::Vector2d& v) { return {v.x(), v.y(), 0.0}; }

// The viewer's right on a face whose normal (towards the viewer) is nv: (-nv) x z.
Eigen::Vector3d right_of_view(const Eigen::Vector3d& nv) { return {-nv.y(), nv.x(), 0.0}; }

void set_rect(LandmarkTruth& t, const Eigen::Vector3d& right) {
  const Eigen::Vector3d u = right * (t.size.x() / 2), up(0, 0, t.size.y() / 2);
  t.corners_world = {t.centre_world - u + up, t.centre_world + u + up, t.centre_world + u - up,
                     t.centre_world - u - up};
}

// The landmark's geometry as seen from `viewer` (no visibility yet).
LandmarkTruth door_truth(const World& world, int i, const Eigen::Vector3d& viewer) {
  const WorldSpec& s = world.spec();
  const Door& d = s.doors[i];
  const double side = (viewer.head<2>() - d.centre).dot(d.normal) >= 0.0 ? 1.0 : -1.0;
  const Eigen::Vector2d nv = d.normal * side;
  const Eigen::Vector2d face = d.centre + nv * (d.wall_thickness / 2 + Door::kLeafProud);
  LandmarkTruth t;
  t.landmark_class = "door";
  t.element = i;
  t.normal_world = horizontal(nv);
  t.centre_world = Eigen::Vector3d(face.x(), face.y(), s.floor.height + d.height / 2);
  t.size = Eigen::Vector2d(d.width, d.height);
  t.colour_rgb = {d.leaf.colour.r, d.leaf.colour.g, d.leaf.colour.b};
  set_rect(t, right_of_view(t.normal_world));
  return t;
}

LandmarkTruth extinguisher_truth(const World& world, int i, const Eigen::Vector3d& viewer) {
  const Extinguisher& x = world.spec().extinguishers[i];
  Eigen::Vector2d nv = viewer.head<2>() - x.base.head<2>();
  nv = nv.norm() > 1e-9 ? Eigen::Vector2d(nv.normalized()) : Eigen::Vector2d::UnitX();
  LandmarkTruth t;
  t.landmark_class = "fire_extinguisher";
  t.element = i;
  t.normal_world = horizontal(nv);
  t.centre_world = x.base + Eigen::Vector3d(0, 0, x.height / 2);
  t.size = Eigen::Vector2d(2 * x.radius, x.height);
  t.colour_rgb = {x.material.colour.r, x.material.colour.g, x.material.colour.b};
  set_rect(t, right_of_view(t.normal_world));
  return t;
}

// Points on the landmark's surface facing the viewer: a lattice on the door leaf (1 mm in
// front of it), or on the front half of the cylinder under the silhouette lattice.
std::vector<Eigen::Vector3d> surface_samples(const LandmarkTruth& t) {
  const bool door = t.landmark_class == "door";
  const int na = door ? kDoorSamples[0] : kExtSamples[0];
  const int nb = door ? kDoorSamples[1] : kExtSamples[1];
  const Eigen::Vector3d right = right_of_view(t.normal_world), up = Eigen::Vector3d::UnitZ();
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(na) * nb);
  for (int b = 0; b < nb; ++b) {
    const double z = ((b + 0.5) / nb - 0.5) * t.size.y();
    for (int a = 0; a < na; ++a) {
      const double x = ((a + 0.5) / na - 0.5) * t.size.x();
      Eigen::Vector3d p = t.centre_world + x * right + z * up;
      if (door) {
        p += 1e-3 * t.normal_world;
      } else {
        const double r = t.size.x() / 2;
        p += std::sqrt(std::max(0.0, r * r - x * x)) * t.normal_world;
      }
      out.push_back(p);
    }
  }
  return out;
}

// True when the ray from `eye` reaches p on landmark t (its own door handle does not hide it).
bool reaches(const World& world, const LandmarkTruth& t, const Eigen::Vector3d& eye,
             const Eigen::Vector3d& p) {
  const Eigen::Vector3d delta = p - eye;
  const double dist = delta.norm();
  if (dist < 1e-6) return false;
  const auto hit = world.raycast(eye, delta / dist, dist + 0.01);
  if (!hit || hit->distance >= dist - kVisibleTol) return true;
  if (t.landmark_class == "door")
    return hit->element == t.element &&
           (hit->kind == SurfaceKind::door_leaf || hit->kind == SurfaceKind::door_handle);
  return hit->element == t.element && hit->kind == SurfaceKind::extinguisher;
}

struct Visibility {
  double in_image = 0, visible = 0;
  cv::Rect box;  // of the projected visible samples
};

Visibility measure(const World& world, const LandmarkTruth& t,
                   const std::vector<Eigen::Vector3d>& samples, const camera::PinholeCamera& camera,
                   const Eigen::Isometry3d& T_world_camera) {
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  const Eigen::Vector3d eye = T_world_camera.translation();
  int in = 0, seen = 0;
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (const Eigen::Vector3d& p : samples) {
    const Eigen::Vector3d pc = T_camera_world * p;
    if (pc.z() <= 1e-6) continue;
    const Eigen::Vector2d uv = camera.project(pc);
    if (!camera.in_image(uv)) continue;
    ++in;
    if (!reaches(world, t, eye, p)) continue;
    ++seen;
    u0 = std::min(u0, uv.x());
    u1 = std::max(u1, uv.x());
    v0 = std::min(v0, uv.y());
    v1 = std::max(v1, uv.y());
  }
  Visibility v;
  const double n = static_cast<double>(samples.size());
  v.in_image = in / n;
  v.visible = seen / n;
  if (seen > 0) {
    const int c0 = static_cast<int>(std::floor(u0 + 0.5)),
              r0 = static_cast<int>(std::floor(v0 + 0.5));
    const int c1 = static_cast<int>(std::floor(u1 + 0.5)),
              r1 = static_cast<int>(std::floor(v1 + 0.5));
    v.box = cv::Rect(c0, r0, c1 - c0 + 1, r1 - r0 + 1);
  }
  return v;
}

std::array<Eigen::Vector2d, 4> project_corners(const LandmarkTruth& t,
                                               const camera::PinholeCamera& camera,
                                               const Eigen::Isometry3d& T_world_camera) {
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  std::array<Eigen::Vector2d, 4> out;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d pc = T_camera_world * t.corners_world[k];
    out[k] = pc.z() > 1e-6 ? camera.project(pc) : Eigen::Vector2d(kNaN, kNaN);
  }
  return out;
}

// Cheap rejection: every corner behind the camera or beyond range.
bool maybe_in_view(const LandmarkTruth& t, const Eigen::Isometry3d& T_world_camera) {
  const Eigen::Vector3d eye = T_world_camera.translation();
  if ((t.centre_world - eye).norm() > kRange + t.size.norm()) return false;
  const Eigen::Vector3d axis = T_world_camera.linear().col(2);
  for (const Eigen::Vector3d& c : t.corners_world)
    if ((c - eye).dot(axis) > 0.0) return true;
  return (t.centre_world - eye).dot(axis) > 0.0;
}

// Truth of every landmark at least partly visible in the left camera; boxes from samples.
std::vector<LandmarkTruth> truth_from_samples(const World& world, const StereoRig& rig,
                                              const Eigen::Isometry3d& T_world_left) {
  const Eigen::Isometry3d T_world_right = T_world_left * rig.T_left_right();
  const Eigen::Vector3d eye = T_world_left.translation();
  std::vector<LandmarkTruth> out;
  const WorldSpec& s = world.spec();
  const int doors = static_cast<int>(s.doors.size());
  const int total = doors + static_cast<int>(s.extinguishers.size());
  for (int k = 0; k < total; ++k) {
    LandmarkTruth t =
        k < doors ? door_truth(world, k, eye) : extinguisher_truth(world, k - doors, eye);
    if (!maybe_in_view(t, T_world_left)) continue;
    const auto samples = surface_samples(t);
    const Visibility left = measure(world, t, samples, rig.camera, T_world_left);
    if (left.visible <= 0.0) continue;
    const Visibility right = measure(world, t, samples, rig.camera, T_world_right);
    t.visible_left = left.visible;
    t.in_image_left = left.in_image;
    t.box_left = left.box;
    t.visible_right = right.visible;
    t.in_image_right = right.in_image;
    t.box_right = right.box;
    t.corners_left_px = project_corners(t, rig.camera, T_world_left);
    t.corners_right_px = project_corners(t, rig.camera, T_world_right);
    t.distance = (t.centre_world - eye).norm();
    out.push_back(std::move(t));
  }
  return out;
}

// Replaces the sample boxes by the boxes of the pixels that see each landmark.
void boxes_from_labels(const cv::Mat& labels, std::vector<LandmarkTruth>& truth, bool left) {
  // The labels of each landmark's pixels: door leaf and handle, or the extinguisher.
  std::vector<std::pair<std::int32_t, std::size_t>> wanted;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const LandmarkTruth& t = truth[k];
    if (t.landmark_class == "door") {
      wanted.push_back({surface_label(SurfaceKind::door_leaf, t.element), k});
      wanted.push_back({surface_label(SurfaceKind::door_handle, t.element), k});
    } else {
      wanted.push_back({surface_label(SurfaceKind::extinguisher, t.element), k});
    }
  }
  std::vector<int> c0(truth.size(), labels.cols), c1(truth.size(), -1);
  std::vector<int> r0(truth.size(), labels.rows), r1(truth.size(), -1);
  for (int row = 0; row < labels.rows; ++row) {
    const std::int32_t* l = labels.ptr<std::int32_t>(row);
    for (int col = 0; col < labels.cols; ++col) {
      const std::int32_t v = l[col];
      for (const auto& [label, k] : wanted) {
        if (v != label) continue;
        c0[k] = std::min(c0[k], col);
        c1[k] = std::max(c1[k], col);
        r0[k] = std::min(r0[k], row);
        r1[k] = std::max(r1[k], row);
        break;
      }
    }
  }
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const cv::Rect box =
        c1[k] >= 0 ? cv::Rect(c0[k], r0[k], c1[k] - c0[k] + 1, r1[k] - r0[k] + 1) : cv::Rect();
    (left ? truth[k].box_left : truth[k].box_right) = box;
  }
}

}  // namespace

StereoRig::StereoRig() {
  T_robot_left.linear() = camera::R_body_optical();
  T_robot_left.translation() = Eigen::Vector3d(0.1, 0.0, 1.2);
}

Eigen::Isometry3d StereoRig::T_left_right() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(baseline, 0.0, 0.0);
  return T;
}

std::vector<LandmarkTruth> landmark_truth(const World& world, const StereoRig& rig,
                                          const Eigen::Isometry3d& T_world_left) {
  return truth_from_samples(world, rig, T_world_left);
}

RenderedStereo render_stereo(const World& world, const StereoRig& rig,
                             const Eigen::Isometry3d& T_world_robot, const RenderOptions& options,
                             std::uint64_t seed) {
  RenderedStereo frame;
  frame.T_world_left = T_world_robot * rig.T_robot_left;
  frame.lighting = options.lighting;
  const Eigen::Isometry3d T_world_right = frame.T_world_left * rig.T_left_right();
  const ViewParts labels_only{false, true};
  RenderedView left = render_view(world, rig.camera, frame.T_world_left, options,
                                  derive_seed(seed, 1), 20.0, labels_only);
  RenderedView right = render_view(world, rig.camera, T_world_right, options, derive_seed(seed, 2),
                                   20.0, labels_only);
  frame.truth = truth_from_samples(world, rig, frame.T_world_left);
  boxes_from_labels(left.labels, frame.truth, true);
  boxes_from_labels(right.labels, frame.truth, false);
  frame.left = std::move(left.image);
  frame.right = std::move(right.image);
  return frame;
}

// ---------------------------------------------------------------------------------------
// Survey poses.

namespace {

// Horizontal direction an extinguisher faces: away from the nearest surface around it (the
// wall it hangs on); towards the footprint centre when it stands free.
Eigen::Vector2d extinguisher_normal(const World& world, const Extinguisher& x) {
  const Eigen::Vector3d axis = x.base + Eigen::Vector3d(0, 0, x.height / 2);
  double best = 0.5;
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();
  constexpr int kDirections = 36;
  for (int k = 0; k < kDirections; ++k) {
    const double a = 2 * M_PI * k / kDirections;
    const Eigen::Vector3d d(std::cos(a), std::sin(a), 0.0);
    const auto hit = world.raycast(axis + (x.radius + 0.01) * d, d, best);
    if (hit && hit->distance < best) {
      best = hit->distance;
      normal = -d.head<2>();
    }
  }
  if (normal.norm() > 0.0) return normal;
  const Eigen::Vector2d mid = (world.spec().footprint_min + world.spec().footprint_max) / 2;
  const Eigen::Vector2d to_mid = mid - x.base.head<2>();
  return to_mid.norm() > 1e-9 ? Eigen::Vector2d(to_mid.normalized()) : Eigen::Vector2d::UnitX();
}

bool robot_fits(const World& world, const Eigen::Vector2d& xy) {
  constexpr double kRadius = 0.3;  // robot footprint radius and margin
  const WorldSpec& s = world.spec();
  if (xy.x() < s.footprint_min.x() + kRadius || xy.x() > s.footprint_max.x() - kRadius ||
      xy.y() < s.footprint_min.y() + kRadius || xy.y() > s.footprint_max.y() - kRadius)
    return false;
  for (const double z : {0.35, 0.8, 1.25}) {
    const Eigen::Vector3d p(xy.x(), xy.y(), s.floor.height + z);
    if (world.inside_solid(p) || world.distance_to_surface(p) < kRadius) return false;
  }
  return true;
}

}  // namespace

std::vector<Eigen::Isometry3d> landmark_survey_poses(const World& world, int count,
                                                     std::uint64_t seed) {
  std::vector<Eigen::Isometry3d> poses;
  const WorldSpec& s = world.spec();
  const int doors = static_cast<int>(s.doors.size());
  const int total = doors + static_cast<int>(s.extinguishers.size());
  if (count <= 0 || total == 0) return poses;
  std::vector<Eigen::Vector2d> ext_normals;
  for (const Extinguisher& x : s.extinguishers)
    ext_normals.push_back(extinguisher_normal(world, x));
  const StereoRig rig;
  const double forward = rig.T_robot_left.translation().x();
  const double eye_height = s.floor.height + rig.T_robot_left.translation().z();
  constexpr double kMaxOffNormal = 50.0 * M_PI / 180.0;
  constexpr double kMaxYawJitter = 10.0 * M_PI / 180.0;
  constexpr int kAttemptsPerLandmark = 500;

  Rng rng(derive_seed(seed, 0x5a17e9));
  // The landmarks take turns from a random start, so that each is surveyed about equally
  // often however small the region it can be seen from; one that cannot be seen from
  // anywhere passes its turn to the next.
  const auto start = static_cast<int>(rng.next() % static_cast<std::uint64_t>(total));
  for (int n = 0; n < count; ++n) {
    for (int attempt = 0; attempt < kAttemptsPerLandmark * total; ++attempt) {
      const int k = (start + n + attempt / kAttemptsPerLandmark) % total;
      Eigen::Vector2d normal;
      Eigen::Vector3d centre;
      if (k < doors) {
        const Door& d = s.doors[k];
        normal = d.normal * (rng.uniform() < 0.5 ? 1.0 : -1.0);
        centre = Eigen::Vector3d(d.centre.x(), d.centre.y(), s.floor.height + d.height / 2);
      } else {
        const Extinguisher& x = s.extinguishers[k - doors];
        normal = ext_normals[k - doors];
        centre = x.base + Eigen::Vector3d(0, 0, x.height / 2);
      }
      const double dz = eye_height - centre.z();
      const double dist = 2.05 + 5.9 * rng.uniform();
      const double reach = std::sqrt(std::max(0.0, dist * dist - dz * dz));
      const double off = kMaxOffNormal * (2.0 * rng.uniform() - 1.0);
      const Eigen::Vector2d dir(std::cos(off) * normal.x() - std::sin(off) * normal.y(),
                                std::sin(off) * normal.x() + std::cos(off) * normal.y());
      const Eigen::Vector2d eye = centre.head<2>() + reach * dir;
      const Eigen::Vector2d look = centre.head<2>() - eye;
      const double yaw =
          std::atan2(look.y(), look.x()) + kMaxYawJitter * (2.0 * rng.uniform() - 1.0);
      const Eigen::Vector2d robot = eye - forward * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
      if (!robot_fits(world, robot) || !robot_fits(world, eye)) continue;
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      T.translation() = Eigen::Vector3d(robot.x(), robot.y(), s.floor.height);
      // The landmark must be seen: at 2-8 m, at least a fifth of it visible.
      const Eigen::Isometry3d T_world_left = T * rig.T_robot_left;
      const Eigen::Vector3d cam = T_world_left.translation();
      LandmarkTruth t =
          k < doors ? door_truth(world, k, cam) : extinguisher_truth(world, k - doors, cam);
      const double distance = (t.centre_world - cam).norm();
      if (distance < 2.0 || distance > 8.0) continue;
      const Visibility v = measure(world, t, surface_samples(t), rig.camera, T_world_left);
      if (v.visible < 0.2) continue;
      poses.push_back(T);
      break;
    }
  }
  return poses;
}

std::vector<Eigen::Isometry3d> landmark_free_poses(const World& world, int count,
                                                   std::uint64_t seed) {
  std::vector<Eigen::Isometry3d> poses;
  const WorldSpec& s = world.spec();
  const StereoRig rig;
  Rng rng(derive_seed(seed, 0xf7ee));
  const Eigen::Vector2d span = s.footprint_max - s.footprint_min;
  for (int attempt = 0;
       attempt < 400 * std::max(count, 0) && static_cast<int>(poses.size()) < count; ++attempt) {
    const Eigen::Vector2d xy =
        s.footprint_min + Eigen::Vector2d(rng.uniform() * span.x(), rng.uniform() * span.y());
    const double yaw = 2.0 * M_PI * rng.uniform();
    if (!robot_fits(world, xy)) continue;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(xy.x(), xy.y(), s.floor.height);
    // Not staring into a wall from close by (nothing within 1.5 m straight ahead), and no
    // landmark seen at all.
    const Eigen::Isometry3d T_world_left = T * rig.T_robot_left;
    const Eigen::Vector3d ahead = T_world_left.linear() * Eigen::Vector3d::UnitZ();
    if (world.raycast(T_world_left.translation(), ahead, 1.5)) continue;
    if (!landmark_truth(world, rig, T_world_left).empty()) continue;
    poses.push_back(T);
  }
  return poses;
}

}  // namespace comap::sim
