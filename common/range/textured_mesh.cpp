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
  return mesh;
}

}  // namespace comap::range
