#pragma once
// Integer voxel coordinates packed into one 64-bit key: 21 bits per axis, biased by 2^20, so
// a key spans -2^20 .. 2^20 - 1 voxels per axis and bit 63 stays clear (an all-ones "empty"
// marker never equals a key). Coordinates outside that span wrap; a caller that must not
// alias them checks the extent first (map::VoxelMap does). Shared by the fused map and the
// registration's voxel hash.
#include <Eigen/Core>
#include <cstdint>

namespace comap::map {

constexpr std::int32_t kVoxelKeyBias = std::int32_t{1} << 20;

inline std::uint64_t pack_voxel_key(std::int32_t x, std::int32_t y, std::int32_t z) {
  constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;
  return ((static_cast<std::uint64_t>(x + kVoxelKeyBias) & kMask) << 42) |
         ((static_cast<std::uint64_t>(y + kVoxelKeyBias) & kMask) << 21) |
         (static_cast<std::uint64_t>(z + kVoxelKeyBias) & kMask);
}

inline Eigen::Vector3i unpack_voxel_key(std::uint64_t key) {
  constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;
  return {static_cast<std::int32_t>((key >> 42) & kMask) - kVoxelKeyBias,
          static_cast<std::int32_t>((key >> 21) & kMask) - kVoxelKeyBias,
          static_cast<std::int32_t>(key & kMask) - kVoxelKeyBias};
}

}  // namespace comap::map
