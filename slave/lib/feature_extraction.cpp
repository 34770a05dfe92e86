#include "feature_extraction.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>

namespace comap::slave {

const char* to_string(RegionRejection rejection) {
  switch (rejection) {
    case RegionRejection::none:
      return "none";
    case RegionRejection::not_upright:
      return "not_upright";
    case RegionRejection::wider_than_tall:
      return "wider_than_tall";
    case RegionRejection::grazing_view:
      return "grazing_view";
    case RegionRejection::no_colour_match:
      return "no_colour_match";
    case RegionRejection::not_planar:
      return "not_planar";
    case RegionRejection::hollow:
      return "hollow";
    case RegionRejection::not_flush:
      return "not_flush";
    case RegionRejection::size:
      return "size";
    case RegionRejection::ratio:
      return "ratio";
    case RegionRejection::distance:
      return "distance";
  }
  return "unknown";
}

namespace {

constexpr double kDeg = M_PI / 180.0;

// The image's beam geometry: directions per pixel and the angle between neighbouring beams.
struct Grid {
  int rows = 0, cols = 0;
  bool seam = false;  // the row after the last is the first one mirrored
  std::vector<float> cos_t, sin_t, cos_p, sin_p;
  std::vector<float> dtheta;  // cols - 1: between columns c and c + 1
  std::vector<float> dphi;    // rows - 1: between rows r and r + 1
  float seam_dphi = 0.0f;

  explicit Grid(const range::RangeImage& image) : rows(image.rows), cols(image.cols) {
    cos_t.resize(cols);
    sin_t.resize(cols);
    for (int c = 0; c < cols; ++c) {
      cos_t[c] = std::cos(image.beam_angles[c]);
      sin_t[c] = std::sin(image.beam_angles[c]);
    }
    cos_p.resize(rows);
    sin_p.resize(rows);
    for (int r = 0; r < rows; ++r) {
      cos_p[r] = std::cos(image.row_angles[r]);
      sin_p[r] = std::sin(image.row_angles[r]);
    }
    for (int c = 0; c + 1 < cols; ++c)
      dtheta.push_back(std::abs(image.beam_angles[c + 1] - image.beam_angles[c]));
    for (int r = 0; r + 1 < rows; ++r)
      dphi.push_back(std::abs(image.row_angles[r + 1] - image.row_angles[r]));
    if (rows >= 2 && cols >= 2 && dphi[0] > 0.0f) {
      const double next = image.row_angles[rows - 1] + (image.row_angles[1] - image.row_angles[0]);
      seam = std::abs(next - (image.row_angles[0] + M_PI)) <= 0.25 * dphi[0];
      for (int c = 0; seam && c < cols; ++c)
        if (std::abs(image.beam_angles[c] + image.beam_angles[cols - 1 - c]) > 1e-4f) seam = false;
      seam_dphi =
          static_cast<float>(std::abs(image.row_angles[0] + M_PI - image.row_angles[rows - 1]));
    }
  }

  Eigen::Vector3f direction(int r, int c) const {
    return {cos_t[c], sin_t[c] * cos_p[r], sin_t[c] * sin_p[r]};
  }

  struct Neighbour {
    int index;
    float alpha;  // angle between the two beams
  };
  // The 4-neighbours of (r, c) in the grid, with the half-turn seam.
  int neighbours(int r, int c, Neighbour* out) const {
    int k = 0;
    const int i = r * cols + c;
    if (c > 0) out[k++] = {i - 1, dtheta[c - 1]};
    if (c + 1 < cols) out[k++] = {i + 1, dtheta[c]};
    const float s = std::abs(sin_t[c]);
    if (r > 0) out[k++] = {i - cols, s * dphi[r - 1]};
    if (r + 1 < rows) out[k++] = {i + cols, s * dphi[r]};
    if (seam && r == 0) out[k++] = {(rows - 1) * cols + (cols - 1 - c), s * seam_dphi};
    if (seam && r == rows - 1 && rows > 1) out[k++] = {cols - 1 - c, s * seam_dphi};
    return k;
  }
};

double median(std::vector<double>& v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + mid));
  return m;
}

