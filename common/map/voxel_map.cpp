#include "map/voxel_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace comap::map {
namespace {

constexpr std::int32_t kOffset = VoxelMap::kMaxVoxelIndex + 1;  // 2^20
constexpr float kLimit = static_cast<float>(kOffset);
constexpr std::size_t kInitialSlots = std::size_t{1} << 10;
// Home slots come from a 32-bit tag, so the table stays below 2^32 slots.
constexpr std::size_t kMaxVoxels = std::size_t{1} << 31;

// floor() for |v| < 2^20 without a libm call (the baseline x86-64 ISA has no roundss).
inline std::int32_t floor_to_int(float v) {
  const auto i = static_cast<std::int32_t>(v);
  return i - static_cast<std::int32_t>(v < static_cast<float>(i));
}

// 21 bits per axis, biased to unsigned.
inline std::uint64_t pack(std::int32_t x, std::int32_t y, std::int32_t z) {
  return (static_cast<std::uint64_t>(x + kOffset) << 42) |
         (static_cast<std::uint64_t>(y + kOffset) << 21) | static_cast<std::uint64_t>(z + kOffset);
}

// The murmur3 finalizer, folded to 32 bits: neighbouring voxels land in unrelated slots.
inline std::uint32_t tag_of(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdULL;
  k ^= k >> 33;
  k *= 0xc4ceb9fe1a85ec53ULL;
  k ^= k >> 33;
  return static_cast<std::uint32_t>(k >> 32);
}

inline bool in_extent(const Eigen::Vector3f& v) {
  // Written so that NaN fails every comparison.
  return v.x() >= -kLimit && v.x() < kLimit && v.y() >= -kLimit && v.y() < kLimit &&
         v.z() >= -kLimit && v.z() < kLimit;
}

}  // namespace

VoxelMap::VoxelMap(double voxel_size)
    : voxel_size_(voxel_size), inv_voxel_size_(static_cast<float>(1.0 / voxel_size)) {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size))
    throw std::invalid_argument(
        "VoxelMap: voxel size must be a positive finite number of "
        "metres, got " +
        std::to_string(voxel_size));
  rehash(kInitialSlots);
}

// Why 7 sigma: a surface seen with range noise sigma is a band about 6 sigma thick
// (+-3 sigma). Voxels thinner than that band stack several layers of centroids along the
// normal, each averaging few points; at 7 sigma a surface patch mostly falls into one
// layer, and where the band straddles a voxel face the two half-band centroids sit only
// ~0.8 sigma off the surface. Upward the bound is geometric: a centroid never leaves its
// voxel, so at an edge, a corner or on a curved surface it can be up to the half-diagonal
// (sqrt(3)/2 * size) away from the surface. For the RoSi's 5 mm noise, 7 sigma = 3.5 cm:
// half-diagonal 3.0 cm plus the averaged noise sigma/sqrt(n) keeps a map point within
// 5 cm of its surface. The size never drops below 1 cm (the sensor's 10 mm range
// resolution; finer voxels only multiply memory).
double VoxelMap::voxel_size_for(double range_noise_sigma) {
  if (!(range_noise_sigma > 0.0) || !std::isfinite(range_noise_sigma))
    throw std::invalid_argument("VoxelMap::voxel_size_for: range noise must be positive, got " +
                                std::to_string(range_noise_sigma));
  return std::max(7.0 * range_noise_sigma, 0.01);
}

std::size_t VoxelMap::find_slot(std::uint64_t key) const {
  const std::uint32_t tag = tag_of(key);
  std::size_t i = tag & mask_;
  for (;; i = (i + 1) & mask_) {
    const Slot& s = slots_[i];
    if (s.index == kEmpty || (s.tag == tag && voxels_[s.index].key == key)) return i;
  }
}

void VoxelMap::rehash(std::size_t capacity) {
  std::vector<Slot> old(capacity, Slot{0, kEmpty});
  old.swap(slots_);
  mask_ = capacity - 1;
  for (const Slot& s : old) {
    if (s.index == kEmpty) continue;
    std::size_t i = s.tag & mask_;
    while (slots_[i].index != kEmpty) i = (i + 1) & mask_;
    slots_[i] = s;
  }
}

void VoxelMap::reserve(std::size_t voxels) {
  if (voxels > kMaxVoxels) throw std::length_error("VoxelMap: more than 2^31 voxels");
  std::size_t capacity = slots_.size();
  while (capacity < 2 * voxels) capacity *= 2;
  if (capacity != slots_.size()) rehash(capacity);
  voxels_.reserve(voxels);
}

void VoxelMap::make_room(std::size_t more) {
  // Worst case every point opens a voxel. The table stays at load <= 1/2; the voxel
  // vector grows geometrically (reserve() alone would grow it by exactly one scan each
  // time). Untouched reserved memory costs no page faults.
  const std::size_t needed = voxels_.size() + more;
  if (needed > kMaxVoxels) throw std::length_error("VoxelMap: more than 2^31 voxels");
  std::size_t capacity = slots_.size();
  while (capacity < 2 * needed) capacity *= 2;
  if (capacity != slots_.size()) rehash(capacity);
  if (voxels_.capacity() < needed) voxels_.reserve(std::max(needed, 2 * voxels_.capacity()));
}

