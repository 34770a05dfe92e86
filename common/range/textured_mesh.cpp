#include "range/textured_mesh.h"

namespace comap::range {

mesh::Mesh textured_mesh(const RangeImage& image, RowTriangulator& triangulator) {
  mesh::Mesh mesh;
  triangulator.triangulate(image, mesh);
  if (image.colours_rgb.empty()) return mesh;
  if (mesh.colours.size() != mesh.vertices.size())
    mesh.colours.assign(mesh.vertices.size(), {128, 128, 128});
  const auto& vertex_of_pixel = triangulator.vertex_of_pixel();
  for (std::size_t i = 0; i < vertex_of_pixel.size(); ++i) {
    const std::int32_t v = vertex_of_pixel[i];
    if (v < 0 || !image.colour_seen[i]) continue;
    mesh.colours[v] = {image.colours_rgb[3 * i], image.colours_rgb[3 * i + 1],
                       image.colours_rgb[3 * i + 2]};
  }
  // A virtual apex is no pixel's: the mean colour of its straddling returns that the camera
  // saw (a missing return, or one the camera did not see, has no colour).
  for (const VirtualApex& apex : triangulator.virtual_apices()) {
    int sum[3] = {0, 0, 0}, seen = 0;
    for (const std::int32_t p : apex.pixels) {
      if (p < 0 || !image.colour_seen[p]) continue;
      for (int ch = 0; ch < 3; ++ch)
        sum[ch] += image.colours_rgb[3 * static_cast<std::size_t>(p) + ch];
      ++seen;
    }
    if (seen == 0) continue;
    for (int ch = 0; ch < 3; ++ch)
      mesh.colours[apex.vertex][ch] = static_cast<std::uint8_t>((sum[ch] + seen / 2) / seen);
  }
  return mesh;
}

}  // namespace comap::range