__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
  char buffer[200];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

// First and second moments of a point set, as scalars (they stay in registers).
struct Moments {
  double n = 0, x = 0, y = 0, z = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  void add(const Eigen::Vector3f& p) {
    const double px = p.x(), py = p.y(), pz = p.z();
    n += 1;
    x += px;
    y += py;
    z += pz;
    xx += px * px;
    xy += px * py;
    xz += px * pz;
    yy += py * py;
    yz += py * pz;
    zz += pz * pz;
  }
  Eigen::Vector3d mean() const { return Eigen::Vector3d(x, y, z) / n; }
  Eigen::Matrix3d covariance() const {
    const Eigen::Vector3d m = mean();
    Eigen::Matrix3d c;
    c << xx / n - m.x() * m.x(), xy / n - m.x() * m.y(), xz / n - m.x() * m.z(),  //
        0, yy / n - m.y() * m.y(), yz / n - m.y() * m.z(),                        //
        0, 0, zz / n - m.z() * m.z();
    c(1, 0) = c(0, 1);
    c(2, 0) = c(0, 2);
    c(2, 1) = c(1, 2);
    return c;
  }
};

// The measurements of one region in its plane frame (sensor coordinates).
struct Measured {
  Eigen::Vector3d n, u, v;  // plane normal (towards the sensor), right, up
  Eigen::Vector3d centroid;
  double left = 0, right = 0, bottom = 0, top = 0;  // edges in (u, v) about the centroid
  double rms = 0.0;
  double sin_tilt = 0.0;  // |n . up|
  double view_angle = 0.0;
  double distance = 0.0;
  int edges_observed = 0;
  double fill = 1.0;                   // share of the beams into the rectangle that hit the region
  int around[4] = {0, 0, 0, 0};        // returns just outside each edge (the bottom unused)
  int around_flush[4] = {0, 0, 0, 0};  // of which in the region's plane
  RobustColour colour;
  std::array<std::uint8_t, 3> mean_rgb{0, 0, 0};

  double width() const { return right - left; }
  double height() const { return top - bottom; }
  Eigen::Vector3d at(double a, double b) const { return centroid + a * u + b * v; }
  Eigen::Vector3d centre() const { return at(0.5 * (left + right), 0.5 * (bottom + top)); }
};

// How far one model got with a region.
struct Fit {
  int level = 0;  // checks passed
  RegionRejection failure = RegionRejection::none;
  std::string detail;
  double score = 0.0;  // normalized squared error (lower is better)
};

