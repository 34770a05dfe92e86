#include "landmarks/landmark_extractor.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace comap::master::landmarks {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// x = m y + q through points (y, x), robust (two trimming passes).
struct Line {
  double m = 0.0, q = 0.0;
  bool ok = false;
  double off = 0.0;  // share of the points farther than 3.5 px from the line
};
Line fit_line(const std::vector<cv::Point2d>& pts) {
  Line l;
  if (pts.size() < 3) return l;
  std::vector<double> w(pts.size(), 1.0);
  for (int it = 0; it < 3; ++it) {
    double sw = 0, sy = 0, sx = 0, syy = 0, sxy = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      sw += w[i];
      sy += w[i] * pts[i].x;
      sx += w[i] * pts[i].y;
      syy += w[i] * pts[i].x * pts[i].x;
      sxy += w[i] * pts[i].x * pts[i].y;
    }
    const double den = sw * syy - sy * sy;
    if (sw < 2 || std::abs(den) < 1e-9) return l;
    l.m = (sw * sxy - sy * sx) / den;
    l.q = (sx - l.m * sy) / sw;
    l.ok = true;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double r = std::abs(pts[i].y - (l.m * pts[i].x + l.q));
      w[i] = r < 1.5 ? 1.0 : (r < 4.0 ? 1.5 / r : 0.0);
    }
  }
  int off = 0;
  for (const auto& p : pts)
    if (std::abs(p.y - (l.m * p.x + l.q)) > 3.5) ++off;
  l.off = static_cast<double>(off) / static_cast<double>(pts.size());
  return l;
}

// Intersection of a "vertical" line x = mv y + qv and a "horizontal" one y = mh x + qh.
cv::Point2f intersect(const Line& v, const Line& h) {
  const double den = 1.0 - v.m * h.m;
  const double x = (v.m * h.q + v.q) / den;
  const double y = h.m * x + h.q;
  return {static_cast<float>(x), static_cast<float>(y)};
}

cv::Mat dilated_mask(const cv::Mat& mask, int px) {
  cv::Mat out;
  cv::dilate(mask, out,
             cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * px + 1, 2 * px + 1)));
  return out;
}

