#pragma once
// Level 1 of the region growing: seeded growth in scan order. Every pixel that is no edge
// pixel and not yet taken seeds a region; a 4-neighbour joins when it is no edge pixel, its
// cone colour is within the neighbour tolerance of the pixel it is reached from and within
// the mean tolerance of the region's running mean. The second test stops a chain of small
// steps (a blurred boundary, a slow drift) from carrying a region into the next one, so
// level 1 over-segments rather than leaks; level 2 (false_boundary_merging.h) repairs that.
#include "landmarks/colour_cone.h"
#include "landmarks/region_growing.h"
#include "landmarks/union_find.h"

namespace comap::master::landmarks {

struct Level1Tolerances {
  float neighbour = 0.0f;  // cone distance to the pixel a joining pixel is reached from
  float mean = 0.0f;       // cone distance to the region's running mean
};

// The options' tolerances, never below the noise (`noise_sigma` of V before the gain,
// amplified by the gain: dark frames are noisier after it).
Level1Tolerances level1_tolerances(const RegionGrowingOptions& options, double gain,
                                   double noise_sigma);

// The level-1 regions as a forest whose every grown pixel points at its seed (the root).
// Edge pixels stay roots of their own and belong to no region.
UnionFind grow_level1(const ConeFeatures& features, const Level1Tolerances& tolerances);

// Regions of a forest: the roots that are no edge pixels.
int count_regions(const std::vector<std::uint8_t>& edge, UnionFind& forest);

}  // namespace comap::master::landmarks