Fit fit_model(const FeatureModel& m, const Measured& s, const FeatureExtractionOptions& o) {
  Fit fit;
  const double w = s.width(), h = s.height();
  auto fail = [&](RegionRejection why, std::string detail) {
    fit.failure = why;
    fit.detail = m.name + ": " + std::move(detail);
    return fit;
  };
  if (m.upright) {
    const double tilt = std::asin(std::min(1.0, s.sin_tilt));
    if (tilt > o.max_tilt_deg * kDeg)
      return fail(RegionRejection::not_upright,
                  format("plane %.1f deg from vertical (max %.1f)", tilt / kDeg, o.max_tilt_deg));
    ++fit.level;
    if (w > h)
      return fail(RegionRejection::wider_than_tall, format("%.2f m wide, %.2f m tall", w, h));
    ++fit.level;
    if (s.view_angle > o.max_view_angle_deg * kDeg)
      return fail(RegionRejection::grazing_view, format("view angle %.1f deg (max %.1f)",
                                                        s.view_angle / kDeg, o.max_view_angle_deg));
  }
  fit.level = 3;
  const RobustColour mc = m.robust();
  const double dc = chroma_distance(s.colour, mc), db = brightness_log_ratio(s.colour, mc);
  fit.score = (dc / m.chroma_tolerance) * (dc / m.chroma_tolerance) +
              (db / m.brightness_tolerance) * (db / m.brightness_tolerance);
  if (dc > m.chroma_tolerance || db > m.brightness_tolerance)
    return fail(RegionRejection::no_colour_match,
                format("chroma off by %.3f (max %.3f), brightness log ratio %.2f", dc,
                       m.chroma_tolerance, db));
  ++fit.level;
  if (s.rms > m.max_plane_rms)
    return fail(RegionRejection::not_planar,
                format("plane rms %.3f m (max %.3f)", s.rms, m.max_plane_rms));
  ++fit.level;
  if (s.fill < o.min_fill)
    return fail(RegionRejection::hollow, format("the region covers %.0f%% of its %.2f x %.2f m "
                                                "rectangle (min %.0f%%)",
                                                100.0 * s.fill, w, h, 100.0 * o.min_fill));
  ++fit.level;
  if (m.flush) {
    static const char* const kSide[4] = {"left", "right", "bottom", "top"};
    for (const int side : {0, 1, 3}) {
      const int total = s.around[side], flush = s.around_flush[side];
      if (total >= 3 && flush < o.min_flush_share * total)
        return fail(
            RegionRejection::not_flush,
            format("%d of %d returns beyond its %s edge within %.2f m of its plane (min "
                   "%.0f%%)",
                   flush, total, kSide[side], o.flush_tolerance, 100.0 * o.min_flush_share));
    }
  }
  ++fit.level;
  const double ew = (w - m.size.x()) / m.size_tolerance.x();
  const double eh = (h - m.size.y()) / m.size_tolerance.y();
  fit.score = ew * ew + eh * eh + (dc / m.chroma_tolerance) * (dc / m.chroma_tolerance);
  if (std::abs(ew) > 1.0 || std::abs(eh) > 1.0)
    return fail(RegionRejection::size,
                format("size %.3f x %.3f m, model %.2f x %.2f m +- %.2f x %.2f", w, h, m.size.x(),
                       m.size.y(), m.size_tolerance.x(), m.size_tolerance.y()));
  ++fit.level;
  const double ratio = (h / w) / (m.size.y() / m.size.x()) - 1.0;
  if (std::abs(ratio) > m.ratio_threshold)
    return fail(RegionRejection::ratio,
                format("height/width %.3f is %.3f off the model's (max %.3f)", h / w, ratio,
                       m.ratio_threshold));
  ++fit.level;
  if (s.distance < m.min_distance || s.distance > m.max_distance)
    return fail(RegionRejection::distance, format("distance %.2f m outside %.2f..%.2f m",
                                                  s.distance, m.min_distance, m.max_distance));
  ++fit.level;
  return fit;
}

}  // namespace

FeatureExtractor::FeatureExtractor(std::vector<FeatureModel> models,
                                   const FeatureExtractionOptions& options)
    : models_(std::move(models)), options_(options) {
  if (models_.empty()) throw std::invalid_argument("FeatureExtractor: no feature models");
}