// Median of the valid dense disparities in a rectangle, or -1.
double median_disparity(const cv::Mat& disp, const cv::Rect& r_in) {
  const cv::Rect r = r_in & cv::Rect(0, 0, disp.cols, disp.rows);
  if (r.area() <= 0) return -1;
  std::vector<float> v;
  v.reserve(static_cast<std::size_t>(r.area()));
  for (int y = r.y; y < r.y + r.height; ++y) {
    const float* row = disp.ptr<float>(y);
    for (int x = r.x; x < r.x + r.width; ++x)
      if (row[x] > 0) v.push_back(row[x]);
  }
  if (v.size() < static_cast<std::size_t>(std::max(10, r.area() / 4))) return -1;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

enum class HandleEvidence { seen, absent, unknown };

// Does the face show its handle? Where the model puts it (handle_height above the bottom,
// handle_inset in from either vertical edge) the colours inside the face's outline (`quad`,
// shrunk by two pixels and a half) must hold one compact, flat blob that stands out of the
// face's own colour (a steel lever on a painted leaf can have the leaf's grey level, not
// its colour). Corners: TL, TR, BR, BL in the camera frame, bottom and top completed.
// `side_unseen` (left, right): that vertical edge is cut by the border or hidden, so the
// outline there is not the face's edge and a lever beside it cannot be placed.
HandleEvidence handle_evidence(const cv::Mat& bgr, const std::array<cv::Point2f, 4>& quad,
                               const std::array<Eigen::Vector3d, 4>& k,
                               const camera::StereoCamera& cam, const ClassModel& model,
                               double gain, const std::array<bool, 2>& side_unseen) {
  std::vector<cv::Point2f> poly(quad.begin(), quad.end());
  cv::Point2f centre(0, 0);
  for (const auto& p : poly) centre += p * 0.25f;
  for (auto& p : poly) {
    const cv::Point2f d = centre - p;
    const float n = std::sqrt(d.dot(d));
    if (n > 5) p += d * (2.5f / n);
  }
  // A door has its lever beside one of its two vertical edges: it is absent only when both
  // places were looked at.
  int sides_examined = 0;
  for (int side = 0; side < 2; ++side) {
    if (side_unseen[side]) continue;
    const Eigen::Vector3d& bottom = side == 0 ? k[3] : k[2];
    const Eigen::Vector3d& top = side == 0 ? k[0] : k[1];
    const Eigen::Vector3d& other = side == 0 ? k[2] : k[3];
    const Eigen::Vector3d up = (top - bottom).normalized();
    const Eigen::Vector3d in = (other - bottom).normalized();
    const Eigen::Vector3d p = bottom + up * model.handle_height + in * model.handle_inset;
    if (p.z() <= 0.1) continue;
    const double f = cam.fx / p.z();
    // The lever must stand out of the noise, which a dark frame's exposure gain raises: its
    // absence says nothing when it would be thinner than 1.5 px, times the gain.
    if (0.024 * f < 1.5 * gain) continue;
    const double u = cam.fx * p.x() / p.z() + cam.cx, v = cam.fy * p.y() / p.z() + cam.cy;
    const int hw = std::max(4, static_cast<int>(0.13 * f));
    const int hh = std::max(3, static_cast<int>(0.07 * f));
    const cv::Rect win(static_cast<int>(u) - hw, static_cast<int>(v) - hh, 2 * hw + 1, 2 * hh + 1);
    if ((win & cv::Rect(0, 0, bgr.cols, bgr.rows)) != win) continue;
    // A 3x3 mean first: the lever is a few pixels thick, the noise (doubled at night) is
    // per pixel.
    cv::Mat smooth;
    cv::blur(bgr(win), smooth, cv::Size(3, 3), cv::Point(-1, -1), cv::BORDER_REPLICATE);
    cv::Mat inside(win.size(), CV_8U, cv::Scalar(0));
    std::vector<cv::Vec3b> values;
    values.reserve(static_cast<std::size_t>(win.area()));
    for (int y = 0; y < win.height; ++y) {
      const cv::Vec3b* row = smooth.ptr<cv::Vec3b>(y);
      for (int x = 0; x < win.width; ++x)
        if (cv::pointPolygonTest(
                poly, cv::Point2f(static_cast<float>(x + win.x), static_cast<float>(y + win.y)),
                false) > 0) {
          inside.at<std::uint8_t>(y, x) = 255;
          values.push_back(row[x]);
        }
    }
    if (static_cast<int>(values.size()) < win.area() / 3) continue;  // mostly off the face
    ++sides_examined;
    int median[3];
    std::vector<int> channel(values.size());
    for (int c = 0; c < 3; ++c) {
      for (std::size_t i = 0; i < values.size(); ++i) channel[i] = values[i][c];
      auto mid = channel.begin() + static_cast<std::ptrdiff_t>(channel.size() / 2);
      std::nth_element(channel.begin(), mid, channel.end());
      median[c] = *mid;
    }
    auto deviation = [&](const cv::Vec3b& v) {
      return std::abs(v[0] - median[0]) + std::abs(v[1] - median[1]) + std::abs(v[2] - median[2]);
    };
    std::vector<int> dev(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) dev[i] = deviation(values[i]);
    auto dmid = dev.begin() + static_cast<std::ptrdiff_t>(dev.size() / 2);
    std::nth_element(dev.begin(), dmid, dev.end());
    // Noise alone gives a median L1 deviation of about 2.4 sigma over three channels.
    const double threshold = std::max(3.0 * std::max(1, *dmid), 30.0 / gain);
    cv::Mat outlier(win.size(), CV_8U, cv::Scalar(0));
    for (int y = 0; y < win.height; ++y)
      for (int x = 0; x < win.width; ++x)
        if (inside.at<std::uint8_t>(y, x) && deviation(smooth.at<cv::Vec3b>(y, x)) > threshold)
          outlier.at<std::uint8_t>(y, x) = 255;
    // Columns standing out over most of their height are an edge or a fold running through
    // the window (an oblique face's outline), not the lever: drop them.
    for (int x = 0; x < win.width; ++x) {
      int in = 0, out = 0;
      for (int y = 0; y < win.height; ++y) {
        in += inside.at<std::uint8_t>(y, x) != 0;
        out += outlier.at<std::uint8_t>(y, x) != 0;
      }
      if (in > 0 && out > 0.7 * in)
        for (int y = 0; y < win.height; ++y) outlier.at<std::uint8_t>(y, x) = 0;
    }
    // A face's outline runs through the window as a thin vertical line of mixed pixels:
    // an opening across three columns removes it where it touches the lever, which is
    // horizontal and wider.
    cv::morphologyEx(outlier, outlier, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 1)));
    // The lever: one compact, flat blob.
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(outlier, labels, stats, centroids, 8);
    const double expected = 0.12 * f * 0.024 * f;
    // Lever 2.4 cm thick, its 5 cm depth seen from above or below, the 3x3 mean.
    const double max_height = 0.045 * f + 5.0;
    for (int c = 1; c < n; ++c) {
      const int area = stats.at<int>(c, cv::CC_STAT_AREA);
      const int w = stats.at<int>(c, cv::CC_STAT_WIDTH), h = stats.at<int>(c, cv::CC_STAT_HEIGHT);
      if (area >= std::max(3.0, 0.15 * expected) && h <= max_height && w >= 0.4 * h)
        return HandleEvidence::seen;
    }
  }
  return sides_examined == 2 ? HandleEvidence::absent : HandleEvidence::unknown;
}

}  // namespace

