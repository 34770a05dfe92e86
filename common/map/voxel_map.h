#pragma once
// The fused global map: one point per occupied voxel, the running centroid of every point
// that fell into it, with a hit count and the mean intensity of those points.
//
// Voxels live in a vector in the order they were first hit, so the map (and everything read
// from it) is a deterministic function of the sequence of inserted scans. A flat
// open-addressing hash keyed by the packed voxel coordinates finds a point's voxel.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace comap::map {

struct Voxel {
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  // world frame, metres
  std::uint32_t hits = 0;                              // points fused into this voxel
  std::uint32_t intensity_hits = 0;                    // of those, points that had an intensity
  float intensity = 0.0f;  // mean intensity over intensity_hits (0 when none)
  std::uint64_t key = 0;   // the packed voxel coordinates (the hash key)
};

class VoxelMap {
 public:
  // Voxel coordinates are packed into 21 signed bits per axis: a map spans
  // +-2^20 voxels (about +-36 km at 3.5 cm) around the world origin.
  static constexpr std::int32_t kMaxVoxelIndex = (1 << 20) - 1;

  // voxel_size in metres, > 0 (throws std::invalid_argument otherwise).
  explicit VoxelMap(double voxel_size);

  // The voxel size for a sensor with this 1-sigma range noise (metres).
  static double voxel_size_for(double range_noise_sigma);

  // Fuses a scan: every point (sensor frame) is moved into the world and merged into its
  // voxel. Non-finite points and points outside the packable extent are skipped.
  // intensities, when given, must have one entry per point (std::invalid_argument).
  void insert(const std::vector<Eigen::Vector3f>& points_sensor,
              const Eigen::Isometry3d& T_world_sensor,
              const std::vector<std::uint8_t>* intensities = nullptr);

  // Makes room for this many voxels without rehashing.
  void reserve(std::size_t voxels);

  // The voxel centroids, in the order the voxels were first hit.
  std::vector<Eigen::Vector3f> points() const;
  // Centroids inside the closed box [min, max], in the same order as points().
  std::vector<Eigen::Vector3f> points_in_box(const Eigen::Vector3f& min,
                                             const Eigen::Vector3f& max) const;
  const std::vector<Voxel>& voxels() const { return voxels_; }

  std::size_t size() const { return voxels_.size(); }
  bool empty() const { return voxels_.empty(); }
  // The box around every centroid; an empty box (isEmpty()) for an empty map.
  Eigen::AlignedBox3f bounds() const;
  // Points fused so far (skipped points are not counted).
  std::uint64_t points_inserted() const { return points_inserted_; }
  double voxel_size() const { return voxel_size_; }

 private:
  // 8 bytes: 32 bits of the key's hash (the home slot comes from it, so a rehash never
  // touches the voxels) and the voxel's index; the full key is checked in the voxel.
  struct Slot {
    std::uint32_t tag;
    std::uint32_t index;  // into voxels_, kEmpty for a free slot
  };
  static constexpr std::uint32_t kEmpty = ~std::uint32_t{0};

  // The slot holding key, or the free slot where it would go.
  std::size_t find_slot(std::uint64_t key) const;
  void rehash(std::size_t capacity);
  // Room for `more` new voxels without a rehash or reallocation inside the insert loop.
  void make_room(std::size_t more);

  double voxel_size_;
  float inv_voxel_size_;
  std::vector<Voxel> voxels_;
  std::vector<Slot> slots_;  // power-of-two size, load factor <= 1/2
  std::size_t mask_ = 0;
  std::uint64_t points_inserted_ = 0;
};

}  // namespace comap::map
