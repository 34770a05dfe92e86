// The segmentation of a small synthetic textured range image: a red and a blue wall side by
// side 3 m away, a red box in front of the red wall, a green speck. Regions stop at the
// colour step and at the depth jump, take a blended boundary column that is nearer their
// colour, go on where the camera did not see by intensity, and the speck is dropped.
#include "range_region_growing.h"

#include <gtest/gtest.h>

#include <array>
#include <set>

namespace comap::slave {
namespace range_region_growing_test {

constexpr int kRows = 40, kCols = 60;
constexpr int kBoxRow = 25;     // rows from here on, red columns: the box, 1 m nearer
constexpr int kStepCol = 30;    // columns from here on: the blue wall
constexpr int kUnseenRows = 4;  // the camera did not see the first rows

using Rgb = std::array<std::uint8_t, 3>;

struct Scene {
  range::RangeImage image;
  int at(int r, int c) const { return r * kCols + c; }
};

// `blend`: the colour of the column just before the step (the red side's last column).
Scene make_scene(const Rgb& blend) {
  range::RosiModel model;
  model.rows = kRows;
  model.beams = kCols;
  model.fan_degrees = 0.25 * kCols;
  model.rotation_degrees = 0.5 * kRows;  // not a half turn: no seam
  Scene s{model.empty_image()};
  range::RangeImage& image = s.image;
  image.intensities.assign(image.size(), 0);
  image.colours_rgb.assign(3 * image.size(), 0);
  image.colour_seen.assign(image.size(), 0);
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kCols; ++c) {
      const int i = s.at(r, c);
      const Eigen::Vector3f d = range::beam_point(1.0f, image.beam_angles[c], image.row_angles[r]);
      const bool red = c < kStepCol;
      const bool box = red && r >= kBoxRow;
      image.ranges[i] = (box ? 2.0f : 3.0f) / d.x();
      image.intensities[i] = red ? 100 : 200;
      Rgb rgb = red ? Rgb{200, 40, 40} : Rgb{40, 40, 200};
      if (c == kStepCol - 1 && !box) rgb = blend;
      if (r >= 10 && r < 12 && c >= 45 && c < 47) rgb = {40, 200, 40};  // the speck: 4 returns
      if (r < kUnseenRows) continue;
      image.colour_seen[i] = 1;
      for (int ch = 0; ch < 3; ++ch) image.colours_rgb[3 * i + ch] = rgb[ch];
    }
  return s;
}

RangeRegions grow(const Scene& s) {
  const FeatureExtractionOptions options;
  const TexturedReturns returns(s.image, options.continuity());
  return grow_range_regions(returns, options);
}

int count(const RangeRegions& regions, int label) {
  int n = 0;
  for (const std::int32_t l : regions.label) n += l == label;
  return n;
}

TEST(RangeRegionGrowing, StopsAtTheColourStepAndTheDepthJump) {
  const Scene s = make_scene({200, 40, 40});  // no blend: a sharp step
  const RangeRegions regions = grow(s);
  const int wall = regions.label[s.at(10, 10)];
  const int blue = regions.label[s.at(20, 50)];
  const int box = regions.label[s.at(30, 10)];
  ASSERT_GE(wall, 0);
  ASSERT_GE(blue, 0);
  ASSERT_GE(box, 0);
  EXPECT_NE(wall, blue) << "leaked across the colour step";
  EXPECT_NE(wall, box) << "leaked across the depth jump";
  // The red wall is one region: its seen returns, and the unseen rows above it (carried on by
  // intensity; the blue wall's unseen rows differ in intensity and stay out).
  EXPECT_EQ(count(regions, wall), kBoxRow * kStepCol);
  EXPECT_EQ(regions.label[s.at(0, 5)], wall);
  EXPECT_NE(regions.label[s.at(0, 50)], wall);
  EXPECT_EQ(count(regions, box), (kRows - kBoxRow) * kStepCol);
  // Region bookkeeping: its returns in `order`, all of the seen ones grown by colour.
  const RangeRegion& r = regions.regions[wall];
  EXPECT_EQ(r.size(), kBoxRow * kStepCol);
  EXPECT_EQ(r.coloured, (kBoxRow - kUnseenRows) * kStepCol);
  std::set<int> returns(regions.order.begin() + r.begin, regions.order.begin() + r.end);
  EXPECT_EQ(returns.size(), static_cast<std::size_t>(r.size()));
  for (const int i : returns) EXPECT_EQ(regions.label[i], wall);
  EXPECT_TRUE(regions.core[s.at(10, 10)]);
  EXPECT_FALSE(regions.core[s.at(0, 10)]);
}

TEST(RangeRegionGrowing, TheBoundaryRingTakesABlendNearerTheRegion) {
  // Mostly red: the red wall's ring takes the blended column; mostly blue: it does not.
  const Scene reddish = make_scene({150, 40, 80});
  const RangeRegions a = grow(reddish);
  const int wall = a.label[reddish.at(10, 10)];
  EXPECT_EQ(a.label[reddish.at(10, kStepCol - 1)], wall);
  EXPECT_FALSE(a.core[reddish.at(10, kStepCol - 1)]);  // a ring return, not grown by colour
  EXPECT_EQ(a.regions[wall].coloured, (kBoxRow - kUnseenRows) * (kStepCol - 1));

  const Scene bluish = make_scene({60, 40, 180});
  const RangeRegions b = grow(bluish);
  EXPECT_NE(b.label[bluish.at(10, kStepCol - 1)], b.label[bluish.at(10, 10)]);
}

TEST(RangeRegionGrowing, SmallRegionsAreDropped) {
  const Scene s = make_scene({200, 40, 40});
  const RangeRegions regions = grow(s);
  EXPECT_EQ(regions.label[s.at(10, 45)], -1);  // the speck
  EXPECT_GE(regions.dropped, 1);
  int dropped = 0;
  for (const RangeRegion& r : regions.regions) {
    dropped += r.dropped;
    if (r.dropped) continue;
    EXPECT_GE(r.size(), FeatureExtractionOptions{}.min_pixels);
  }
  EXPECT_EQ(dropped, regions.dropped);
}

TEST(RangeRegionGrowing, NeedsColours) {
  Scene s = make_scene({200, 40, 40});
  s.image.colours_rgb.clear();
  s.image.colour_seen.clear();
  EXPECT_THROW(TexturedReturns(s.image, range::EdgeContinuity{}), std::invalid_argument);
}

}  // namespace range_region_growing_test
}  // namespace comap::slave
