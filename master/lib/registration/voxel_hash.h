#pragma once
// A flat voxel hash of a point set, the nearest-neighbour structure of registration (the idea
// of KISS-ICP's VoxelHashMap, Vizzo et al. 2023: points bucketed by integer voxel, neighbours
// found in the 27 voxels around a query; built here as flat arrays instead of a map of
// vectors). Voxel (i, j, k) = floor(p / cell_size) packs into one 64-bit key (21 bits per
// axis: +-2^20 voxels); an open-addressing table (power-of-two size, load <= 1/2, linear
// probing; sized for the voxels once they are known) maps the key to the voxel's range in
// `order`, the point indices sorted voxel by
// voxel (a counting sort). Building costs two passes over the points and no per-point
// allocation; a lookup is one hash and usually one probe.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "map/voxel_key.h"

namespace comap::master::registration {

struct VoxelCoord {
  std::int32_t x, y, z;
};

inline VoxelCoord voxel_of(const Eigen::Vector3f& p, float inverse_cell_size) {
  return {static_cast<std::int32_t>(std::floor(p.x() * inverse_cell_size)),
          static_cast<std::int32_t>(std::floor(p.y() * inverse_cell_size)),
          static_cast<std::int32_t>(std::floor(p.z() * inverse_cell_size))};
}

// map/voxel_key.h: never equals VoxelHash::kEmpty (bit 63 stays clear).
inline std::uint64_t voxel_key(const VoxelCoord& v) { return map::pack_voxel_key(v.x, v.y, v.z); }

class VoxelHash {
 public:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static constexpr std::uint32_t kNone = ~std::uint32_t{0};

  // Buckets `points` (keeps no reference to them). Reuses its capacity.
  void build(const std::vector<Eigen::Vector3f>& points, double cell_size);

  // The voxel's index or kNone.
  std::uint32_t find(std::uint64_t key) const {
    if (slots_.empty()) return kNone;
    for (std::size_t s = slot_of(key);; s = (s + 1) & mask_) {
      const Slot& slot = slots_[s];
      if (slot.key == key) return slot.voxel;
      if (slot.key == kEmpty) return kNone;
    }
  }
  // The points of voxel `voxel` are order()[voxel_begin(voxel) .. voxel_begin(voxel + 1)).
  std::uint32_t voxel_begin(std::uint32_t voxel) const { return begin_[voxel]; }
  const std::vector<std::uint32_t>& order() const { return order_; }
  std::size_t voxel_count() const { return begin_.empty() ? 0 : begin_.size() - 1; }
  float cell_size() const { return cell_size_; }
  float inverse_cell_size() const { return inverse_cell_size_; }

 private:
  struct Slot {
    std::uint64_t key;
    std::uint32_t voxel;
  };
  std::size_t slot_of(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_) & mask_;
  }
  // Inserts when absent; returns the voxel index.
  std::uint32_t insert(std::uint64_t key);
  // An empty table for this many entries (load <= 1/2).
  void allocate(std::size_t entries);

  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  int shift_ = 64;
  std::vector<std::uint32_t> begin_;  // voxel -> first position in order_, plus one end
  std::vector<std::uint32_t> order_;
  std::vector<std::uint64_t> keys_;            // voxel -> key
  std::vector<std::uint32_t> voxel_of_point_;  // scratch
  float cell_size_ = 1.0f, inverse_cell_size_ = 1.0f;
};

// One centroid per voxel of `voxel_size` (in order of first appearance), into `out` (cleared;
// its capacity reused). voxel_size <= 0 copies the points.
void voxel_downsample(const std::vector<Eigen::Vector3f>& points, double voxel_size,
                      std::vector<Eigen::Vector3f>& out);

}  // namespace comap::master::registration