void VoxelMap::insert(const std::vector<Eigen::Vector3f>& points_sensor,
                      const Eigen::Isometry3d& T_world_sensor,
                      const std::vector<std::uint8_t>* intensities) {
  if (intensities && intensities->size() != points_sensor.size())
    throw std::invalid_argument("VoxelMap::insert: " + std::to_string(intensities->size()) +
                                " intensities for " + std::to_string(points_sensor.size()) +
                                " points");
  const Eigen::Matrix3f R = T_world_sensor.linear().cast<float>();
  const Eigen::Vector3f t = T_world_sensor.translation().cast<float>();
  const std::uint8_t* intensity = intensities ? intensities->data() : nullptr;

  make_room(points_sensor.size());

  // Scan-ordered points are spatially coherent: consecutive points often share a voxel,
  // which then costs no probe at all.
  bool have_last = false;
  std::uint64_t last_key = 0;
  std::uint32_t last_index = 0;
  std::uint64_t fused = 0;
  const std::size_t n = points_sensor.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f q = R * points_sensor[i] + t;
    const Eigen::Vector3f v = q * inv_voxel_size_;
    if (!in_extent(v)) continue;
    const std::uint64_t key = pack(floor_to_int(v.x()), floor_to_int(v.y()), floor_to_int(v.z()));
    std::uint32_t index;
    if (have_last && key == last_key) {
      index = last_index;
    } else {
      Slot& slot = slots_[find_slot(key)];
      if (slot.index == kEmpty) {  // room was made above: no rehash here
        slot = Slot{tag_of(key), static_cast<std::uint32_t>(voxels_.size())};
        voxels_.emplace_back().key = key;
      }
      index = slot.index;
      have_last = true;
      last_key = key;
      last_index = index;
    }
    Voxel& voxel = voxels_[index];
    ++voxel.hits;
    voxel.centroid += (q - voxel.centroid) * (1.0f / static_cast<float>(voxel.hits));
    if (intensity) {
      ++voxel.intensity_hits;
      voxel.intensity += (static_cast<float>(intensity[i]) - voxel.intensity) /
                         static_cast<float>(voxel.intensity_hits);
    }
    ++fused;
  }
  points_inserted_ += fused;
}

std::vector<Eigen::Vector3f> VoxelMap::points() const {
  std::vector<Eigen::Vector3f> out;
  out.reserve(voxels_.size());
  for (const Voxel& v : voxels_) out.push_back(v.centroid);
  return out;
}

std::vector<Eigen::Vector3f> VoxelMap::points_in_box(const Eigen::Vector3f& min,
                                                     const Eigen::Vector3f& max) const {
  std::vector<Eigen::Vector3f> out;
  if (!((min.array() <= max.array()).all())) return out;  // also rejects NaN corners
  auto inside = [&](const Eigen::Vector3f& p) {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  };

  // A small box is answered by looking up its cells (a centroid lies in its own cell);
  // a large one by a linear pass. Either way the output keeps insertion order. The cell
  // range grows by one cell each way: a float centroid may round just across its cell face.
  const Eigen::Vector3f lo =
      (min * inv_voxel_size_ - Eigen::Vector3f::Ones()).cwiseMax(-kLimit).cwiseMin(kLimit - 1);
  const Eigen::Vector3f hi =
      (max * inv_voxel_size_ + Eigen::Vector3f::Ones()).cwiseMax(-kLimit).cwiseMin(kLimit - 1);
  const std::int32_t x0 = floor_to_int(lo.x()), y0 = floor_to_int(lo.y()),
                     z0 = floor_to_int(lo.z());
  const std::int32_t x1 = floor_to_int(hi.x()), y1 = floor_to_int(hi.y()),
                     z1 = floor_to_int(hi.z());
  const double cells = double(x1 - x0 + 1) * double(y1 - y0 + 1) * double(z1 - z0 + 1);
  if (cells * 4 < static_cast<double>(voxels_.size())) {
    std::vector<std::uint32_t> hits;
    for (std::int32_t x = x0; x <= x1; ++x)
      for (std::int32_t y = y0; y <= y1; ++y)
        for (std::int32_t z = z0; z <= z1; ++z) {
          const Slot& s = slots_[find_slot(pack(x, y, z))];
          if (s.index != kEmpty && inside(voxels_[s.index].centroid)) hits.push_back(s.index);
        }
    std::sort(hits.begin(), hits.end());
    out.reserve(hits.size());
    for (std::uint32_t i : hits) out.push_back(voxels_[i].centroid);
    return out;
  }
  for (const Voxel& v : voxels_)
    if (inside(v.centroid)) out.push_back(v.centroid);
  return out;
}

Eigen::AlignedBox3f VoxelMap::bounds() const {
  Eigen::AlignedBox3f box;  // empty
  for (const Voxel& v : voxels_) box.extend(v.centroid);
  return box;
}

}  // namespace comap::map
