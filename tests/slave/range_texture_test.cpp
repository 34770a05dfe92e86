// Texture projection: a known camera image lands on the right returns (bilinear, RGB from
// BGR), returns outside the image or behind the camera stay unseen, and returns that a
// nearer surface hides from the offset camera stay unseen while the rest are coloured.
#include "range_texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "camera/pinhole_camera.h"
#include "camera_renderer.h"
#include "feature_model.h"
#include "rosi_simulator.h"
#include "world.h"
#include "world_reader.h"

namespace comap::slave {
namespace range_texture_test {

// A 12 m x 8 m room; optionally a box standing 2 m in front of the sensor.
std::string room_yaml(bool with_box) {
  std::string yaml = R"(name: room
footprint: {min: [0, 0], max: [12, 8]}
materials:
  white: {colour: [240, 240, 240], reflectivity: 0.8}
  grey: {colour: [120, 120, 120], reflectivity: 0.5}
floor: {height: 0.0, material: grey}
ceiling: {height: 3.0, material: white}
walls:
  - {name: south, from: [-0.1, -0.1], to: [12.1, -0.1], thickness: 0.2, material: white}
  - {name: north, from: [-0.1, 8.1], to: [12.1, 8.1], thickness: 0.2, material: white}
  - {name: west, from: [-0.1, -0.1], to: [-0.1, 8.1], thickness: 0.2, material: white}
  - {name: east, from: [12.1, -0.1], to: [12.1, 8.1], thickness: 0.2, material: white}
)";
  if (with_box)
    yaml +=
        "furniture:\n  - {name: box, centre: [4.0, 4.0], size: [0.4, 0.8, 1.2], material: grey}\n";
  return yaml;
}

// The sensor at (2, 4, 1) looking along +x with z up.
Eigen::Isometry3d sensor_pose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(2.0, 4.0, 1.0);
  return T;
}

// A camera `offset` metres above the scanner, looking the scanner's way: camera z = sensor
// x, camera x = -sensor y, camera y = -sensor z.
Eigen::Isometry3d T_sensor_camera(double offset) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0.0, 0.0, offset);
  return T;
}

// A BGR image whose colour is linear in the pixel position (bilinear reproduces it):
// R = u * 0.39, G = v * 0.5, B = 60.
cv::Mat gradient_image(const camera::PinholeCamera& cam) {
  cv::Mat image(cam.height, cam.width, CV_8UC3);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u)
      image.at<cv::Vec3b>(v, u) = cv::Vec3b(60, static_cast<std::uint8_t>(std::lround(v * 0.5)),
                                            static_cast<std::uint8_t>(std::lround(u * 0.39)));
  return image;
}

range::RangeImage scan(const sim::World& world) {
  return sim::simulate_scan(world, range::RosiModel{}, sensor_pose(), sim::ScanNoise{}, 3);
}

TEST(RangeTexture, KnownImageLandsOnTheRightReturns) {
  const sim::World world = sim::parse_world(room_yaml(false), "room.yaml");
  range::RangeImage image = scan(world);
  const camera::PinholeCamera cam;
  const Eigen::Isometry3d T_cs = T_sensor_camera(0.1).inverse();
  TextureOptions exact;
  exact.footprint = 1;  // bilinear on the image itself (a box average keeps a gradient too,
                        // except at the borders)
  const TextureStats stats = texture_range_image(image, gradient_image(cam), cam, T_cs, exact);
  ASSERT_TRUE(image.is_consistent());

  const camera::PinholeCamera& pinhole = cam;  // its projection, an independent check
  int seen = 0, outside = 0, checked = 0;
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * image.cols + c;
      const std::uint8_t* rgb = &image.colours_rgb[3 * i];
      if (!(image.ranges[i] > 0.0f)) {
        EXPECT_EQ(image.colour_seen[i], 0);
        continue;
      }
      const Eigen::Vector3d p =
          T_cs * range::beam_point(image.ranges[i], image.beam_angles[c], image.row_angles[r])
                     .cast<double>();
      const Eigen::Vector2d uv = pinhole.project(p);
      const bool visible = p.z() > 0.05 && pinhole.in_image(uv);
      if (!visible) {
        ++outside;
        EXPECT_EQ(image.colour_seen[i], 0) << r << "," << c;
        EXPECT_EQ(rgb[0] + rgb[1] + rgb[2], 0);
        continue;
      }
      // No occluder in this room: every return in the image is seen.
      ASSERT_EQ(image.colour_seen[i], 1) << r << "," << c;
      ++seen;
      const double u = std::clamp(uv.x(), 0.0, cam.width - 1.0);
      const double v = std::clamp(uv.y(), 0.0, cam.height - 1.0);
      EXPECT_NEAR(rgb[0], u * 0.39, 1.01) << r << "," << c;  // red from the image's R
      EXPECT_NEAR(rgb[1], v * 0.5, 1.01) << r << "," << c;
      EXPECT_EQ(rgb[2], 60);
      ++checked;
    }
  EXPECT_EQ(stats.seen, seen);
  EXPECT_EQ(stats.outside, outside);
  EXPECT_EQ(stats.occluded, 0);
  EXPECT_EQ(stats.returns, seen + outside);
  // The camera (+-31 x 25 deg) sees a good part of the +-50 deg fan, not all of it.
  EXPECT_GT(seen, 10000);
  EXPECT_GT(outside, 10000);
  std::printf("[ measured ] %d returns seen, %d outside the image\n", seen, outside);
}

