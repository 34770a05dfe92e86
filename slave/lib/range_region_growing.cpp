#include "range_region_growing.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "point_moments.h"

namespace comap::slave {

TexturedReturns::TexturedReturns(const range::RangeImage& image,
                                 const range::EdgeContinuity& continuity)
    : image(image),
      grid(image),
      continuity(continuity),
      with_intensity(!image.intensities.empty()) {
  if (image.colours_rgb.empty())
    throw std::invalid_argument("TexturedReturns: the range image has no colours");
  const std::size_t n = image.size();
  points.assign(n, Eigen::Vector3f::Zero());
  valid.assign(n, 0);
  seen.assign(n, 0);
  colour.resize(n);
  // Raw pointers: the byte stores into valid and seen would otherwise reload every vector.
  std::uint8_t* is_valid = valid.data();
  std::uint8_t* is_seen = seen.data();
  Eigen::Vector3f* point = points.data();
  RobustColour* robust = colour.data();
  const float* ranges = image.ranges.data();
  const std::uint8_t* camera_saw = image.colour_seen.data();
  const std::uint8_t* rgb = image.colours_rgb.data();
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * image.cols + c;
      const float d = ranges[i];
      if (!(d > 0.0f) || !std::isfinite(d)) continue;
      is_valid[i] = 1;
      point[i] = d * grid.direction(r, c);
      if (!camera_saw[i]) continue;
      is_seen[i] = 1;
      robust[i] = robust_colour(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
    }
}

namespace {

// What a growing region knows of itself: colour and intensity sums, and its plane.
struct GrowingRegion {
  int id = 0, begin = 0;
  double sum_r = 0, sum_g = 0, sum_b = 0;  // robust colour of the coloured returns
  int coloured = 0;
  double sum_i = 0.0;      // intensities of all its returns
  double sum_rgb[3] = {};  // camera RGB of the coloured returns
  PointMoments moments;    // of all its returns
  std::size_t next_fit = 30;
  bool has_plane = false;
  Eigen::Vector3d plane_n = Eigen::Vector3d::UnitX();
  double plane_offset = 0.0;

  RobustColour mean() const {
    return {static_cast<float>(sum_r / coloured), static_cast<float>(sum_g / coloured),
            static_cast<float>(sum_b / coloured)};
  }
  // The region's plane, refitted at 30 returns and then at every 1.5x.
  void refit_plane(std::size_t size) {
    if (size < next_fit) return;
    const Eigen::Vector3d mean = moments.mean();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(moments.covariance());
    plane_n = eig.eigenvectors().col(0);
    plane_offset = plane_n.dot(mean);
    has_plane = true;
    next_fit = size + size / 2;
  }
};

// Raw views of the buffers and the tolerances, taken as a local copy per region: they stay in
// registers, where members reached through references would be reloaded after every store
// into the labels and brightnesses.
struct Pixels {
  range::BeamGridView grid;
  range::EdgeContinuity continuity;
  const std::uint8_t* valid;
  const std::uint8_t* seen;
  const Eigen::Vector3f* points;
  const RobustColour* colour;
  const float* ranges;
  const std::uint8_t* intensities;  // nullptr without intensities
  const std::uint8_t* rgb;
  std::int32_t* label;
  std::uint32_t* core;
  float* local;  // core: smoothed log brightness along the growth
  float chroma_tolerance, brightness_step_tolerance, brightness_tolerance, intensity_tolerance;
  double plane_tolerance;

  bool joined(int a, int b, float alpha) const {
    return continuity.joined(points[a], points[b], ranges[a], ranges[b], alpha);
  }
  float log_brightness(int i) const { return std::log(std::max(colour[i].brightness, 1.0f)); }
  float intensity(int i) const { return std::max(1.0f, static_cast<float>(intensities[i])); }
};

class RegionGrower {
 public:
  RegionGrower(const TexturedReturns& returns, const FeatureExtractionOptions& options,
               RangeRegions& out)
      : returns_(returns), options_(options), out_(out), local_(returns.image.size(), 0.0f) {}

