#pragma once
// The fused global map: one surface element per occupied voxel, from the sums of every point
// that fell into it: mean position, normal, mean colour and intensity, point and scan counts.
//
// Exact sums. A voxel keeps sums, not running means, in integers, so remove() of a scan
// subtracts exactly what its insert() added, and the sums (so every figure derived from
// them) do not depend on the order scans came in: inserting A, B, C and then moving B to a
// new pose gives the same voxels, bit for bit, as inserting A, B', C.
//   - A point's offset inside its voxel (world point / voxel size minus the voxel's integer
//     coordinates, in [0, 1]) is cut to 2^-24 voxel for the first moments (sum): finer
//     than the float world point it comes from, so the mean is the float points' exact mean.
//   - The second moments (sum_sq: xx xy xz yy yz zz) take the offset rounded to 2^-16 voxel
//     (0.5 um at 3.5 cm), so a square fits 32 bits and 2^32 points fit 64 bits. The
//     covariance is sum_sq / n - mean mean^T (the mean from the fine sums; the two roundings
//     differ by at most 2^-16 voxel, far below any sensor noise); the normal is the
//     eigenvector of its smallest eigenvalue, computed on demand by surface(). Not cached:
//     it would cost 12 bytes per voxel and an eigen solve per touched voxel and scan, while
//     only exports read it (~1 us per voxel).
//   - Intensity and RGB are integer sums over the points that had them (colour: the points
//     the camera saw, ScanPoints::colour_seen).
//   - scans counts the insert() calls that put a point into the voxel minus the remove()
//     calls that took one out; a per-voxel stamp of the last call that touched it keeps the
//     count to one per call.
//
// Order. Voxels live in a vector; a new voxel goes to its end, so an insert-only map is in
// the order voxels were first hit. A remove() that empties voxels deletes them from the
// highest position down, each place filled by the then-last voxel (swap-remove; its hash
// slot follows it). So the order, and everything read from the map, is a deterministic
// function of the sequence of insert/remove calls; after a remove it is no longer first-hit
// order, and two maps with the same content may hold it in different orders.
//
// A flat open-addressing hash (linear probing, backward-shift deletion, no tombstones) keyed
// by the packed voxel coordinates finds a point's voxel.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "map/scan_points.h"

namespace comap::map {

// Scales of the fixed-point offsets (voxel units), see the header comment.
inline constexpr double kFineScale = 16777216.0;  // 2^24
inline constexpr double kCoarseScale = 65536.0;   // 2^16

struct Voxel {
  std::uint64_t key = 0;                  // the packed voxel coordinates (the hash key)
  std::uint32_t hits = 0;                 // points fused into this voxel
  std::uint32_t intensity_hits = 0;       // of those, points that had an intensity
  std::uint32_t colour_hits = 0;          // of those, points the camera saw
  std::uint32_t scans = 0;                // distinct insert() calls with points here (see above)
  std::array<std::uint64_t, 3> sum{};     // offsets in 2^-24 voxel from the voxel's min corner
  std::array<std::uint64_t, 6> sum_sq{};  // products of 2^-16 offsets: xx xy xz yy yz zz
  std::uint64_t intensity_sum = 0;        // over intensity_hits
  std::array<std::uint64_t, 3> colour_sum{};  // RGB over colour_hits
  std::uint32_t stamp = 0;  // bookkeeping: the last call that touched the voxel (not content)
};

// What a voxel says about its surface (VoxelMap::surface).
struct VoxelSurface {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // mean of the points, world, metres
  // Unit normal: the direction of least spread of the points. Zero when the voxel has fewer
  // than 3 points or their spread has no unique least direction (collinear points). Its
  // sign is not observable from the sums: the largest component is made positive.
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  float thickness = 0.0f;  // metres: the spread (1 sigma) of the points along the normal
  float intensity = 0.0f;  // mean over intensity_hits, 0 when none
  std::array<std::uint8_t, 3> colour{};  // mean RGB (rounded) over colour_hits
  bool has_colour = false;               // colour_hits > 0
  std::uint32_t hits = 0;
  std::uint32_t scans = 0;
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

