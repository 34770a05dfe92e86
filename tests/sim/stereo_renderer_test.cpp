#include "stereo_renderer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/imgproc.hpp>

#include "test_worlds.h"
#include "world_reader.h"

namespace comap::sim {
namespace stereo_renderer_test {

using testing::kRoomYaml;

Eigen::Isometry3d robot_at(double x, double y, double yaw_deg, double roll_deg = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(roll_deg * M_PI / 180, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

const LandmarkTruth* find(const std::vector<LandmarkTruth>& truth, const std::string& cls,
                          int element) {
  for (const LandmarkTruth& t : truth)
    if (t.landmark_class == cls && t.element == element) return &t;
  return nullptr;
}

// The room of test_worlds.h with extra furniture lines.
std::string room_with(const std::string& furniture) { return kRoomYaml + furniture; }

// Debug output (PPM, convertible with any image tool) when COMAP_RENDER_DEBUG_DIR is set.
void dump(const cv::Mat& bgr, const std::string& name) {
  const char* dir = std::getenv("COMAP_RENDER_DEBUG_DIR");
  if (!dir) return;
  std::ofstream out(std::string(dir) + "/" + name + ".ppm", std::ios::binary);
  out << "P6\n" << bgr.cols << " " << bgr.rows << "\n255\n";
  for (int r = 0; r < bgr.rows; ++r)
    for (int c = 0; c < bgr.cols; ++c) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
      const char rgb[3] = {static_cast<char>(p[2]), static_cast<char>(p[1]),
                           static_cast<char>(p[0])};
      out.write(rgb, 3);
    }
}

cv::Mat with_truth(const cv::Mat& image, const std::vector<LandmarkTruth>& truth, bool left) {
  cv::Mat out = image.clone();
  for (const LandmarkTruth& t : truth) {
    const cv::Scalar colour =
        t.landmark_class == "door" ? cv::Scalar(0, 255, 255) : cv::Scalar(255, 0, 255);
    cv::rectangle(out, left ? t.box_left : t.box_right, colour, 1);
    if (!left) continue;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d& a = t.corners_left_px[k];
      const Eigen::Vector2d& b = t.corners_left_px[(k + 1) % 4];
      if (!a.allFinite() || !b.allFinite()) continue;
      cv::line(out, cv::Point2d(a.x(), a.y()), cv::Point2d(b.x(), b.y()), cv::Scalar(0, 255, 0), 1,
               cv::LINE_AA);
    }
  }
  return out;
}

TEST(StereoRig, Defaults) {
  const StereoRig rig;
  EXPECT_DOUBLE_EQ(rig.baseline, 0.12);
  EXPECT_EQ(rig.camera.width, 640);
  EXPECT_TRUE(rig.T_robot_left.translation().isApprox(Eigen::Vector3d(0.1, 0.0, 1.2)));
  // Camera z along robot x, camera x along robot -y, camera y along robot -z.
  EXPECT_TRUE(rig.T_robot_left.linear().col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(rig.T_robot_left.linear().col(0).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(rig.T_robot_left.linear().col(1).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(rig.T_left_right().translation().isApprox(Eigen::Vector3d(0.12, 0, 0)));
  // The right camera sits 12 cm to the robot's right.
  const Eigen::Isometry3d T_robot_right = rig.T_robot_left * rig.T_left_right();
  EXPECT_TRUE(T_robot_right.translation().isApprox(Eigen::Vector3d(0.1, -0.12, 1.2)));
}

class RoomStereo : public ::testing::Test {
 protected:
  World world = parse_world(kRoomYaml, "room.yaml");
  StereoRig rig;
};

// Subpixel column where row `r` of channel `ch` crosses from the level left of `guess` to the
// level right of it (within +-w pixels).
double edge_column(const cv::Mat& image, int r, int guess, int ch, int w = 6) {
  const auto at = [&](int c) { return static_cast<double>(image.at<cv::Vec3b>(r, c)[ch]); };
  double lo = 0.0, hi = 0.0;
  for (int k = 0; k < 3; ++k) {
    lo += at(guess - w - k) / 3.0;
    hi += at(guess + w + k) / 3.0;
  }
  const double mid = (lo + hi) / 2;
  for (int c = guess - w; c < guess + w; ++c) {
    const double a = at(c), b = at(c + 1);
    if ((a - mid) * (b - mid) <= 0.0 && a != b) return c + (mid - a) / (b - a);
  }
  return std::nan("");
}

TEST_F(RoomStereo, DisparityIsFocalTimesBaselineOverDepth) {
  // The door leaf faces the rig square on at depth z; the rig is rolled 4 deg so that the
  // leaf's vertical edge crosses the pixel grid at every phase (a slanted-edge measurement).
  const Eigen::Isometry3d T_world_robot = robot_at(6.0, 3.0, 0.0, 4.0);
  const RenderedStereo frame = render_stereo(world, rig, T_world_robot, RenderOptions{}, 9);
  dump(frame.left, "disparity_left");
  dump(frame.right, "disparity_right");
  const double z = (10.0 - Door::kLeafProud) - frame.T_world_left.translation().x();
  const double expected = rig.camera.fx * rig.baseline / z;
  const LandmarkTruth* door = find(frame.truth, "door", 0);
  ASSERT_NE(door, nullptr);
  // The leaf's image-left edge (top-left to bottom-left corner), in both images.
  const Eigen::Vector2d a = door->corners_left_px[0], b = door->corners_left_px[3];
  std::vector<double> disparities;
  for (int r = static_cast<int>(a.y()) + 20; r < static_cast<int>(b.y()) - 20; ++r) {
    if (std::abs(r - 240.0) < 30.0) continue;  // skip the handle's rows
    const double s = (r - a.y()) / (b.y() - a.y());
    const int guess = static_cast<int>(std::lround(a.x() + s * (b.x() - a.x())));
    const double ul = edge_column(frame.left, r, guess, 1);
    const double ur =
        edge_column(frame.right, r, static_cast<int>(std::lround(guess - expected)), 1);
    if (std::isnan(ul) || std::isnan(ur)) continue;
    disparities.push_back(ul - ur);
  }
  ASSERT_GT(disparities.size(), 100u);
  double mean = 0.0;
  for (const double d : disparities) mean += d / disparities.size();
  std::cout << "[ stereo ] disparity " << mean << " px, expected " << expected << " px over "
            << disparities.size() << " rows\n";
  EXPECT_NEAR(mean, expected, 0.5);

  // The depth map says the same for every leaf pixel: the right image's pixel
  // u - fx b / z sees the same leaf.
  const Eigen::Isometry3d T_world_right = frame.T_world_left * rig.T_left_right();
  const RenderedView left = render_view(world, rig.camera, frame.T_world_left, {}, 1);
  const RenderedView right = render_view(world, rig.camera, T_world_right, {}, 1);
  const std::int32_t leaf = surface_label(SurfaceKind::door_leaf, 0);
  int checked = 0, agree = 0;
  for (int r = 0; r < left.depth.rows; r += 3)
    for (int c = 0; c < left.depth.cols; c += 3) {
      if (left.labels.at<std::int32_t>(r, c) != leaf) continue;
      const float d = left.depth.at<float>(r, c);
      ASSERT_NEAR(d, z, 1e-4);
      const double ur = c - rig.camera.fx * rig.baseline / d;
      const int cr = static_cast<int>(std::lround(ur));
      if (cr < 0 || cr >= right.depth.cols) continue;
      ++checked;
      if (right.labels.at<std::int32_t>(r, cr) != leaf) continue;
      ++agree;
      ASSERT_NEAR(right.depth.at<float>(r, cr), d, 1e-4);
    }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(agree, 0.98 * checked);
}

TEST_F(RoomStereo, TruthCornersLieOnTheDoorEdges) {
  for (const double yaw : {0.0, 25.0, -40.0}) {
    SCOPED_TRACE(yaw);
    // 4.5 m from the door's centre, looking at it from `yaw` off its normal.
    const double a = yaw * M_PI / 180;
    const Eigen::Vector2d eye =
        Eigen::Vector2d(10.0, 3.0) - 4.5 * Eigen::Vector2d(std::cos(a), std::sin(a));
    const Eigen::Isometry3d T =
        robot_at(eye.x() - 0.1 * std::cos(a), eye.y() - 0.1 * std::sin(a), yaw);
    RenderOptions options;
    options.noise_sigma = 0.0;
    const RenderedStereo frame = render_stereo(world, rig, T, options, 1);
    dump(with_truth(frame.left, frame.truth, true), "corners_" + std::to_string(int(yaw)));
    const LandmarkTruth* door = find(frame.truth, "door", 0);
    ASSERT_NE(door, nullptr);
    EXPECT_EQ(door->landmark_class, "door");
    EXPECT_TRUE(door->normal_world.isApprox(Eigen::Vector3d(-1, 0, 0)));
    EXPECT_NEAR(door->size.x(), 1.0, 1e-12);
    EXPECT_NEAR(door->size.y(), 2.0, 1e-12);
    EXPECT_EQ(door->colour_rgb, (std::array<std::uint8_t, 3>{200, 0, 0}));
    EXPECT_NEAR(door->visible_left, 1.0, 1e-9);
    EXPECT_NEAR(door->distance, (door->centre_world - frame.T_world_left.translation()).norm(),
                1e-12);
    // Order: top-left, top-right, bottom-right, bottom-left in the image.
    const auto& px = door->corners_left_px;
    EXPECT_LT(px[0].x(), px[1].x());
    EXPECT_LT(px[3].x(), px[2].x());
    EXPECT_LT(px[0].y(), px[3].y());
    EXPECT_LT(px[1].y(), px[2].y());
    // Along each edge, 1.5 px inside the quadrilateral is leaf and 1.5 px outside is not.
    const cv::Mat labels = render_view(world, rig.camera, frame.T_world_left, options, 1).labels;
    const std::int32_t leaf = surface_label(SurfaceKind::door_leaf, 0);
    const Eigen::Vector2d centre = (px[0] + px[1] + px[2] + px[3]) / 4;
    int inside_ok = 0, outside_ok = 0, n = 0;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d p0 = px[k], p1 = px[(k + 1) % 4];
      Eigen::Vector2d normal(p1.y() - p0.y(), p0.x() - p1.x());
      normal.normalize();
      if (normal.dot(centre - p0) < 0) normal = -normal;  // pointing inwards
      for (double s = 0.1; s <= 0.9; s += 0.05) {
        const Eigen::Vector2d q = p0 + s * (p1 - p0);
        const Eigen::Vector2d in = q + 1.5 * normal, out = q - 1.5 * normal;
        const auto label_at = [&](const Eigen::Vector2d& x) {
          const int c = static_cast<int>(std::lround(x.x())),
                    r = static_cast<int>(std::lround(x.y()));
          if (c < 0 || r < 0 || c >= labels.cols || r >= labels.rows) return -1;
          return labels.at<std::int32_t>(r, c);
        };
        if (label_at(in) == -1 || label_at(out) == -1) continue;  // off the image
        ++n;
        inside_ok +=
            label_at(in) == leaf || label_at(in) == surface_label(SurfaceKind::door_handle, 0);
        outside_ok += label_at(out) != leaf;
      }
    }
    EXPECT_GT(n, 40);
    EXPECT_EQ(inside_ok, n);
    EXPECT_EQ(outside_ok, n);
    // The box of the leaf's pixels spans the projected corners.
    const cv::Rect& box = door->box_left;
    double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
    for (const auto& p : px) {
      u0 = std::min(u0, p.x());
      u1 = std::max(u1, p.x());
      v0 = std::min(v0, std::max(p.y(), -0.5));
      v1 = std::min(std::max(v1, p.y()), 479.5);
    }
    EXPECT_NEAR(box.x, u0, 1.5);
    EXPECT_NEAR(box.x + box.width - 1, u1, 1.5);
    EXPECT_NEAR(box.y, std::max(v0, 0.0), 1.5);
    EXPECT_NEAR(box.y + box.height - 1, std::min(v1, 479.0), 1.5);
    // The right camera sees the door too, shifted left by the disparity.
    EXPECT_GT(door->visible_right, 0.95);
    EXPECT_LT(door->box_right.x, door->box_left.x);
  }
}

TEST_F(RoomStereo, ExtinguisherSilhouette) {
  // Extinguisher: axis (5, 1), r 0.1, z 0.2..0.7; look at it from 3 m to its north.
  const Eigen::Isometry3d T = robot_at(5.0, 4.1, -90.0);
  const RenderedStereo frame = render_stereo(world, rig, T, RenderOptions{}, 3);
  const LandmarkTruth* ext = find(frame.truth, "fire_extinguisher", 0);
  ASSERT_NE(ext, nullptr);
  EXPECT_TRUE(ext->centre_world.isApprox(Eigen::Vector3d(5.0, 1.0, 0.45)));
  EXPECT_TRUE(ext->normal_world.isApprox(Eigen::Vector3d(0, 1, 0)));
  EXPECT_NEAR(ext->size.x(), 0.2, 1e-12);
  EXPECT_NEAR(ext->size.y(), 0.5, 1e-12);
  EXPECT_NEAR(ext->visible_left, 1.0, 1e-9);
  // The silhouette is about 2 r fx / d wide; its pixels reach from the bottom of the front
  // (5, 1.1, 0.2) to the far rim of the top cap (5, 0.9, 0.7), seen from above.
  const double d = (ext->centre_world - frame.T_world_left.translation()).head<2>().norm();
  EXPECT_NEAR(ext->box_left.width, 2 * 0.1 * 525.0 / d, 3.0);
  const Eigen::Isometry3d T_cw = frame.T_world_left.inverse();
  const double top = rig.camera.project(T_cw * Eigen::Vector3d(5.0, 0.9, 0.7)).y();
  const double bottom = rig.camera.project(T_cw * Eigen::Vector3d(5.0, 1.1, 0.2)).y();
  EXPECT_NEAR(ext->box_left.height, bottom - top, 2.0);
  const cv::Scalar bgr = cv::mean(frame.left(ext->box_left));
  EXPECT_GT(bgr[2], 2.0 * bgr[1]);
  EXPECT_GT(bgr[2], 2.0 * bgr[0]);
}

TEST(StereoOcclusion, VisibleFractionDropsBehindFurniture) {
  const World open = parse_world(kRoomYaml, "room.yaml");
  // A 1.1 m tall cabinet 1.5 m in front of the door hides the leaf's lower part.
  const World blocked = parse_world(
      room_with("  - {name: cabinet, centre: [8.5, 3.1], size: [0.4, 1.4, 1.1], material: grey}\n"),
      "room+cabinet.yaml");
  const StereoRig rig;
  const Eigen::Isometry3d T = robot_at(5.0, 3.0, 0.0);
  RenderOptions options;
  const RenderedStereo a = render_stereo(open, rig, T, options, 4);
  const RenderedStereo b = render_stereo(blocked, rig, T, options, 4);
  dump(with_truth(b.left, b.truth, true), "occluded_left");
  const LandmarkTruth* free_door = find(a.truth, "door", 0);
  const LandmarkTruth* hidden_door = find(b.truth, "door", 0);
  ASSERT_NE(free_door, nullptr);
  ASSERT_NE(hidden_door, nullptr);
  EXPECT_NEAR(free_door->visible_left, 1.0, 1e-9);
  EXPECT_NEAR(hidden_door->in_image_left, 1.0, 1e-9);
  EXPECT_LT(hidden_door->visible_left, 0.8);
  EXPECT_GT(hidden_door->visible_left, 0.2);
  // The cabinet hides the lower leaf: the box of visible pixels ends above the cabinet top.
  EXPECT_LT(hidden_door->box_left.y + hidden_door->box_left.height,
            free_door->box_left.y + free_door->box_left.height - 50);
  // The cabinet's top edge is level: the right camera loses the same share.
  EXPECT_NEAR(hidden_door->visible_right, hidden_door->visible_left, 0.05);
  // Entirely hidden: not in the truth at all.
  const World walled = parse_world(
      room_with("  - {name: screen, centre: [8.5, 3.0], size: [0.1, 2.5, 2.5], material: grey}\n"),
      "room+screen.yaml");
  EXPECT_EQ(find(render_stereo(walled, rig, T, options, 4).truth, "door", 0), nullptr);
  // The truth without rendering agrees on visibility.
  const auto cheap = landmark_truth(blocked, rig, b.T_world_left);
  const LandmarkTruth* cheap_door = find(cheap, "door", 0);
  ASSERT_NE(cheap_door, nullptr);
  EXPECT_DOUBLE_EQ(cheap_door->visible_left, hidden_door->visible_left);
  EXPECT_NEAR(cheap_door->box_left.y, hidden_door->box_left.y, 6);
}

TEST_F(RoomStereo, DeterministicPerSeed) {
  const Eigen::Isometry3d T = robot_at(3.0, 2.0, 20.0);
  const RenderedStereo a = render_stereo(world, rig, T, RenderOptions{}, 11);
  const RenderedStereo b = render_stereo(world, rig, T, RenderOptions{}, 11);
  const RenderedStereo c = render_stereo(world, rig, T, RenderOptions{}, 12);
  EXPECT_EQ(cv::norm(a.left, b.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.right, b.right, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.left, c.left, cv::NORM_INF), 0.0);
  ASSERT_EQ(a.truth.size(), c.truth.size());
  for (std::size_t i = 0; i < a.truth.size(); ++i)
    EXPECT_EQ(a.truth[i].box_left, c.truth[i].box_left);
  EXPECT_EQ(a.lighting, Lighting::day);
}

class OfficeStereo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = new World(load_world(std::string(COMAP_SOURCE_ROOT) + "/sim/worlds/office.yaml"));
  }
  static void TearDownTestSuite() {
    delete world_;
    world_ = nullptr;
  }
  static World* world_;
};
World* OfficeStereo::world_ = nullptr;

TEST_F(OfficeStereo, SurveyPosesAreFreeAndSeeALandmarkAtTwoToEightMetres) {
  const World& world = *world_;
  const StereoRig rig;
  const auto poses = landmark_survey_poses(world, 60, 5);
  ASSERT_EQ(poses.size(), 60u);
  int doors = 0, extinguishers = 0, partly_hidden = 0, oblique = 0, from_rooms = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    SCOPED_TRACE(i);
    const Eigen::Isometry3d& T = poses[i];
    EXPECT_NEAR(T.translation().z(), world.spec().floor.height, 1e-12);
    EXPECT_NEAR(T.linear().col(2).z(), 1.0, 1e-12);  // upright
    // A robot of 0.3 m radius fits there, up to the camera's height.
    for (const double z : {0.35, 0.8, 1.25}) {
      const Eigen::Vector3d p = T.translation() + Eigen::Vector3d(0, 0, z);
      EXPECT_FALSE(world.inside_solid(p));
      EXPECT_GT(world.distance_to_surface(p), 0.29);
    }
    const Eigen::Isometry3d T_world_left = T * rig.T_robot_left;
    const auto truth = landmark_truth(world, rig, T_world_left);
    // Some landmark at 2-8 m, at most ~50 deg off its normal, at least a fifth visible.
    bool seen = false;
    for (const LandmarkTruth& t : truth) {
      const Eigen::Vector3d to_eye = T_world_left.translation() - t.centre_world;
      const double off = std::acos(
          std::clamp(to_eye.head<2>().normalized().dot(t.normal_world.head<2>()), -1.0, 1.0));
      if (t.distance < 2.0 || t.distance > 8.0 || t.visible_left < 0.2 || off > 52.0 * M_PI / 180)
        continue;
      seen = true;
      (t.landmark_class == "door" ? doors : extinguishers)++;
      if (t.in_image_left > 0.9 && t.visible_left < 0.8) ++partly_hidden;
      if (off > 25.0 * M_PI / 180) ++oblique;
    }
    EXPECT_TRUE(seen);
    const double y = T.translation().y();
    from_rooms += y < 3.9 || y > 6.1;
  }
  std::cout << "[ survey ] doors " << doors << ", extinguishers " << extinguishers
            << ", partly hidden " << partly_hidden << ", oblique " << oblique << ", from rooms "
            << from_rooms << "\n";
  EXPECT_GT(doors, 20);
  EXPECT_GT(extinguishers, 5);
  EXPECT_GT(partly_hidden, 2);
  EXPECT_GT(oblique, 10);
  EXPECT_GT(from_rooms, 10);
  // Deterministic from the seed.
  const auto again = landmark_survey_poses(world, 60, 5);
  ASSERT_EQ(again.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) EXPECT_TRUE(again[i].isApprox(poses[i], 0.0)) << i;
  EXPECT_FALSE(landmark_survey_poses(world, 1, 6)[0].isApprox(poses[0]));
}

TEST_F(OfficeStereo, SurveyFramesMeetTheDistractors) {
  const World& world = *world_;
  const StereoRig rig;
  const WorldSpec& s = world.spec();
  // Each distractor's kind: what a lazy detector would take it for.
  std::map<std::string, std::string> kind_of = {
      {"locker-corridor", "locker"}, {"bin-corridor", "bin"}, {"bin-b", "bin"}};
  for (const Decal& d : s.decals) kind_of[d.name] = to_string(d.type);
  std::map<std::string, int> frames_with;  // distractor kind -> frames with >= 400 pixels of it
  std::map<std::string, int> by_name;
  const auto poses = landmark_survey_poses(world, 100, 5);
  std::map<std::string, bool> dumped;
  for (std::size_t f = 0; f < poses.size(); ++f) {
    // Labels at quarter resolution are enough to count.
    camera::PinholeCamera small = rig.camera;
    small.width /= 4;
    small.height /= 4;
    small.fx /= 4;
    small.fy /= 4;
    small.cx = (small.cx + 0.5) / 4 - 0.5;
    small.cy = (small.cy + 0.5) / 4 - 0.5;
    const cv::Mat labels = render_view(world, small, poses[f] * rig.T_robot_left, {}, 0).labels;
    std::map<std::string, int> pixels;
    for (int r = 0; r < labels.rows; ++r)
      for (int c = 0; c < labels.cols; ++c) {
        const std::int32_t l = labels.at<std::int32_t>(r, c);
        for (std::size_t i = 0; i < s.decals.size(); ++i)
          if (l == decal_label(static_cast<int>(i))) ++pixels[s.decals[i].name];
        for (std::size_t i = 0; i < s.furniture.size(); ++i)
          if (l == surface_label(SurfaceKind::furniture, static_cast<int>(i)))
            ++pixels[s.furniture[i].name];
      }
    std::map<std::string, bool> kinds;
    for (const auto& [name, n] : pixels) {
      if (!kind_of.count(name) || n * 16 < 400) continue;
      ++by_name[name];
      kinds[kind_of[name]] = true;
    }
    for (const auto& [kind, yes] : kinds) {
      ++frames_with[kind];
      if (dumped[kind]) continue;
      dumped[kind] = true;
      for (const Lighting lighting : {Lighting::day, Lighting::night}) {
        RenderOptions options;
        options.lighting = lighting;
        const RenderedStereo frame = render_stereo(world, rig, poses[f], options, f);
        dump(with_truth(frame.left, frame.truth, true),
             "distractor_" + kind + "_" + to_string(lighting));
      }
    }
  }
  for (const auto& [name, n] : by_name)
    std::cout << "[ survey ] " << name << " in " << n << " of " << poses.size() << " frames\n";
  for (const char* kind : {"locker", "bin", "poster", "window"}) {
    std::cout << "[ survey ] a " << kind << " in " << frames_with[kind] << " frames\n";
    EXPECT_GE(frames_with[kind], 5) << kind;
  }
}

TEST_F(OfficeStereo, PairRenderTimeAndDebugFrames) {
  const World& world = *world_;
  const StereoRig rig;
  const auto poses = landmark_survey_poses(world, 8, 21);
  ASSERT_EQ(poses.size(), 8u);
  double total_ms = 0.0;
  int pairs = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    RenderOptions options;
    options.lighting = i % 2 ? Lighting::night : Lighting::day;
    const auto start = std::chrono::steady_clock::now();
    const RenderedStereo frame = render_stereo(world, rig, poses[i], options, i);
    total_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ++pairs;
    EXPECT_EQ(frame.lighting, options.lighting);
    EXPECT_FALSE(frame.truth.empty());
    const cv::Scalar mean = cv::mean(frame.left);
    std::cout << "[ frame ] " << i << " " << to_string(options.lighting) << " mean BGR " << mean
              << ", " << frame.truth.size() << " landmarks\n";
    const std::string name = "office_" + std::to_string(i) + "_" + to_string(options.lighting);
    dump(frame.left, name + "_left");
    dump(frame.right, name + "_right");
    dump(with_truth(frame.left, frame.truth, true), name + "_truth");
  }
  // Printed for the record only: the time is measured by comap-bench (BM_RenderOfficeStereo).
  std::cout << "[ timing ] office stereo pair with truth: " << total_ms / pairs << " ms\n";
}

}  // namespace stereo_renderer_test
}  // namespace comap::sim