FeatureExtraction FeatureExtractor::extract(const range::RangeImage& image,
                                            const Eigen::Isometry3d& T_world_sensor) const {
  if (!image.is_consistent())
    throw std::invalid_argument("FeatureExtractor: range image sizes are inconsistent");
  FeatureExtraction result;
  const std::size_t n = image.size();
  result.region_of_pixel.assign(n, -1);
  if (image.colours_rgb.empty()) return result;

  const Grid grid(image);
  const int rows = image.rows, cols = image.cols;

  // Points, validity and lighting-robust colours of the seen returns.
  std::vector<Eigen::Vector3f> points(n, Eigen::Vector3f::Zero());
  std::vector<std::uint8_t> valid(n, 0), seen(n, 0);
  std::vector<RobustColour> colour(n);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * cols + c;
      const float d = image.ranges[i];
      if (!(d > 0.0f) || !std::isfinite(d)) continue;
      valid[i] = 1;
      points[i] = d * grid.direction(r, c);
      if (!image.colour_seen[i]) continue;
      seen[i] = 1;
      const std::uint8_t* rgb = &image.colours_rgb[3 * i];
      colour[i] = robust_colour(rgb[0], rgb[1], rgb[2]);
    }
  const float k = options_.edge_factor, noise = options_.edge_noise;
  auto joined = [&](int a, int b, float alpha) {
    const float limit = k * std::max(image.ranges[a], image.ranges[b]) * alpha + noise;
    return (points[a] - points[b]).squaredNorm() <= limit * limit;
  };

  // Algorithm 1: region growing. `order` lists the pixels region by region.
  std::vector<std::int32_t>& label = result.region_of_pixel;
  std::vector<int> order;
  order.reserve(n);
  struct Span {
    int begin, end;
    int coloured;  // pixels the camera saw
  };
  std::vector<Span> regions;
  Grid::Neighbour nb[6];
  std::vector<std::uint8_t> core(n, 0);  // coloured returns grown by colour (not blends)
  std::vector<float> local(n, 0.0f);     // core: smoothed log brightness along the growth
  auto log_brightness = [&](int i) { return std::log(std::max(colour[i].brightness, 1.0f)); };
  const bool with_intensity = !image.intensities.empty();
  auto intensity = [&](int i) { return std::max(1.0f, static_cast<float>(image.intensities[i])); };
  const float log_intensity_tolerance = options_.intensity_tolerance;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (!seen[seed] || label[seed] != -1) continue;
    const int id = static_cast<int>(regions.size());
    const int begin = static_cast<int>(order.size());
    label[seed] = id;
    order.push_back(static_cast<int>(seed));
    double sum_r = colour[seed].r, sum_g = colour[seed].g, sum_b = colour[seed].brightness;
    int coloured = 1;
    double sum_i = with_intensity ? intensity(static_cast<int>(seed)) : 0.0;
    const std::uint8_t* seed_rgb = &image.colours_rgb[3 * seed];
    double sum_rgb[3] = {double(seed_rgb[0]), double(seed_rgb[1]), double(seed_rgb[2])};
    core[seed] = 1;
    local[seed] = log_brightness(static_cast<int>(seed));
    // The region's plane, refitted as it grows (from 30 returns on, at every 1.5x).
    Moments moments;
    moments.add(points[seed]);
    std::size_t next_fit = 30;
    bool has_plane = false;
    Eigen::Vector3d plane_n = Eigen::Vector3d::UnitX();
    double plane_offset = 0.0;
    for (std::size_t q = begin; q < order.size(); ++q) {
      const int i = order[q];
      const int count = grid.neighbours(i / cols, i % cols, nb);
      for (int j = 0; j < count; ++j) {
        const int o = nb[j].index;
        if (!valid[o] || label[o] != -1) continue;
        if (seen[o]) {
          const RobustColour mean{static_cast<float>(sum_r / coloured),
                                  static_cast<float>(sum_g / coloured),
                                  static_cast<float>(sum_b / coloured)};
          // Chromaticity against the region's mean; brightness against the local brightness
          // along the growth path (light falls off across a surface, at night strongly; a
          // smoothed reference does not let a blended edge be crossed in small steps), within
          // a looser bound on the mean.
          const float ref = core[i] ? local[i] : std::log(std::max(mean.brightness, 1.0f));
          if (chroma_distance(colour[o], mean) > options_.chroma_tolerance ||
              std::abs(log_brightness(o) - ref) > options_.brightness_step_tolerance ||
              brightness_log_ratio(colour[o], mean) > options_.brightness_tolerance)
            continue;
          local[o] = 0.75f * ref + 0.25f * log_brightness(o);
        } else if (with_intensity) {
          // Beyond the camera's view: the registered intensity carries the region on.
          const double mean = sum_i / static_cast<double>(order.size() - begin);
          if (std::abs(std::log(intensity(o) / mean)) > log_intensity_tolerance) continue;
        } else {
          continue;
        }
        if (!joined(i, o, nb[j].alpha)) continue;
        const Eigen::Vector3d p = points[o].cast<double>();
        if (has_plane && std::abs(plane_n.dot(p) - plane_offset) > options_.plane_tolerance)
          continue;  // a crease (a door meeting the floor), not the region's surface
        label[o] = id;
        order.push_back(o);
        moments.add(points[o]);
        const std::size_t size = order.size() - begin;
        if (size >= next_fit) {
          const Eigen::Vector3d mean = moments.mean();
          const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(moments.covariance());
          plane_n = eig.eigenvectors().col(0);
          plane_offset = plane_n.dot(mean);
          has_plane = true;
          next_fit = size + size / 2;
        }
        if (with_intensity) sum_i += intensity(o);
        if (seen[o]) {
          sum_r += colour[o].r;
          sum_g += colour[o].g;
          sum_b += colour[o].brightness;
          for (int ch = 0; ch < 3; ++ch) sum_rgb[ch] += image.colours_rgb[3 * o + ch];
          ++coloured;
          core[o] = 1;
        }
      }
    }
    // The boundary ring. A return on the feature's edge sees a blend of both sides in the
    // camera; it belongs to the region when its colour is nearer the region's mean than the
    // colour of the next return beyond it (it is then mostly covered by the region), so the
    // region's edge sits where the colour crosses half way, not one blended return inside.
    const int core_end = static_cast<int>(order.size());
    const double mean_rgb[3] = {sum_rgb[0] / coloured, sum_rgb[1] / coloured,
                                sum_rgb[2] / coloured};
    for (int q = begin; q < core_end; ++q) {
      const int i = order[q];
      const int ri = i / cols, ci = i % cols;
      const int count = grid.neighbours(ri, ci, nb);
      for (int j = 0; j < count; ++j) {
        const int o = nb[j].index;
        if (!seen[o] || label[o] != -1) continue;
        const int ro = o / cols, co = o % cols;
        if (std::abs(ro - ri) + std::abs(co - ci) != 1) continue;  // the seam: no "beyond"
        const int rb = 2 * ro - ri, cb = 2 * co - ci;
        if (rb < 0 || rb >= rows || cb < 0 || cb >= cols) continue;
        const int b = rb * cols + cb;
        if (!seen[b] || !joined(i, o, nb[j].alpha) || !joined(o, b, nb[j].alpha)) continue;
        bool claim = label[b] == id;  // a hole of one return
        if (!claim) {
          double to_region = 0.0, to_beyond = 0.0;
          for (int ch = 0; ch < 3; ++ch) {
            const double c = image.colours_rgb[3 * o + ch];
            to_region += (c - mean_rgb[ch]) * (c - mean_rgb[ch]);
            const double x = c - image.colours_rgb[3 * b + ch];
            to_beyond += x * x;
          }
          claim = to_region < to_beyond;
        }
        if (!claim) continue;
        label[o] = id;
        order.push_back(o);
      }
    }
    regions.push_back({begin, static_cast<int>(order.size()), coloured});
  }

  const Eigen::Matrix3d R_ws = T_world_sensor.linear();
  const bool any_not_upright =
      std::any_of(models_.begin(), models_.end(), [](const FeatureModel& m) { return !m.upright; });
  const Eigen::Vector3d up = R_ws.transpose() * Eigen::Vector3d::UnitZ();
  std::vector<double> sides[4];      // left, right, bottom, top: midpoints
  std::vector<double> inner[4];      // the boundary return's coordinate, same order
  std::vector<signed char> flat[4];  // outside return in the plane: 1, off it: 0, none: -1
  std::vector<double> lengths;
  std::vector<std::uint8_t> keep(regions.size(), 0);

  for (std::size_t id = 0; id < regions.size(); ++id) {
    const Span span = regions[id];
    const int count = span.end - span.begin;
    if (count < options_.min_pixels || 2 * span.coloured < options_.min_pixels) {
      ++result.small_regions;
      continue;
    }
    // Plane of the region's points.
    Measured s;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d rgb_sum = Eigen::Vector3d::Zero();
    double cr = 0, cg = 0, cb = 0;
    for (int q = span.begin; q < span.end; ++q) {
      const int i = order[q];
      sum += points[i].cast<double>();
      if (!core[i]) continue;
      const std::uint8_t* rgb = &image.colours_rgb[3 * static_cast<std::size_t>(i)];
      rgb_sum += Eigen::Vector3d(rgb[0], rgb[1], rgb[2]);
      cr += colour[i].r;
      cg += colour[i].g;
      cb += colour[i].brightness;
    }
    s.centroid = sum / count;
    const double nc = span.coloured;
    s.colour = {static_cast<float>(cr / nc), static_cast<float>(cg / nc),
                static_cast<float>(cb / nc)};
    for (int ch = 0; ch < 3; ++ch)
      s.mean_rgb[ch] = static_cast<std::uint8_t>(std::lround(rgb_sum[ch] / nc));
    Moments about_centroid;  // centred first: no cancellation in the covariance
    const Eigen::Vector3f c0 = s.centroid.cast<float>();
    for (int q = span.begin; q < span.end; ++q) about_centroid.add(points[order[q]] - c0);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(about_centroid.covariance());
    s.n = eig.eigenvectors().col(0);
    if (s.n.dot(s.centroid) > 0.0) s.n = -s.n;
    s.rms = std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
    s.sin_tilt = std::abs(s.n.dot(up));
    s.v = up - up.dot(s.n) * s.n;
    if (s.v.norm() < 1e-3) s.v = s.n.unitOrthogonal();  // a level plane: any in-plane axis
    s.v.normalize();
    s.u = s.v.cross(s.n);

    // Extremes of the region's own returns in the plane frame.
    double a_min = 1e30, a_max = -1e30, b_min = 1e30, b_max = -1e30;
    for (int q = span.begin; q < span.end; ++q) {
      const Eigen::Vector3d d = points[order[q]].cast<double>() - s.centroid;
      const double a = d.dot(s.u), b = d.dot(s.v);
      a_min = std::min(a_min, a);
      a_max = std::max(a_max, a);
      b_min = std::min(b_min, b);
      b_max = std::max(b_max, b);
    }

    // Boundary pairs: a return of the region and where its outside neighbour's beam meets
    // the plane; the edge lies between the two.
    for (auto& v : sides) v.clear();
    for (auto& v : inner) v.clear();
    for (auto& v : flat) v.clear();
    lengths.clear();
    const double plane_d = s.n.dot(s.centroid);  // < 0: the plane faces the sensor
    for (int q = span.begin; q < span.end; ++q) {
      const int i = order[q];
      const int m = grid.neighbours(i / cols, i % cols, nb);
      for (int j = 0; j < m; ++j) {
        const int o = nb[j].index;
        if (label[o] == static_cast<std::int32_t>(id)) continue;
        if (valid[o] && !seen[o] && !with_intensity) continue;  // the camera's edge, not its
        // The return beyond the outside one, on the same grid line (-1: none).
        int beyond = -1;
        {
          const int ri = i / cols, ci = i % cols, ro = o / cols, co = o % cols;
          const int rb = 2 * ro - ri, cb = 2 * co - ci;
          if (std::abs(ro - ri) + std::abs(co - ci) == 1 && rb >= 0 && rb < rows && cb >= 0 &&
              cb < cols)
            beyond = rb * cols + cb;
        }
        // A hole of one return (the region goes on beyond it) is no edge.
        if (beyond >= 0 && label[beyond] == static_cast<std::int32_t>(id)) continue;
        const Eigen::Vector3d dir = grid.direction(o / cols, o % cols).cast<double>();
        const double denom = s.n.dot(dir);
        if (denom > -0.05) continue;  // the beam grazes or misses the plane
        const double t = plane_d / denom;
        if (!(t > 0.0)) continue;
        if (valid[o] && image.ranges[o] < t - (0.03 + 0.01 * t) && !joined(i, o, nb[j].alpha))
          continue;  // a nearer surface hides the edge
        const Eigen::Vector3d pin = points[i].cast<double>() - s.centroid;
        const Eigen::Vector3d pout = t * dir - s.centroid;
        const double ai = pin.dot(s.u), bi = pin.dot(s.v);
        const double ao = pout.dot(s.u), bo = pout.dot(s.v);
        const double da = ao - ai, db = bo - bi;
        lengths.push_back(std::hypot(da, db));
        // Flush: the outside return and the one beyond it (an edge return blended with the
        // background may be on the feature itself) lie in the plane.
        auto on_plane = [&](int k) {
          return std::abs(s.n.dot(points[k].cast<double>()) - plane_d) <= options_.flush_tolerance;
        };
        const signed char in_plane =
            valid[o] ? on_plane(o) && (beyond < 0 || !valid[beyond] || on_plane(beyond)) : -1;
        if (std::abs(da) >= std::abs(db)) {
          const int side = da < 0.0 ? 0 : 1;
          sides[side].push_back(0.5 * (ai + ao));
          inner[side].push_back(ai);
          flat[side].push_back(in_plane);
        } else {
          const int side = db < 0.0 ? 2 : 3;
          sides[side].push_back(0.5 * (bi + bo));
          inner[side].push_back(bi);
          flat[side].push_back(in_plane);
        }
      }
    }
    const double band = lengths.empty() ? 0.05 : std::max(0.03, 2.0 * median(lengths));
    const double extreme[4] = {a_min, a_max, b_min, b_max};
    double edge[4];
    std::vector<double> near;
    for (int side = 0; side < 4; ++side) {
      near.clear();
      const bool low = side % 2 == 0;
      for (std::size_t p = 0; p < sides[side].size(); ++p) {
        const double in = inner[side][p];
        if (low ? in <= extreme[side] + band : in >= extreme[side] - band) {
          near.push_back(sides[side][p]);
          if (side != 2 && flat[side][p] >= 0) {  // the bottom may stand on the floor
            ++s.around[side];
            s.around_flush[side] += flat[side][p];
          }
        }
      }
      if (near.size() >= 3) {
        edge[side] = median(near);
        ++s.edges_observed;
      } else {
        edge[side] = extreme[side];
      }
    }
    s.left = edge[0];
    s.right = std::max(edge[1], edge[0]);
    s.bottom = edge[2];
    s.top = std::max(edge[3], edge[2]);
    const Eigen::Vector3d centre = s.centre();
    s.distance = centre.norm();
    s.view_angle = std::acos(std::clamp(-s.n.dot(centre) / std::max(s.distance, 1e-9), -1.0, 1.0));

    // How much of its rectangle the region covers: of the beams that meet the plane inside
    // the rectangle, the share that belongs to the region (a door frame alone is a ring).
    // Only worth it for a region that Algorithm 1 keeps for some model.
    const bool upright_ok = std::asin(std::min(1.0, s.sin_tilt)) <= options_.max_tilt_deg * kDeg &&
                            s.width() <= s.height();
    if (upright_ok || any_not_upright) {
      int r0 = rows, r1 = -1, c0 = cols, c1 = -1;
      for (int q = span.begin; q < span.end; ++q) {
        const int r = order[q] / cols, c = order[q] % cols;
        r0 = std::min(r0, r);
        r1 = std::max(r1, r);
        c0 = std::min(c0, c);
        c1 = std::max(c1, c);
      }
      int inside = 0, covered = 0;
      for (int r = r0; r <= r1; ++r)
        for (int c = c0; c <= c1; ++c) {
          const Eigen::Vector3d dir = grid.direction(r, c).cast<double>();
          const double denom = s.n.dot(dir);
          if (denom > -0.05) continue;
          const Eigen::Vector3d q = (plane_d / denom) * dir - s.centroid;
          const double a = q.dot(s.u), b = q.dot(s.v);
          if (a < s.left || a > s.right || b < s.bottom || b > s.top) continue;
          ++inside;
          covered += label[r * cols + c] == static_cast<std::int32_t>(id);
        }
      s.fill = inside > 0 ? static_cast<double>(covered) / inside : 0.0;
    }

    // Algorithm 2: the models.
    int best = -1;
    Fit best_fit;
    for (std::size_t mi = 0; mi < models_.size(); ++mi) {
      Fit fit = fit_model(models_[mi], s, options_);
      if (best < 0 || fit.level > best_fit.level ||
          (fit.level == best_fit.level && fit.score < best_fit.score)) {
        best = static_cast<int>(mi);
        best_fit = std::move(fit);
      }
    }
    RegionReport report;
    report.label = static_cast<int>(id);
    report.pixels = count;
    report.coloured = span.coloured;
    report.mean_rgb = s.mean_rgb;
    report.rejection = best_fit.failure;
    report.detail = best_fit.detail;
    report.model = best_fit.level > 3 ? models_[best].name : std::string();
    report.width = s.width();
    report.height = s.height();
    report.distance = s.distance;
    report.view_angle = s.view_angle;
    report.plane_rms = s.rms;
    report.fill = s.fill;
    report.edges_observed = s.edges_observed;
    report.around = s.around[0] + s.around[1] + s.around[3];
    report.around_flush = s.around_flush[0] + s.around_flush[1] + s.around_flush[3];
    report.centre_world = T_world_sensor * centre;
    keep[id] = 1;
    if (best_fit.failure != RegionRejection::none) {
      result.rejected.push_back(std::move(report));
      continue;
    }
    const FeatureModel& model = models_[best];
    scan::Feature f;
    f.feature_class = model.feature_class;
    f.centre = T_world_sensor * centre;
    f.normal = R_ws * s.n;
    f.corners = {T_world_sensor * s.at(s.left, s.top), T_world_sensor * s.at(s.right, s.top),
                 T_world_sensor * s.at(s.right, s.bottom), T_world_sensor * s.at(s.left, s.bottom)};
    f.size = {s.width(), s.height()};
    f.confidence =
        static_cast<float>(std::exp(-0.5 * best_fit.score) * (0.6 + 0.1 * s.edges_observed));
    result.features.push_back(std::move(f));
    result.accepted.push_back(std::move(report));
  }
  for (std::size_t id = 0; id < regions.size(); ++id)
    if (!keep[id])
      for (int q = regions[id].begin; q < regions[id].end; ++q) label[order[q]] = -1;
  return result;
}

void keep_feature_texture(const FeatureExtraction& result, range::RangeImage& image) {
  if (image.colour_seen.empty()) return;
  if (result.region_of_pixel.size() != image.size())
    throw std::invalid_argument("keep_feature_texture: result is not of this image");
  std::vector<std::uint8_t> accepted;
  for (const RegionReport& r : result.accepted) {
    if (r.label >= static_cast<int>(accepted.size())) accepted.resize(r.label + 1, 0);
    accepted[r.label] = 1;
  }
  for (std::size_t i = 0; i < image.size(); ++i) {
    const int l = result.region_of_pixel[i];
    if (l >= 0 && l < static_cast<int>(accepted.size()) && accepted[l]) continue;
    image.colour_seen[i] = 0;
    image.colours_rgb[3 * i] = image.colours_rgb[3 * i + 1] = image.colours_rgb[3 * i + 2] = 0;
  }
}

}  // namespace comap::slave