  // Fuses a scan: every point (sensor frame) is moved into the world and added to its
  // voxel's sums. Non-finite points and points outside the packable extent are skipped.
  // intensities, colours_rgb and colour_seen are empty or complete (one, three, one per
  // point; colours_rgb and colour_seen together): else std::invalid_argument naming the
  // field, and the map is unchanged.
  void insert(const ScanPoints& scan, const Eigen::Isometry3d& T_world_sensor);
  // The same without colours; intensities, when given, one per point.
  void insert(const std::vector<Eigen::Vector3f>& points_sensor,
              const Eigen::Isometry3d& T_world_sensor,
              const std::vector<std::uint8_t>* intensities = nullptr);

  // Exactly undoes insert(scan, T_world_sensor) of the same scan at the same pose: its
  // points leave their voxels' sums, a voxel left without points is deleted (order: see
  // above). Throws std::invalid_argument for sizes as insert does, and when the scan cannot
  // have been inserted at that pose (a point's voxel is missing, or a count or sum would go
  // below what the remaining points can hold); the map is then unchanged. A different
  // scan that happens to fit within every voxel's sums is not detected.
  void remove(const ScanPoints& scan, const Eigen::Isometry3d& T_world_sensor_old);
  // remove(scan, T_old) then insert(scan, T_new); throws as remove does, map unchanged.
  void move(const ScanPoints& scan, const Eigen::Isometry3d& T_world_sensor_old,
            const Eigen::Isometry3d& T_world_sensor_new);

  // Makes room for this many voxels without rehashing.
  void reserve(std::size_t voxels);

  // The voxels' mean positions, in the order of voxels().
  std::vector<Eigen::Vector3f> points() const;
  // Means inside the closed box [min, max], in the same order as points().
  std::vector<Eigen::Vector3f> points_in_box(const Eigen::Vector3f& min,
                                             const Eigen::Vector3f& max) const;
  const std::vector<Voxel>& voxels() const { return voxels_; }

  // A voxel's mean position (world, metres) and its whole surface element.
  Eigen::Vector3f centroid(const Voxel& voxel) const;
  VoxelSurface surface(const Voxel& voxel) const;
  std::vector<VoxelSurface> surfaces() const;  // in the order of voxels()

  std::size_t size() const { return voxels_.size(); }
  bool empty() const { return voxels_.empty(); }
  // The box around every mean position; an empty box (isEmpty()) for an empty map.
  Eigen::AlignedBox3f bounds() const;
  // Points in the map: inserted minus removed (skipped points are not counted).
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
  // A fresh stamp for one insert/remove call.
  std::uint32_t next_stamp();
  // A scan's arrays, sizes checked; null for an absent one.
  struct View {
    const Eigen::Vector3f* points;
    const std::uint8_t* intensities;
    const std::uint8_t* colours_rgb;
    const std::uint8_t* colour_seen;
  };
  static View view(const ScanPoints& scan, const char* verb);
  // Adds points [0, end) of scan (true) or subtracts them (false). Removing stops at the
  // first point that was not fused (its voxel is missing or a count is already 0) and
  // returns its index (end when none); touched collects each voxel's index the first time
  // the call reaches it.
  template <bool kAdd>
  std::size_t accumulate(const View& scan, const Eigen::Isometry3d& T_world_sensor, std::size_t end,
                         std::vector<std::uint32_t>* touched);
  // Deletes the voxel at `index` (swap-remove, its slot and the moved voxel's fixed up).
  void erase(std::uint32_t index);

  double voxel_size_;
  float inv_voxel_size_;
  std::vector<Voxel> voxels_;
  std::vector<Slot> slots_;  // power-of-two size, load factor <= 1/2
  std::size_t mask_ = 0;
  std::uint64_t points_inserted_ = 0;
  std::uint32_t stamp_ = 0;
};

}  // namespace comap::map