LandmarkObservation DetectedLandmark::observation(std::int64_t stamp_ns) const {
  LandmarkObservation o;
  o.landmark_class = landmark_class;
  o.centre = centre_world;
  o.normal = normal_world;
  o.corners = corners_world;
  o.size = size;
  o.colour_rgb = colour_rgb;
  o.visibility = std::min(visibility_left, visibility_right);
  o.weight = 1.0 / std::max(1.0, distance * distance);
  o.stamp_ns = stamp_ns;
  return o;
}

std::array<cv::Point2f, 4> mask_quad(const cv::Mat& mask, const cv::Point& origin,
                                     std::array<double, 4>* off_line) {
  if (off_line) off_line->fill(1.0);
  std::vector<cv::Point2d> left, right, top, bottom;  // (along, across) pairs
  const int rows = mask.rows, cols = mask.cols;
  int y0 = rows, y1 = -1, x0 = cols, x1 = -1;
  for (int y = 0; y < rows; ++y) {
    const std::uint8_t* r = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < cols; ++x)
      if (r[x]) {
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
      }
  }
  std::array<cv::Point2f, 4> q{};
  if (y1 < 0) return q;
  const int h = y1 - y0 + 1, w = x1 - x0 + 1;
  for (int y = y0 + h / 8; y <= y1 - h / 8; ++y) {
    const std::uint8_t* r = mask.ptr<std::uint8_t>(y);
    int first = -1, last = -1;
    for (int x = x0; x <= x1; ++x)
      if (r[x]) {
        if (first < 0) first = x;
        last = x;
      }
    if (first < 0) continue;
    left.emplace_back(y, first - 0.5);
    right.emplace_back(y, last + 0.5);
  }
  for (int x = x0 + w / 8; x <= x1 - w / 8; ++x) {
    int first = -1, last = -1;
    for (int y = y0; y <= y1; ++y)
      if (mask.at<std::uint8_t>(y, x)) {
        if (first < 0) first = y;
        last = y;
      }
    if (first < 0) continue;
    top.emplace_back(x, first - 0.5);
    bottom.emplace_back(x, last + 0.5);
  }
  const Line L = fit_line(left), R = fit_line(right), T = fit_line(top), B = fit_line(bottom);
  if (off_line) *off_line = {L.off, R.off, T.off, B.off};
  if (!(L.ok && R.ok && T.ok && B.ok)) {
    q = {cv::Point2f(x0 - 0.5f, y0 - 0.5f), cv::Point2f(x1 + 0.5f, y0 - 0.5f),
         cv::Point2f(x1 + 0.5f, y1 + 0.5f), cv::Point2f(x0 - 0.5f, y1 + 0.5f)};
  } else {
    q = {intersect(L, T), intersect(R, T), intersect(R, B), intersect(L, B)};
  }
  for (auto& p : q) p += cv::Point2f(static_cast<float>(origin.x), static_cast<float>(origin.y));
  return q;
}

