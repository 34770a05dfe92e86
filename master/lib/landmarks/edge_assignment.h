#pragma once
// The last step of the region growing: edge pixels, which no region grew through, are given
// to a region so that region boxes reach the true outline. Regions first get dense labels;
// then, twice over (an edge line is up to two pixels thick), every unlabelled pixel takes
// the label of its 4-neighbour of the closest cone colour, among the neighbours labelled
// before that pass.
#include <cstdint>
#include <vector>

#include "landmarks/colour_cone.h"
#include "landmarks/union_find.h"

namespace comap::master::landmarks {

struct DenseLabels {
  std::vector<int> label;  // per pixel: index into roots, or -1 (an edge pixel)
  std::vector<int> roots;  // the root pixel of every label, in scan order of first pixels
};

// Labels 0, 1, ... for the regions of `forest`, numbered in scan order.
DenseLabels dense_labels(const std::vector<std::uint8_t>& edge, UnionFind& forest);

// Gives unlabelled pixels (label -1) the label of the closest-coloured labelled neighbour,
// `passes` times; a pixel with no labelled neighbour stays -1.
void assign_edge_pixels(const ConeFeatures& features, std::vector<int>& label, int passes = 2);

}  // namespace comap::master::landmarks
