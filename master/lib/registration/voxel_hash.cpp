#include "registration/voxel_hash.h"

#include <algorithm>

namespace comap::master::registration {

std::uint32_t VoxelHash::insert(std::uint64_t key) {
  for (std::size_t s = slot_of(key);; s = (s + 1) & mask_) {
    Slot& slot = slots_[s];
    if (slot.key == key) return slot.voxel;
    if (slot.key == kEmpty) {
      slot.key = key;
      slot.voxel = static_cast<std::uint32_t>(begin_.size());
      begin_.push_back(0);  // the voxel's count for now
      keys_.push_back(key);
      return slot.voxel;
    }
  }
}

void VoxelHash::allocate(std::size_t entries) {
  std::size_t capacity = 16;
  while (capacity < 2 * entries) capacity *= 2;
  slots_.assign(capacity, Slot{kEmpty, 0});
  mask_ = capacity - 1;
  shift_ = 64;
  for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
}

void VoxelHash::build(const std::vector<Eigen::Vector3f>& points, double cell_size) {
  cell_size_ = static_cast<float>(cell_size);
  inverse_cell_size_ = static_cast<float>(1.0 / cell_size);
  allocate(points.size());
  begin_.clear();
  begin_.reserve(points.size() + 1);
  keys_.clear();
  voxel_of_point_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint32_t v = insert(voxel_key(voxel_of(points[i], inverse_cell_size_)));
    voxel_of_point_[i] = v;
    ++begin_[v];
  }
  // Counts -> exclusive prefix sums, then a counting sort of the point indices.
  std::uint32_t sum = 0;
  for (std::uint32_t& b : begin_) {
    const std::uint32_t count = b;
    b = sum;
    sum += count;
  }
  begin_.push_back(sum);
  // Sized for the points, the table is mostly empty when voxels hold many points: rebuilt
  // for the voxels, it stays in cache during the queries.
  if (slots_.size() > 4 * std::max<std::size_t>(keys_.size(), 8)) {
    allocate(keys_.size());
    for (std::uint32_t v = 0; v < keys_.size(); ++v) {
      std::size_t s = slot_of(keys_[v]);
      while (slots_[s].key != kEmpty) s = (s + 1) & mask_;
      slots_[s] = Slot{keys_[v], v};
    }
  }
  order_.resize(points.size());
  std::vector<std::uint32_t>& next = voxel_of_point_;  // reused as the fill cursor below
  std::vector<std::uint32_t> cursor(begin_.begin(), begin_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i)
    order_[cursor[next[i]]++] = static_cast<std::uint32_t>(i);
}

void voxel_downsample(const std::vector<Eigen::Vector3f>& points, double voxel_size,
                      std::vector<Eigen::Vector3f>& out) {
  out.clear();
  if (voxel_size <= 0.0) {
    out = points;
    return;
  }
  VoxelHash hash;
  hash.build(points, voxel_size);
  out.reserve(hash.voxel_count());
  // Voxels are numbered in order of first appearance, so this keeps the scan's order.
  const auto& order = hash.order();
  for (std::uint32_t v = 0; v < hash.voxel_count(); ++v) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const std::uint32_t b = hash.voxel_begin(v), e = hash.voxel_begin(v + 1);
    for (std::uint32_t k = b; k < e; ++k) sum += points[order[k]].cast<double>();
    out.push_back((sum / static_cast<double>(e - b)).cast<float>());
  }
}

}  // namespace comap::master::registration