std::array<cv::Point2f, 4> landmark_corners(const cv::Mat& grey, const DetectedLandmark& lm,
                                            CornerMethod method, const LandmarkExtractorOptions& o,
                                            std::array<bool, 4>* detected) {
  std::array<cv::Point2f, 4> quad = mask_quad(lm.mask, lm.mask_roi.tl());
  std::array<bool, 4> found{};
  const cv::Mat search = dilated_mask(lm.mask, 3);
  const auto corners = detect_corners(method, grey, lm.mask_roi, search, o.corners);
  const double gate = std::max(
      o.corner_gate_px, o.corner_gate_fraction * std::min(lm.box_left.width, lm.box_left.height));
  const cv::Rect inner(2, 2, grey.cols - 4, grey.rows - 4);
  for (int i = 0; i < 4; ++i) {
    if (!inner.contains(cv::Point(static_cast<int>(quad[i].x), static_cast<int>(quad[i].y))))
      continue;  // a corner on the image border is the border, not the landmark's
    double best = gate;
    for (const Corner& c : corners) {
      const double d = cv::norm(c.position - quad[i]);
      if (d < best) {
        best = d;
        quad[i] = c.position;
        found[i] = true;
      }
    }
  }
  if (detected) *detected = found;
  return quad;
}

LandmarkExtractor::LandmarkExtractor(LandmarkKnowledge knowledge, LandmarkExtractorOptions options)
    : knowledge_(std::move(knowledge)), options_(std::move(options)) {}