  // One region from `seed`: its growth, then its boundary ring.
  void grow_from(int seed) {
    const Pixels px = pixels();
    GrowingRegion region;
    region.id = static_cast<int>(out_.regions.size());
    region.begin = static_cast<int>(out_.order.size());
    start(px, seed, region);
    grow(px, region);
    claim_boundary_ring(px, region);
    out_.regions.push_back(
        {region.begin, static_cast<int>(out_.order.size()), region.coloured, false});
  }

 private:
  Pixels pixels() {
    const range::RangeImage& image = returns_.image;
    return {returns_.grid.view(),
            returns_.continuity,
            returns_.valid.data(),
            returns_.seen.data(),
            returns_.points.data(),
            returns_.colour.data(),
            image.ranges.data(),
            returns_.with_intensity ? image.intensities.data() : nullptr,
            image.colours_rgb.data(),
            out_.label.data(),
            out_.core.data(),
            local_.data(),
            options_.chroma_tolerance,
            options_.brightness_step_tolerance,
            options_.brightness_tolerance,
            options_.intensity_tolerance,
            options_.plane_tolerance};
  }

  void start(const Pixels& px, int seed, GrowingRegion& region) {
    const RobustColour& colour = px.colour[seed];
    px.label[seed] = region.id;
    out_.order.push_back(seed);
    region.sum_r = colour.r;
    region.sum_g = colour.g;
    region.sum_b = colour.brightness;
    region.coloured = 1;
    region.sum_i = px.intensities ? px.intensity(seed) : 0.0;
    const std::uint8_t* rgb = px.rgb + 3 * static_cast<std::size_t>(seed);
    for (int ch = 0; ch < 3; ++ch) region.sum_rgb[ch] = double(rgb[ch]);
    px.core[seed] = 1;
    px.local[seed] = px.log_brightness(seed);
    region.moments.add(px.points[seed]);
  }

  // Return o, reached from i, has the region's colour (or, unseen, its intensity).
  bool looks_alike(const Pixels& px, int i, int o, const GrowingRegion& region) {
    if (px.seen[o]) {
      const RobustColour mean = region.mean();
      // Chromaticity against the region's mean; brightness against the local brightness
      // along the growth path (light falls off across a surface, at night strongly; a
      // smoothed reference does not let a blended edge be crossed in small steps), within
      // a looser bound on the mean.
      const float ref = px.core[i] ? px.local[i] : std::log(std::max(mean.brightness, 1.0f));
      if (chroma_distance(px.colour[o], mean) > px.chroma_tolerance ||
          std::abs(px.log_brightness(o) - ref) > px.brightness_step_tolerance ||
          brightness_log_ratio(px.colour[o], mean) > px.brightness_tolerance)
        return false;
      px.local[o] = 0.75f * ref + 0.25f * px.log_brightness(o);
      return true;
    }
    if (!px.intensities) return false;
    // Beyond the camera's view: the registered intensity carries the region on.
    const double mean = region.sum_i / static_cast<double>(out_.order.size() - region.begin);
    return !(std::abs(std::log(px.intensity(o) / mean)) > px.intensity_tolerance);
  }

  void add(const Pixels& px, int o, GrowingRegion& region) {
    px.label[o] = region.id;
    out_.order.push_back(o);
    region.moments.add(px.points[o]);
    region.refit_plane(out_.order.size() - region.begin);
    if (px.intensities) region.sum_i += px.intensity(o);
    if (!px.seen[o]) return;
    region.sum_r += px.colour[o].r;
    region.sum_g += px.colour[o].g;
    region.sum_b += px.colour[o].brightness;
    for (int ch = 0; ch < 3; ++ch) region.sum_rgb[ch] += px.rgb[3 * o + ch];
    ++region.coloured;
    px.core[o] = 1;
  }

