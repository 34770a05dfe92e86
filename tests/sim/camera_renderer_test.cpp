#include "camera_renderer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "test_worlds.h"
#include "world_reader.h"

namespace comap::sim {
namespace camera_renderer_test {

using testing::kRoomYaml;

// A camera at `eye` looking along horizontal `forward` (upright: image x = right, y = down).
Eigen::Isometry3d looking(const Eigen::Vector3d& eye, const Eigen::Vector3d& forward) {
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

cv::Scalar mean_in(const cv::Mat& image, const cv::Rect& r) { return cv::mean(image(r)); }

class RoomCamera : public ::testing::Test {
 protected:
  World world = parse_world(kRoomYaml, "room.yaml");
  camera::PinholeCamera cam;
};

TEST_F(RoomCamera, WallAtKnownDepth) {
  // Facing the west wall (x = 0) square on from x = 5: every wall pixel is at depth 5.
  const Eigen::Isometry3d T = looking({5.0, 3.0, 1.5}, {-1, 0, 0});
  const cv::Mat depth = render_depth(world, cam, T);
  ASSERT_EQ(depth.type(), CV_32F);
  ASSERT_EQ(depth.rows, 480);
  ASSERT_EQ(depth.cols, 640);
  EXPECT_NEAR(depth.at<float>(240, 320), 5.0f, 1e-5);
  const RenderedView view = render_view(world, cam, T, RenderOptions{}, 1);
  const std::int32_t west = surface_label(SurfaceKind::wall, 2);
  int wall_pixels = 0;
  for (int r = 0; r < depth.rows; ++r)
    for (int c = 0; c < depth.cols; ++c) {
      EXPECT_FLOAT_EQ(view.depth.at<float>(r, c), depth.at<float>(r, c));
      if (view.labels.at<std::int32_t>(r, c) != west) continue;
      ++wall_pixels;
      ASSERT_NEAR(depth.at<float>(r, c), 5.0f, 1e-4) << r << "," << c;
    }
  // The wall fills the middle band between floor and ceiling.
  EXPECT_GT(wall_pixels, 640 * 200);
  // Beyond max_range nothing is hit.
  const cv::Mat short_range = render_depth(world, cam, T, 4.0);
  EXPECT_EQ(short_range.at<float>(240, 320), 0.0f);
}

// Where a row's green level crosses halfway between the white frame (left of the leaf's
// left edge) and the red leaf: linear interpolation between the two pixels around it.
double halfway_crossing(const cv::Mat& image, int row, int around) {
  const auto green = [&](int c) { return image.at<cv::Vec3b>(row, c)[1] * 1.0; };
  double frame = 0, leaf = 0;
  for (int k = 3; k <= 5; ++k) {
    frame += green(around - k) / 3;
    leaf += green(around + k) / 3;
  }
  const double half = 0.5 * (frame + leaf);
  for (int c = around - 3; c < around + 3; ++c)
    if (green(c) >= half && green(c + 1) < half)
      return c + (green(c) - half) / (green(c) - green(c + 1));
  return std::nan("");
}

TEST_F(RoomCamera, OutlinesFallBetweenPixelsAsASensorIntegratesThem) {
  // The leaf's left edge swept over a pixel in tenths: with area sampling at outlines the
  // image puts it within the sub-pixel rays' spacing (an eighth of a pixel with 4 x 4);
  // one ray per pixel only to the pixel.
  const Door& door = world.spec().doors[0];
  const Eigen::Vector3d corner = door.corners(0.0)[3];  // top-left
  RenderOptions clean;
  clean.noise_sigma = 0.0;
  clean.textures = false;
  clean.edge_samples = 4;
  RenderOptions point_sampled = clean;
  point_sampled.edge_samples = 1;
  double worst_area = 0.0, worst_point = 0.0;
  for (int step = 0; step < 10; ++step) {
    const double shift = 0.1 * step * 3.99 / 525.0;  // a tenth of a pixel at the leaf
    const Eigen::Isometry3d T = looking({6.0, 3.0 + shift, 1.0}, {1, 0, 0});
    const double edge = cam.project(T.inverse() * corner).x();
    const int around = static_cast<int>(std::lround(edge));
    const double area = halfway_crossing(render_image(world, cam, T, clean, 1), 240, around);
    const double point =
        halfway_crossing(render_image(world, cam, T, point_sampled, 1), 240, around);
    ASSERT_FALSE(std::isnan(area) || std::isnan(point)) << step;
    // Pixel c spans c - 0.5 .. c + 0.5: the crossing lies half a pixel before the edge's
    // first leaf pixel centre, i.e. at the edge itself.
    worst_area = std::max(worst_area, std::abs(area - edge));
    worst_point = std::max(worst_point, std::abs(point - edge));
  }
  std::cout << "[ measured ] outline position error: area sampled " << worst_area
            << " px, one ray per pixel " << worst_point << " px\n";
  EXPECT_LT(worst_area, 0.5 / clean.edge_samples + 0.01);
  EXPECT_GT(worst_point, 0.3);
}

TEST_F(RoomCamera, DepthAgreesWithWorldRaycast) {
  const Eigen::Isometry3d T = looking({2.0, 1.0, 1.2}, {1.0, 0.6, 0.0});
  const cv::Mat depth = render_depth(world, cam, T);
  for (int r = 0; r < cam.height; r += 7)
    for (int c = 0; c < cam.width; c += 5) {
      const Eigen::Vector3d dc = cam.ray(c, r);
      const auto hit = world.raycast(T.translation(), T.linear() * dc, 20.0);
      ASSERT_TRUE(hit);
      ASSERT_NEAR(depth.at<float>(r, c), hit->distance * dc.z(), 1e-4) << r << "," << c;
    }
}

TEST_F(RoomCamera, DoorStraightAheadAtItsProjectedBoxInItsColour) {
  // The door leaf faces west at x = 9.99, y 2.5..3.5, z 0..2; the camera 4 m before it.
  const Eigen::Isometry3d T = looking({6.0, 3.0, 1.0}, {1, 0, 0});
  const Eigen::Isometry3d T_cw = T.inverse();
  const Door& door = world.spec().doors[0];
  const auto corners = door.corners(0.0);  // bottom-left, bottom-right, top-right, top-left
  const Eigen::Vector2d tl = cam.project(T_cw * corners[3]);
  const Eigen::Vector2d br = cam.project(T_cw * corners[1]);
  EXPECT_NEAR(tl.x(), 319.5 - 525.0 * 0.5 / 3.99, 1e-9);
  EXPECT_NEAR(tl.y(), 239.5 - 525.0 * 1.0 / 3.99, 1e-9);
  const RenderedView view = render_view(world, cam, T, RenderOptions{}, 7);
  // Inside the projected leaf (3 px in from its edges): the leaf, red.
  const cv::Rect leaf(
      cv::Point(static_cast<int>(std::ceil(tl.x())) + 3, static_cast<int>(std::ceil(tl.y())) + 3),
      cv::Point(static_cast<int>(std::floor(br.x())) - 3,
                static_cast<int>(std::floor(br.y())) - 3));
  int on_leaf = 0, total = 0;
  for (int r = leaf.y; r < leaf.y + leaf.height; ++r)
    for (int c = leaf.x; c < leaf.x + leaf.width; ++c) {
      const std::int32_t l = view.labels.at<std::int32_t>(r, c);
      ++total;
      on_leaf += l == surface_label(SurfaceKind::door_leaf, 0) ||
                 l == surface_label(SurfaceKind::door_handle, 0);
    }
  EXPECT_EQ(on_leaf, total);
  const cv::Scalar bgr = mean_in(view.image, leaf);
  EXPECT_GT(bgr[2], 90.0);           // red (200, 0, 0) in daylight
  EXPECT_LT(bgr[1], 0.25 * bgr[2]);  // little green
  EXPECT_LT(bgr[0], 0.25 * bgr[2]);  // little blue
  // Just outside the leaf: the white frame (6 cm = 7.9 px wide), then the white wall.
  const int frame_col = static_cast<int>(std::floor(tl.x())) - 4;
  EXPECT_EQ(view.labels.at<std::int32_t>(240, frame_col),
            surface_label(SurfaceKind::door_frame, 0));
  const cv::Scalar wall = mean_in(view.image, cv::Rect(frame_col - 40, 200, 20, 40));
  EXPECT_GT(wall[1], 130.0);
  EXPECT_NEAR(wall[2], wall[1], 25.0);
  // The leaf's vertical edges: the column of the colour change is the projected edge.
  for (const int r : {150, 240, 330}) {
    const int left_edge = static_cast<int>(std::ceil(tl.x()));
    EXPECT_EQ(view.labels.at<std::int32_t>(r, left_edge), surface_label(SurfaceKind::door_leaf, 0));
    EXPECT_NE(view.labels.at<std::int32_t>(r, left_edge - 1),
              surface_label(SurfaceKind::door_leaf, 0));
  }
}

TEST_F(RoomCamera, DeterministicPerSeed) {
  const Eigen::Isometry3d T = looking({3.0, 2.0, 1.3}, {1, 0.3, 0});
  const RenderOptions options;
  const cv::Mat a = render_image(world, cam, T, options, 42);
  const cv::Mat b = render_image(world, cam, T, options, 42);
  const cv::Mat c = render_image(world, cam, T, options, 43);
  ASSERT_EQ(a.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  // Only the noise differs: about sigma * sqrt(2) per channel.
  cv::Mat diff;
  cv::absdiff(a, c, diff);
  EXPECT_LT(cv::mean(diff)[0], 4.0);
  // Without noise two seeds give the same image.
  RenderOptions clean;
  clean.noise_sigma = 0.0;
  EXPECT_EQ(cv::norm(render_image(world, cam, T, clean, 1), render_image(world, cam, T, clean, 2),
                     cv::NORM_INF),
            0.0);
}

TEST_F(RoomCamera, NightIsDarkerAndWarmer) {
  const Eigen::Isometry3d T = looking({2.0, 3.0, 1.3}, {1, 0, 0});
  RenderOptions day, night;
  night.lighting = Lighting::night;
  const cv::Scalar d = cv::mean(render_image(world, cam, T, day, 5));
  const cv::Scalar n = cv::mean(render_image(world, cam, T, night, 5));
  const double day_grey = (d[0] + d[1] + d[2]) / 3, night_grey = (n[0] + n[1] + n[2]) / 3;
  std::cout << "[ light ] mean BGR day " << d << ", night " << n << "\n";
  EXPECT_GT(day_grey, 100.0);
  EXPECT_LT(night_grey, 0.6 * day_grey);
  EXPECT_GT(night_grey, 10.0);
  EXPECT_GT(n[2] / n[0], 1.2 * d[2] / d[0]);  // red over blue: warmer
}

TEST_F(RoomCamera, TexturesAddClutter) {
  const Eigen::Isometry3d T = looking({5.0, 3.0, 1.5}, {-1, 0, 0});
  RenderOptions plain, textured;
  plain.textures = false;
  plain.noise_sigma = textured.noise_sigma = 0.0;
  const cv::Rect wall(200, 150, 240, 120);
  cv::Scalar m, s_plain, s_tex;
  cv::meanStdDev(render_image(world, cam, T, plain, 1)(wall), m, s_plain);
  cv::meanStdDev(render_image(world, cam, T, textured, 1)(wall), m, s_tex);
  EXPECT_LT(s_plain[1], 3.0);
  EXPECT_GT(s_tex[1], s_plain[1] + 1.0);
}

// The render time is measured by comap-bench (BM_RenderOfficeImage), not here.

}  // namespace camera_renderer_test
}  // namespace comap::sim