LandmarkExtraction LandmarkExtractor::extract(const StereoInput& in) const {
  LandmarkExtraction out;
  const auto t_start = Clock::now();
  const camera::StereoCamera& cam = in.camera;

  auto t = Clock::now();
  const Preprocessed pre = preprocess(in.left, options_.preprocess);
  cv::Mat right_grey;
  cv::cvtColor(in.right, right_grey, cv::COLOR_BGR2GRAY);
  out.timings.preprocess = ms_since(t);

  if (options_.dense_stereo) {
    t = Clock::now();
    out.disparity = compute_disparity(pre.grey, right_grey, options_.dense);
    out.timings.dense_stereo = ms_since(t);
  }

  t = Clock::now();
  const Segmentation seg = grow_regions(pre, options_.regions);
  out.timings.regions = ms_since(t);
  out.regions = static_cast<int>(seg.regions.size());
  out.level1_regions = seg.level1_regions;
  out.false_boundaries_removed = seg.false_boundaries_removed;
  out.region_boxes.reserve(seg.regions.size());
  for (const Region& r : seg.regions) out.region_boxes.push_back(r.box);
  out.region_labels = seg.labels;

  t = Clock::now();
  double corner_ms = 0.0;
  // Dark frames: weaker outlines are still outlines.
  RegionStereoOptions stereo_options = options_.stereo;
  stereo_options.min_edge_gradient = std::max(options_.stereo.min_edge_gradient / pre.gain,
                                              0.4 * options_.stereo.min_edge_gradient);
  const Eigen::Isometry3d& T = in.T_world_left;
  const cv::Rect image(0, 0, in.left.cols, in.left.rows);
  for (const Region& r : seg.regions) {
    if (!plausible_region(r, knowledge_)) continue;
    ++out.candidates;
    const cv::Mat mask = region_mask(seg, r.label, r.box);
    Candidate c;
    c.region = r.label;
    c.box = r.box;
    c.mean_hsv = r.mean_hsv;
    c.fill = r.fill;
    const int edge = 2 * seg.scale;
    c.clipped_left = r.box.x < edge;
    c.clipped_top = r.box.y < edge;
    c.clipped_right = r.box.br().x > image.width - edge;
    c.clipped_bottom = r.box.br().y > image.height - edge;
    c.stereo = match_region(pre.grey, pre.dx, right_grey, r.box, mask, stereo_options);
    RejectedCandidate rej{r.box, "", Eigen::Vector2d::Zero(), 0.0};
    if (!c.stereo.ok) {
      rej.reason = "stereo";
      out.rejected.push_back(rej);
      continue;
    }
    c.quad_px = mask_quad(mask, r.box.tl(), &c.outline_off);
    measure(cam, T, c);
    if (!out.disparity.empty()) {
      // Occluders: a strip just outside each side that is clearly nearer than the plane.
      const cv::Rect& b = r.box;
      const int t = std::max(4, std::min(b.width, b.height) / 10), gap = 3;
      const int mw = b.width * 3 / 5, mh = b.height * 3 / 5;
      const cv::Rect strips[4] = {cv::Rect(b.x - gap - t, b.y + b.height / 5, t, mh),
                                  cv::Rect(b.br().x + gap, b.y + b.height / 5, t, mh),
                                  cv::Rect(b.x + b.width / 5, b.y - gap - t, mw, t),
                                  cv::Rect(b.x + b.width / 5, b.br().y + gap, mw, t)};
      bool* flags[4] = {&c.occluded_left, &c.occluded_right, &c.occluded_top, &c.occluded_bottom};
      for (int k = 0; k < 4; ++k) {
        const double d = median_disparity(out.disparity, strips[k]);
        if (d <= 0) continue;
        const cv::Point2d m(strips[k].x + 0.5 * strips[k].width,
                            strips[k].y + 0.5 * strips[k].height);
        const double dp = c.stereo.plane.at(m.x, m.y);
        if (dp <= 0) continue;
        const double z_plane = cam.fx * cam.baseline / dp, z = cam.fx * cam.baseline / d;
        // Nearer by the margin, and by more than dense stereo's noise (which is a fixed
        // share of a pixel, so a large share of a far face's depth).
        const double noise = options_.dense_disparity_noise;
        if (!(z < z_plane - options_.occluder_margin && d - dp > noise)) continue;
        // The floor in front of a face's bottom edge lies nearer but hides nothing of it:
        // below the face, a surface that may be the floor within dense stereo's noise (its
        // height along the ray between the disparities d -+ that noise) is taken for it.
        if (k == 3) {
          const double z_far = (T * cam.point(m.x, m.y, std::max(0.1, d - noise))).z();
          const double z_near = (T * cam.point(m.x, m.y, d + noise)).z();
          if (std::min(z_far, z_near) < options_.floor_tolerance &&
              std::max(z_far, z_near) > -options_.floor_tolerance)
            continue;
        }
        *flags[k] = true;
      }
    }
    rej.size = c.planar.size;
    rej.distance = c.planar.centre_camera.norm();

    Classification cls = classify(c, knowledge_, options_.classifier);
    const ClassModel* model =
        cls.landmark_class.empty() ? nullptr : knowledge_.find(cls.landmark_class);
    // A door is set in a wall: the wall on both sides of it lies at its depth. A box that
    // stands out of the wall behind it (a cabinet, a locker) is not a door. (Above the face
    // the wall's weak texture and the ceiling make SGBM unreliable, so only the sides.)
    if (model && model->shape == Shape::rectangle && !out.disparity.empty()) {
      const cv::Rect& b = r.box;
      const int sw = std::max(6, b.width / 5), gap = std::max(6, b.width / 8);
      const int y = b.y + b.height / 5, h = b.height * 3 / 5;
      const cv::Rect strips[2] = {cv::Rect(b.x - gap - sw, y, sw, h),
                                  cv::Rect(b.br().x + gap, y, sw, h)};
      int sides = 0, protruding = 0;
      for (const cv::Rect& strip : strips) {
        const double d = median_disparity(out.disparity, strip);
        if (d <= 0) continue;
        ++sides;
        const double u = strip.x + 0.5 * strip.width, v = strip.y + 0.5 * strip.height;
        const double z_wall = cam.fx * cam.baseline / d;
        const double z_plane = cam.fx * cam.baseline / std::max(0.1, c.face_plane().at(u, v));
        if (z_wall - z_plane > options_.max_door_protrusion) ++protruding;
      }
      if (sides == 2 && protruding == 2) {
        cls.landmark_class.clear();
        cls.reason = "protrudes from the wall";
        model = nullptr;
      }
    }
    if (!model) {
      rej.reason = cls.reason;
      out.rejected.push_back(rej);
      continue;
    }

    DetectedLandmark lm;
    lm.landmark_class = cls.landmark_class;
    lm.score = cls.score;
    lm.region = r.label;
    lm.box_left = r.box;
    lm.visibility_left = cls.visibility_left;
    lm.visibility_right = cls.visibility_right;
    lm.disparity = model->shape == Shape::rectangle ? c.face_plane() : c.stereo.plane;
    lm.surroundings_used = model->shape == Shape::rectangle && c.stereo.surround_ok;
    lm.colour_rgb = {cv::saturate_cast<std::uint8_t>(r.mean_bgr[2]),
                     cv::saturate_cast<std::uint8_t>(r.mean_bgr[1]),
                     cv::saturate_cast<std::uint8_t>(r.mean_bgr[0])};
    lm.mask_roi = cv::Rect(r.box.x - 6, r.box.y - 6, r.box.width + 12, r.box.height + 12) & image;
    lm.mask = region_mask(seg, r.label, lm.mask_roi);
    lm.corners_px = c.quad_px;
    lm.clipped = {c.clipped_left, c.clipped_right, c.clipped_top, c.clipped_bottom};
    lm.occluded = {c.occluded_left, c.occluded_right, c.occluded_top, c.occluded_bottom};
    const Measurement& g = c.measurement(model->shape);
    std::array<Eigen::Vector3d, 4> corners = g.corners_camera;
    Eigen::Vector3d normal = g.normal_camera;
    if (model->shape == Shape::rectangle) {
      const auto tc = Clock::now();
      lm.corners_px =
          landmark_corners(pre.grey, lm, options_.corner_method, options_, &lm.corner_detected);
      corner_ms += ms_since(tc);
      for (int i = 0; i < 4; ++i) {
        const cv::Point2f& p = lm.corners_px[i];
        corners[i] = cam.point(p.x, p.y, c.face_plane().at(p.x, p.y));
      }
      // Complete a door whose bottom or top edge is not seen (cut by the image border or
      // hidden) from its model: it stands on the floor (the learned bottom height) and has
      // the learned height; the side edges are extended to those heights.
      const double model_bottom = 0.5 * (model->bottom_min + model->bottom_max);
      for (int side = 0; side < 2; ++side) {
        const int top_i = side == 0 ? 0 : 1, bot_i = side == 0 ? 3 : 2;
        const Eigen::Vector3d a = T * corners[top_i], b = T * corners[bot_i];
        const Eigen::Vector3d dir = (b - a).normalized();  // downwards along the edge
        if (!(dir.z() < -0.5)) continue;                   // not an upright edge
        const double bottom_z = c.bottom_unseen() ? model_bottom : b.z();
        const double top_z = c.top_unseen() ? bottom_z + model->size_mean.y() : a.z();
        if (c.bottom_unseen() && b.z() > bottom_z) {
          corners[bot_i] = T.inverse() * (b + dir * ((bottom_z - b.z()) / dir.z()));
          lm.corner_extrapolated[bot_i] = true;
        }
        if (c.top_unseen() && a.z() < top_z) {
          corners[top_i] = T.inverse() * (a + dir * ((top_z - a.z()) / dir.z()));
          lm.corner_extrapolated[top_i] = true;
        }
      }
      if (model->handle) {
        // Sides (left, right, top, bottom) cut by the border or hidden.
        const auto unseen = [&](int side) { return lm.clipped[side] || lm.occluded[side]; };
        const HandleEvidence h = handle_evidence(in.left, lm.corners_px, corners, cam, *model,
                                                 pre.gain, {unseen(0), unseen(1)});
        if (h == HandleEvidence::absent) {
          rej.reason = cls.landmark_class + ": no handle";
          out.rejected.push_back(rej);
          continue;
        }
        // Neither the lever's place nor where it stands on the floor seen, and one vertical
        // edge unseen too: what is left of the face (a grey panel or a window cut by the
        // border and hidden below) is too little to call it a door.
        if (h == HandleEvidence::unknown && unseen(3) && (unseen(0) || unseen(1))) {
          rej.reason = cls.landmark_class + ": too little seen";
          out.rejected.push_back(rej);
          continue;
        }
      }
      const Eigen::Vector3d nn = (corners[1] - corners[0]).cross(corners[3] - corners[0]);
      if (nn.norm() > 1e-9) normal = nn.normalized();
    }
    const Eigen::Vector3d centre = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
    if (normal.dot(centre) > 0) normal = -normal;
    lm.size = {0.5 * ((corners[1] - corners[0]).norm() + (corners[2] - corners[3]).norm()),
               0.5 * ((corners[3] - corners[0]).norm() + (corners[2] - corners[1]).norm())};
    for (int i = 0; i < 4; ++i) lm.corners_world[i] = T * corners[i];
    lm.centre_world = T * centre;
    lm.normal_world = T.linear() * normal;
    lm.distance = centre.norm();
    out.landmarks.push_back(std::move(lm));
  }
  out.timings.corners = corner_ms;
  out.timings.classify = ms_since(t) - corner_ms;
  out.timings.total = ms_since(t_start);
  return out;
}

}  // namespace comap::master::landmarks
