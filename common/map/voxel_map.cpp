#include "map/voxel_map.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "map/voxel_key.h"

namespace comap::map {
namespace {

constexpr std::int32_t kOffset = VoxelMap::kMaxVoxelIndex + 1;  // 2^20
static_assert(kOffset == kVoxelKeyBias, "the map spans what a voxel key packs");
constexpr float kLimit = static_cast<float>(kOffset);
constexpr std::size_t kInitialSlots = std::size_t{1} << 10;
// Home slots come from a 32-bit tag, so the table stays below 2^32 slots.
constexpr std::size_t kMaxVoxels = std::size_t{1} << 31;

// floor() for |v| < 2^20 without a libm call (the baseline x86-64 ISA has no roundss).
inline std::int32_t floor_to_int(float v) {
  const auto i = static_cast<std::int32_t>(v);
  return i - static_cast<std::int32_t>(v < static_cast<float>(i));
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

void check_count(std::size_t got, std::size_t per_point, std::size_t points, const char* field,
                 const char* verb) {
  if (got == 0 || got == per_point * points) return;
  throw std::invalid_argument(std::string("VoxelMap::") + verb + ": " + field + " has " +
                              std::to_string(got) + " entries for " + std::to_string(points) +
                              " points (empty or " + std::to_string(per_point) + " per point)");
}

void check_sizes(const ScanPoints& scan, const char* verb) {
  const std::size_t n = scan.points.size();
  check_count(scan.intensities.size(), 1, n, "intensities", verb);
  check_count(scan.colours_rgb.size(), 3, n, "colours_rgb", verb);
  check_count(scan.colour_seen.size(), 1, n, "colour_seen", verb);
  if (scan.colours_rgb.empty() != scan.colour_seen.empty())
    throw std::invalid_argument(std::string("VoxelMap::") + verb +
                                ": colours_rgb and colour_seen must both be given or both empty");
}

// ceil(a / 2^shift) <= b, without overflow.
inline bool at_most(std::uint64_t a, int shift, std::uint64_t b) {
  return (a >> shift) + ((a & ((std::uint64_t{1} << shift) - 1)) != 0) <= b;
}

// The sums are ones that voxel.hits points can have: each offset <= 2^24 (fine) and 2^16
// (coarse), each intensity and colour channel <= 255. A remove() that subtracted more than
// was there wraps a sum around to a huge value and fails this.
bool holds_its_sums(const Voxel& v) {
  if (v.intensity_hits > v.hits || v.colour_hits > v.hits || v.scans > v.hits ||
      (v.hits > 0) != (v.scans > 0))
    return false;
  for (std::uint64_t s : v.sum)
    if (!at_most(s, 24, v.hits)) return false;
  for (std::uint64_t s : v.sum_sq)
    if (!at_most(s, 32, v.hits)) return false;
  if (v.intensity_sum > 255 * std::uint64_t{v.intensity_hits}) return false;
  for (std::uint64_t s : v.colour_sum)
    if (s > 255 * std::uint64_t{v.colour_hits}) return false;
  return true;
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

std::uint32_t VoxelMap::next_stamp() {
  if (++stamp_ == 0) {  // after 2^32 calls: no stale stamp may equal a new one
    for (Voxel& v : voxels_) v.stamp = 0;
    stamp_ = 1;
  }
  return stamp_;
}

template <bool kAdd>
std::size_t VoxelMap::accumulate(const View& scan, const Eigen::Isometry3d& T_world_sensor,
                                 std::size_t end, std::vector<std::uint32_t>* touched) {
  const Eigen::Matrix3f R = T_world_sensor.linear().cast<float>();
  const Eigen::Vector3f t = T_world_sensor.translation().cast<float>();
  const Eigen::Vector3f* points = scan.points;
  const std::uint8_t* intensity = scan.intensities;
  const std::uint8_t* rgb = scan.colours_rgb;
  const std::uint8_t* seen = scan.colour_seen;
  const std::uint32_t stamp = next_stamp();

  // Scan-ordered points are spatially coherent: consecutive points often share a voxel,
  // which then costs no probe at all.
  bool have_last = false;
  std::uint64_t last_key = 0;
  std::uint32_t last_index = 0;
  std::uint64_t fused = 0;
  std::size_t i = 0;
  for (; i < end; ++i) {
    const Eigen::Vector3f q = R * points[i] + t;
    const Eigen::Vector3f v = q * inv_voxel_size_;
    if (!in_extent(v)) continue;
    const std::int32_t ix = floor_to_int(v.x()), iy = floor_to_int(v.y()), iz = floor_to_int(v.z());
    const std::uint64_t key = pack_voxel_key(ix, iy, iz);
    std::uint32_t index;
    if (have_last && key == last_key) {
      index = last_index;
    } else {
      Slot& slot = slots_[find_slot(key)];
      if (slot.index == kEmpty) {
        if constexpr (!kAdd) break;  // not in the map: the caller rolls back
        slot = Slot{tag_of(key), static_cast<std::uint32_t>(voxels_.size())};
        voxels_.emplace_back().key = key;  // room was made by the caller: no rehash here
      }
      index = slot.index;
      have_last = true;
      last_key = key;
      last_index = index;
    }
    Voxel& voxel = voxels_[index];
    const bool has_colour = seen && seen[i];
    if constexpr (!kAdd) {
      // A count that would go below zero: this point was never fused here.
      if (voxel.hits == 0 || (intensity && voxel.intensity_hits == 0) ||
          (has_colour && voxel.colour_hits == 0) || (voxel.stamp != stamp && voxel.scans == 0))
        break;
    }
    if (voxel.stamp != stamp) {
      voxel.stamp = stamp;
      if constexpr (kAdd)
        ++voxel.scans;
      else
        --voxel.scans;
      if (touched) touched->push_back(index);
    }
    // The offset inside the voxel, v - floor(v), is exact in float for |v| >= 1 and for
    // v in [0, 1) (Sterbenz); in (-1, 0) it may round up to 1, still in range.
    const float f[3] = {v.x() - static_cast<float>(ix), v.y() - static_cast<float>(iy),
                        v.z() - static_cast<float>(iz)};
    std::uint64_t u[3], c[3];
    for (int k = 0; k < 3; ++k) {
      // f * 2^24 is exact in float; truncating it only drops bits below 2^-24 voxel, which
      // a float offset has only for |v| < 1.
      u[k] = static_cast<std::uint32_t>(f[k] * static_cast<float>(kFineScale));
      c[k] = (u[k] + 128) >> 8;  // 2^-16 voxel, <= 2^16
    }
    const std::uint64_t sq[6] = {c[0] * c[0], c[0] * c[1], c[0] * c[2],
                                 c[1] * c[1], c[1] * c[2], c[2] * c[2]};
    // Unsigned arithmetic is modular: a subtraction is undone exactly by the addition.
    if constexpr (kAdd) {
      ++voxel.hits;
      for (int k = 0; k < 3; ++k) voxel.sum[k] += u[k];
      for (int k = 0; k < 6; ++k) voxel.sum_sq[k] += sq[k];
      if (intensity) {
        ++voxel.intensity_hits;
        voxel.intensity_sum += intensity[i];
      }
      if (has_colour) {
        ++voxel.colour_hits;
        for (int k = 0; k < 3; ++k) voxel.colour_sum[k] += rgb[3 * i + k];
      }
    } else {
      --voxel.hits;
      for (int k = 0; k < 3; ++k) voxel.sum[k] -= u[k];
      for (int k = 0; k < 6; ++k) voxel.sum_sq[k] -= sq[k];
      if (intensity) {
        --voxel.intensity_hits;
        voxel.intensity_sum -= intensity[i];
      }
      if (has_colour) {
        --voxel.colour_hits;
        for (int k = 0; k < 3; ++k) voxel.colour_sum[k] -= rgb[3 * i + k];
      }
    }
    ++fused;
  }
  if constexpr (kAdd)
    points_inserted_ += fused;
  else
    points_inserted_ -= fused;
  return i;
}

VoxelMap::View VoxelMap::view(const ScanPoints& scan, const char* verb) {
  check_sizes(scan, verb);
  auto data = [](const std::vector<std::uint8_t>& v) { return v.empty() ? nullptr : v.data(); };
  return {scan.points.data(), data(scan.intensities), data(scan.colours_rgb),
          data(scan.colour_seen)};
}

void VoxelMap::insert(const ScanPoints& scan, const Eigen::Isometry3d& T_world_sensor) {
  const View v = view(scan, "insert");
  make_room(scan.points.size());
  accumulate<true>(v, T_world_sensor, scan.points.size(), nullptr);
}

void VoxelMap::insert(const std::vector<Eigen::Vector3f>& points_sensor,
                      const Eigen::Isometry3d& T_world_sensor,
                      const std::vector<std::uint8_t>* intensities) {
  if (intensities && intensities->size() != points_sensor.size())
    throw std::invalid_argument("VoxelMap::insert: intensities has " +
                                std::to_string(intensities->size()) + " entries for " +
                                std::to_string(points_sensor.size()) + " points");
  make_room(points_sensor.size());
  accumulate<true>(
      View{points_sensor.data(), intensities ? intensities->data() : nullptr, nullptr, nullptr},
      T_world_sensor, points_sensor.size(), nullptr);
}

void VoxelMap::remove(const ScanPoints& scan, const Eigen::Isometry3d& T_world_sensor_old) {
  const View v = view(scan, "remove");
  std::vector<std::uint32_t> touched;
  const std::size_t n = scan.points.size();
  const std::size_t stop = accumulate<false>(v, T_world_sensor_old, n, &touched);
  bool fits = stop == n;
  for (std::size_t k = 0; fits && k < touched.size(); ++k)
    fits = holds_its_sums(voxels_[touched[k]]);
  if (!fits) {
    // Add back what was taken (exact: modular arithmetic), so the map is as before.
    accumulate<true>(v, T_world_sensor_old, stop, nullptr);
    throw std::invalid_argument(
        "VoxelMap::remove: the scan was not fused at this pose (" +
        (stop < n ? "point " + std::to_string(stop) + " has no voxel or count to leave"
                  : std::string("a voxel's sums would not hold its remaining points")) +
        ")");
  }
  std::vector<std::uint32_t> empty;
  for (std::uint32_t index : touched)
    if (voxels_[index].hits == 0) empty.push_back(index);
  // Highest position first: the last voxel moved into a freed place is never one that is
  // still to be deleted.
  std::sort(empty.begin(), empty.end(), std::greater<>());
  for (std::uint32_t index : empty) erase(index);
}

void VoxelMap::move(const ScanPoints& scan, const Eigen::Isometry3d& T_world_sensor_old,
                    const Eigen::Isometry3d& T_world_sensor_new) {
  const View v = view(scan, "move");
  make_room(scan.points.size());  // so the insert below cannot fail after the remove
  remove(scan, T_world_sensor_old);
  accumulate<true>(v, T_world_sensor_new, scan.points.size(), nullptr);
}

void VoxelMap::erase(std::uint32_t index) {
  // Backward-shift deletion: later slots of the probe run move up into the hole unless
  // their home lies cyclically in (hole, slot].
  std::size_t hole = find_slot(voxels_[index].key);
  for (std::size_t j = (hole + 1) & mask_; slots_[j].index != kEmpty; j = (j + 1) & mask_) {
    const std::size_t home = slots_[j].tag & mask_;
    const bool stays = hole <= j ? (hole < home && home <= j) : (hole < home || home <= j);
    if (stays) continue;
    slots_[hole] = slots_[j];
    hole = j;
  }
  slots_[hole].index = kEmpty;
  const auto last = static_cast<std::uint32_t>(voxels_.size() - 1);
  if (index != last) {
    voxels_[index] = voxels_[last];
    slots_[find_slot(voxels_[index].key)].index = index;
  }
  voxels_.pop_back();
}

Eigen::Vector3f VoxelMap::centroid(const Voxel& voxel) const {
  const Eigen::Vector3d corner = unpack_voxel_key(voxel.key).cast<double>();
  const double n = voxel.hits > 0 ? static_cast<double>(voxel.hits) * kFineScale : 1.0;
  const Eigen::Vector3d offset(static_cast<double>(voxel.sum[0]) / n,
                               static_cast<double>(voxel.sum[1]) / n,
                               static_cast<double>(voxel.sum[2]) / n);
  return ((corner + offset) * voxel_size_).cast<float>();
}

VoxelSurface VoxelMap::surface(const Voxel& voxel) const {
  VoxelSurface s;
  s.position = centroid(voxel);
  s.hits = voxel.hits;
  s.scans = voxel.scans;
  if (voxel.intensity_hits > 0)
    s.intensity = static_cast<float>(static_cast<double>(voxel.intensity_sum) /
                                     static_cast<double>(voxel.intensity_hits));
  if (voxel.colour_hits > 0) {
    s.has_colour = true;
    for (int k = 0; k < 3; ++k)
      s.colour[k] = static_cast<std::uint8_t>((voxel.colour_sum[k] + voxel.colour_hits / 2) /
                                              voxel.colour_hits);
  }
  if (voxel.hits < 3) return s;
  // Covariance in (2^-16 voxel)^2; the mean from the fine sums.
  const double n = static_cast<double>(voxel.hits);
  const double to_coarse = kCoarseScale / kFineScale;
  const Eigen::Vector3d m(static_cast<double>(voxel.sum[0]) / n * to_coarse,
                          static_cast<double>(voxel.sum[1]) / n * to_coarse,
                          static_cast<double>(voxel.sum[2]) / n * to_coarse);
  Eigen::Matrix3d C;
  const int at[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      C(r, c) = static_cast<double>(voxel.sum_sq[at[r][c]]) / n - m[r] * m[c];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(C);
  const Eigen::Vector3d lambda = eigen.eigenvalues();  // ascending
  // No unique least direction: the two smallest spreads agree within the rounding of the
  // 2^-16 offsets (variance <= 1/4 unit^2).
  if (!(lambda[1] - lambda[0] > 1.0)) return s;
  Eigen::Vector3d normal = eigen.eigenvectors().col(0).normalized();
  Eigen::Index largest = 0;
  normal.cwiseAbs().maxCoeff(&largest);
  if (normal[largest] < 0) normal = -normal;
  s.normal = normal.cast<float>();
  s.thickness =
      static_cast<float>(std::sqrt(std::max(lambda[0], 0.0)) / kCoarseScale * voxel_size_);
  return s;
}

std::vector<VoxelSurface> VoxelMap::surfaces() const {
  std::vector<VoxelSurface> out;
  out.reserve(voxels_.size());
  for (const Voxel& v : voxels_) out.push_back(surface(v));
  return out;
}

std::vector<Eigen::Vector3f> VoxelMap::points() const {
  std::vector<Eigen::Vector3f> out;
  out.reserve(voxels_.size());
  for (const Voxel& v : voxels_) out.push_back(centroid(v));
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
          const Slot& s = slots_[find_slot(pack_voxel_key(x, y, z))];
          if (s.index != kEmpty && inside(centroid(voxels_[s.index]))) hits.push_back(s.index);
        }
    std::sort(hits.begin(), hits.end());
    out.reserve(hits.size());
    for (std::uint32_t i : hits) out.push_back(centroid(voxels_[i]));
    return out;
  }
  for (const Voxel& v : voxels_) {
    const Eigen::Vector3f p = centroid(v);
    if (inside(p)) out.push_back(p);
  }
  return out;
}

Eigen::AlignedBox3f VoxelMap::bounds() const {
  Eigen::AlignedBox3f box;  // empty
  for (const Voxel& v : voxels_) box.extend(centroid(v));
  return box;
}

}  // namespace comap::map