  // Breadth first over the grid from the seed.
  void grow(const Pixels& px, GrowingRegion& region) {
    const int cols = px.grid.cols;
    range::BeamGridView::Neighbour nb[range::BeamGridView::kMaxNeighbours];
    for (std::size_t q = region.begin; q < out_.order.size(); ++q) {
      const int i = out_.order[q];
      const int count = px.grid.neighbours(i / cols, i % cols, nb);
      for (int j = 0; j < count; ++j) {
        const int o = nb[j].index;
        if (!px.valid[o] || px.label[o] != -1) continue;
        if (!looks_alike(px, i, o, region)) continue;
        if (!px.joined(i, o, nb[j].alpha)) continue;
        const Eigen::Vector3d p = px.points[o].cast<double>();
        if (region.has_plane &&
            std::abs(region.plane_n.dot(p) - region.plane_offset) > px.plane_tolerance)
          continue;  // a crease (a door meeting the floor), not the region's surface
        add(px, o, region);
      }
    }
  }

  // A blended return just outside joins when its colour is nearer the region's mean than the
  // colour of the return beyond it, or when the region goes on beyond it.
  void claim_boundary_ring(const Pixels& px, const GrowingRegion& region) {
    const int cols = px.grid.cols;
    const int core_end = static_cast<int>(out_.order.size());
    const double mean_rgb[3] = {region.sum_rgb[0] / region.coloured,
                                region.sum_rgb[1] / region.coloured,
                                region.sum_rgb[2] / region.coloured};
    range::BeamGridView::Neighbour nb[range::BeamGridView::kMaxNeighbours];
    for (int q = region.begin; q < core_end; ++q) {
      const int i = out_.order[q];
      const int count = px.grid.neighbours(i / cols, i % cols, nb);
      for (int j = 0; j < count; ++j) {
        const int o = nb[j].index;
        if (!px.seen[o] || px.label[o] != -1) continue;
        const int b = px.grid.beyond(i, o);  // the seam has no "beyond"
        if (b < 0) continue;
        if (!px.seen[b] || !px.joined(i, o, nb[j].alpha) || !px.joined(o, b, nb[j].alpha)) continue;
        bool claim = px.label[b] == region.id;  // a hole of one return
        if (!claim) {
          double to_region = 0.0, to_beyond = 0.0;
          for (int ch = 0; ch < 3; ++ch) {
            const double c = px.rgb[3 * o + ch];
            to_region += (c - mean_rgb[ch]) * (c - mean_rgb[ch]);
            const double x = c - px.rgb[3 * b + ch];
            to_beyond += x * x;
          }
          claim = to_region < to_beyond;
        }
        if (!claim) continue;
        px.label[o] = region.id;
        out_.order.push_back(o);
      }
    }
  }

  const TexturedReturns& returns_;
  const FeatureExtractionOptions& options_;
  RangeRegions& out_;
  std::vector<float> local_;  // core: smoothed log brightness along the growth
};

// Regions too small to measure give their returns back.
void drop_small_regions(const FeatureExtractionOptions& options, RangeRegions& out) {
  for (RangeRegion& region : out.regions) {
    if (region.size() >= options.min_pixels && 2 * region.coloured >= options.min_pixels) continue;
    region.dropped = true;
    ++out.dropped;
    for (int q = region.begin; q < region.end; ++q) out.label[out.order[q]] = -1;
  }
}

}  // namespace

RangeRegions grow_range_regions(const TexturedReturns& returns,
                                const FeatureExtractionOptions& options) {
  const std::size_t n = returns.image.size();
  RangeRegions out;
  out.label.assign(n, -1);
  out.order.reserve(n);
  out.core.assign(n, 0);
  RegionGrower grower(returns, options, out);
  for (std::size_t seed = 0; seed < n; ++seed)
    if (returns.seen[seed] && out.label[seed] == -1) grower.grow_from(static_cast<int>(seed));
  drop_small_regions(options, out);
  return out;
}

}  // namespace comap::slave