TEST(RangeTexture, ReturnsHiddenFromTheOffsetCameraStayUnseen) {
  const sim::World world = sim::parse_world(room_yaml(true), "room.yaml");
  range::RangeImage image = scan(world);
  const camera::PinholeCamera cam;
  // The camera 0.4 m above and 0.3 m to the left of the scanner: the box hides part of the
  // wall behind it from the camera that the scanner sees.
  Eigen::Isometry3d T_sc = T_sensor_camera(0.4);
  T_sc.translation().y() = 0.3;
  const Eigen::Isometry3d T_cs = T_sc.inverse();
  cv::Mat bgr(cam.height, cam.width, CV_8UC3, cv::Scalar(10, 20, 30));
  const TextureStats stats = texture_range_image(image, bgr, cam, T_cs);

  // Truth: ray-cast from the camera centre to each return in the world.
  const Eigen::Isometry3d T_ws = sensor_pose();
  const Eigen::Vector3d camera_centre = T_ws * T_sc.translation();
  const camera::PinholeCamera& pinhole = cam;
  int hidden = 0, hidden_seen = 0, visible = 0, visible_unseen = 0;
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * image.cols + c;
      if (!(image.ranges[i] > 0.0f)) continue;
      const Eigen::Vector3d p_s =
          range::beam_point(image.ranges[i], image.beam_angles[c], image.row_angles[r])
              .cast<double>();
      const Eigen::Vector3d p_c = T_cs * p_s;
      if (p_c.z() < 0.05 || !pinhole.in_image(pinhole.project(p_c))) continue;
      const Eigen::Vector3d q = T_ws * p_s;
      const double dist = (q - camera_centre).norm();
      const auto hit = world.raycast(camera_centre, (q - camera_centre) / dist, dist + 1.0);
      const double free = hit ? hit->distance : dist + 1.0;
      if (free < dist - 0.15) {  // clearly behind a nearer surface
        ++hidden;
        hidden_seen += image.colour_seen[i];
        if (image.colour_seen[i] == 0) {
          const std::uint8_t* rgb = &image.colours_rgb[3 * i];
          EXPECT_EQ(rgb[0] + rgb[1] + rgb[2], 0);
        }
      } else if (free > dist - 0.02) {  // clearly in view
        ++visible;
        visible_unseen += 1 - image.colour_seen[i];
      }
    }
  std::printf(
      "[ measured ] hidden %d (seen by mistake %d), visible %d (missed %d); stats: seen "
      "%d occluded %d outside %d\n",
      hidden, hidden_seen, visible, visible_unseen, stats.seen, stats.occluded, stats.outside);
  ASSERT_GT(hidden, 300);
  EXPECT_LE(hidden_seen, hidden / 50);       // >= 98% of the hidden returns get no colour
  EXPECT_LE(visible_unseen, visible / 100);  // >= 99% of the visible ones do
  EXPECT_GE(stats.occluded, hidden - hidden_seen);
  // Colours are RGB: the image's BGR (10, 20, 30) reads (30, 20, 10).
  for (std::size_t i = 0; i < image.size(); ++i)
    if (image.colour_seen[i]) {
      EXPECT_EQ(image.colours_rgb[3 * i], 30);
      EXPECT_EQ(image.colours_rgb[3 * i + 1], 20);
      EXPECT_EQ(image.colours_rgb[3 * i + 2], 10);
      break;
    }
}

