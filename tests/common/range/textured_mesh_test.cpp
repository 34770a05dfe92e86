// The textured mesh: every vertex the camera saw takes its camera colour, the others keep
// their intensity grey, and the apex of the virtual axis column takes the mean camera colour
// of the straddling returns the camera saw (not of a missing one).
#include "range/textured_mesh.h"

#include <gtest/gtest.h>

#include <cmath>

namespace comap::range {
namespace textured_mesh_test {

using Rgb = std::array<std::uint8_t, 3>;

// A wall 3 m ahead seen by the RoSi (400 beams: beams 199 and 200 straddle the axis), grey
// 200 in the intensities, camera colour (10, 20, 30) except beam 200's (30, 40, 50).
RangeImage textured_wall() {
  RangeImage image = RosiModel{}.empty_image();
  image.intensities.assign(image.size(), 200);
  image.colours_rgb.assign(3 * image.size(), 0);
  image.colour_seen.assign(image.size(), 1);
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * image.cols + c;
      image.ranges[i] = 3.0f / std::cos(image.beam_angles[c]);
      const Rgb rgb = c == 200 ? Rgb{30, 40, 50} : Rgb{10, 20, 30};
      for (int ch = 0; ch < 3; ++ch) image.colours_rgb[3 * i + ch] = rgb[ch];
    }
  return image;
}

void set_beam(RangeImage& image, int beam, float range, std::uint8_t seen) {
  for (int r = 0; r < image.rows; ++r) {
    const std::size_t i = static_cast<std::size_t>(r) * image.cols + beam;
    image.ranges[i] = range;
    image.colour_seen[i] = seen;
    if (range == 0.0f) image.intensities[i] = 0;
    if (!seen)
      for (int ch = 0; ch < 3; ++ch) image.colours_rgb[3 * i + ch] = 0;
  }
}

std::vector<Rgb> apex_colours(const mesh::Mesh& mesh) {
  std::vector<Rgb> colours;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    if (std::hypot(mesh.vertices[v].y(), mesh.vertices[v].z()) < 1e-6f)
      colours.push_back(mesh.colours[v]);
  return colours;
}

TEST(TexturedMesh, SeenVerticesTakeTheirCameraColour) {
  const RangeImage image = textured_wall();
  RowTriangulator triangulator;
  const mesh::Mesh mesh = textured_mesh(image, triangulator);
  ASSERT_EQ(mesh.colours.size(), mesh.vertices.size());
  const std::vector<std::int32_t>& vertex_of_pixel = triangulator.vertex_of_pixel();
  for (std::size_t i = 0; i < image.size(); i += 97) {
    const Rgb expected = {image.colours_rgb[3 * i], image.colours_rgb[3 * i + 1],
                          image.colours_rgb[3 * i + 2]};
    ASSERT_GE(vertex_of_pixel[i], 0);
    EXPECT_EQ(mesh.colours[vertex_of_pixel[i]], expected) << i;
  }
}

TEST(TexturedMesh, ApexTakesTheCameraColourOfTheReturnsThatExist) {
  RowTriangulator triangulator;
  // Both straddling returns seen: their mean.
  std::vector<Rgb> apex = apex_colours(textured_mesh(textured_wall(), triangulator));
  ASSERT_FALSE(apex.empty());
  for (const Rgb& c : apex) EXPECT_EQ(c, (Rgb{20, 30, 40}));
  // Beam 199 missing: beam 200's colour.
  RangeImage missing = textured_wall();
  set_beam(missing, 199, 0.0f, 0);
  apex = apex_colours(textured_mesh(missing, triangulator));
  ASSERT_FALSE(apex.empty());
  for (const Rgb& c : apex) EXPECT_EQ(c, (Rgb{30, 40, 50}));
  // Beam 199 returned but the camera did not see it: beam 200's colour too.
  RangeImage unseen = textured_wall();
  set_beam(unseen, 199, 3.0f / std::cos(unseen.beam_angles[199]), 0);
  apex = apex_colours(textured_mesh(unseen, triangulator));
  ASSERT_FALSE(apex.empty());
  for (const Rgb& c : apex) EXPECT_EQ(c, (Rgb{30, 40, 50}));
  // Neither seen: the intensity grey stays.
  set_beam(unseen, 200, 3.0f / std::cos(unseen.beam_angles[200]), 0);
  apex = apex_colours(textured_mesh(unseen, triangulator));
  ASSERT_FALSE(apex.empty());
  for (const Rgb& c : apex) EXPECT_EQ(c, (Rgb{200, 200, 200}));
}

}  // namespace textured_mesh_test
}  // namespace comap::range
