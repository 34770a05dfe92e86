#pragma once
// The mesh of one range image with its texture: row-ordered triangulation, then each vertex
// the camera saw takes the camera's colour; the others keep the grey of their intensity. A
// vertex of the virtual axis column takes the mean colour of the straddling returns the camera
// saw.
#include "mesh/mesh.h"
#include "range/range_image.h"
#include "range/row_triangulation.h"

namespace comap::range {

// The triangulator keeps its options and working memory from scan to scan.
mesh::Mesh textured_mesh(const RangeImage& image, RowTriangulator& triangulator);

}  // namespace comap::range