TEST(RangeTexture, RenderedOfficeColoursLandOnTheirSurfaces) {
  // The sim camera 10 cm above the scanner in room C, facing the green door-c: every return
  // on the leaf (and not next to its edge) takes the leaf's colour, every one on the
  // plaster wall the wall's.
  const sim::World office =
      sim::load_world(std::string(COMAP_SOURCE_ROOT) + "/sim/worlds/office.yaml");
  Eigen::Isometry3d T_ws = Eigen::Isometry3d::Identity();
  T_ws.linear() << 0, 1, 0, -1, 0, 0, 0, 0, 1;  // optical axis -y, z up
  T_ws.translation() = Eigen::Vector3d(4.0, 8.95, 0.6);
  range::RangeImage image =
      sim::simulate_scan(office, range::RosiModel{}, T_ws, sim::ScanNoise{}, 5);
  const Eigen::Isometry3d T_sc = T_sensor_camera(0.1);
  const cv::Mat bgr = sim::render_image(office, camera::PinholeCamera{}, T_ws * T_sc, {}, 6);
  const TextureStats stats =
      texture_range_image(image, bgr, camera::PinholeCamera{}, T_sc.inverse());
  ASSERT_GT(stats.seen, 15000);

  // What each beam hits, from the world.
  std::vector<int> kind(image.size(), -1);
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * image.cols + c;
      if (!(image.ranges[i] > 0.0f)) continue;
      const Eigen::Vector3d d =
          T_ws.linear() *
          range::beam_point(1.0f, image.beam_angles[c], image.row_angles[r]).cast<double>();
      const auto hit = office.raycast(T_ws.translation(), d, 20.0);
      if (hit) kind[i] = static_cast<int>(hit->kind);
    }
  const RobustColour leaf = robust_colour(40, 140, 70), plaster = robust_colour(235, 232, 225);
  int checked[2] = {0, 0}, right[2] = {0, 0};
  for (int r = 1; r + 1 < image.rows; ++r)
    for (int c = 1; c + 1 < image.cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * image.cols + c;
      if (!image.colour_seen[i]) continue;
      const int k = kind[i];
      const bool is_leaf = k == static_cast<int>(sim::SurfaceKind::door_leaf);
      if (!is_leaf && k != static_cast<int>(sim::SurfaceKind::wall)) continue;
      // Away from edges: the 5 x 5 neighbourhood hits the same kind of surface.
      bool interior = true;
      for (int dr = -2; dr <= 2; ++dr)
        for (int dc = -2; dc <= 2; ++dc)
          interior = interior && kind[(r + dr) * image.cols + c + dc] == k;
      if (!interior) continue;
      const std::uint8_t* rgb = &image.colours_rgb[3 * i];
      const RobustColour got = robust_colour(rgb[0], rgb[1], rgb[2]);
      const int which = is_leaf ? 0 : 1;
      ++checked[which];
      right[which] += chroma_distance(got, is_leaf ? leaf : plaster) < 0.04f;
    }
  std::printf("[ measured ] leaf %d of %d, wall %d of %d returns in their surface's colour\n",
              right[0], checked[0], right[1], checked[1]);
  ASSERT_GT(checked[0], 2000);
  ASSERT_GT(checked[1], 2000);
  EXPECT_GE(right[0], 0.99 * checked[0]);
  EXPECT_GE(right[1], 0.99 * checked[1]);
}

TEST(RangeTexture, CameraLookingAwaySeesNothing) {
  const sim::World world = sim::parse_world(room_yaml(false), "room.yaml");
  range::RangeImage image = scan(world);
  const camera::PinholeCamera cam;
  Eigen::Isometry3d T_sc = T_sensor_camera(0.1);
  T_sc.linear() =
      T_sc.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  RangeTexturer texturer(cam, T_sc.inverse());
  const TextureStats stats = texturer.texture(image, gradient_image(cam));
  // The fan's +-50 deg never reaches behind the scanner, where the camera now looks.
  EXPECT_EQ(stats.seen, 0);
  EXPECT_EQ(stats.outside, stats.returns);
  for (std::uint8_t s : image.colour_seen) EXPECT_EQ(s, 0);
}

TEST(RangeTexture, GreyImagesAndBadInput) {
  const sim::World world = sim::parse_world(room_yaml(false), "room.yaml");
  range::RangeImage image = scan(world);
  const camera::PinholeCamera cam;
  RangeTexturer texturer(cam, T_sensor_camera(0.1).inverse());
  const cv::Mat grey(cam.height, cam.width, CV_8UC1, cv::Scalar(77));
  const TextureStats stats = texturer.texture(image, grey);
  ASSERT_GT(stats.seen, 0);
  for (std::size_t i = 0; i < image.size(); ++i)
    if (image.colour_seen[i]) {
      for (int ch = 0; ch < 3; ++ch) ASSERT_EQ(image.colours_rgb[3 * i + ch], 77);
    }

  EXPECT_THROW(texturer.texture(image, cv::Mat(100, 100, CV_8UC3)), std::invalid_argument);
  EXPECT_THROW(texturer.texture(image, cv::Mat(cam.height, cam.width, CV_32FC1)),
               std::invalid_argument);
  range::RangeImage bad = image;
  bad.ranges.pop_back();
  EXPECT_THROW(texturer.texture(bad, grey), std::invalid_argument);
  camera::PinholeCamera no_focal;
  no_focal.fx = 0.0;
  EXPECT_THROW(RangeTexturer(no_focal, Eigen::Isometry3d::Identity()), std::invalid_argument);
}

}  // namespace range_texture_test
}  // namespace comap::slave
