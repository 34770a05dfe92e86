#include "landmarks/classifier.h"

#include <algorithm>
#include <cmath>

namespace comap::master::landmarks {

namespace {

// Why a face does not pass for a rectangle of the class (null: it does).
const char* rectangle_rejection(const Candidate& c, const Measurement& g,
                                const ClassifierOptions& o) {
  // Enough of the outline: at most two sides unseen, and a face cut at top and bottom must
  // show both vertical sides.
  const bool lu = c.clipped_left || c.occluded_left, ru = c.clipped_right || c.occluded_right;
  const int unseen = lu + ru + c.top_unseen() + c.bottom_unseen();
  if (unseen >= 3 || (c.top_unseen() && c.bottom_unseen() && (lu || ru))) return "outline unseen";
  // The bottom is left out: furniture in front often notches it.
  const bool seen[3] = {!lu, !ru, !c.top_unseen()};
  double off = 0.0;
  for (int s = 0; s < 3; ++s)
    if (seen[s]) off = std::max(off, c.outline_off[s]);
  if (off > o.max_outline_off) return "not a rectangle";
  if (std::abs(std::asin(std::clamp(g.normal_world_z, -1.0, 1.0))) > o.max_tilt)
    return "not upright";
  if (g.view_angle > o.max_view_angle) return "view angle";
  return nullptr;
}

// Where it stands: the bottom edge (or, when the bottom is unseen, the top edge less the
// class's height, with slack for the height range) above the floor, with slack for the
// pose's uncertainty (an edge's height is wrong by the height error plus its distance times
// the pitch error). Neither edge seen: only the size says what it is.
bool stands_where_the_class_does(const Candidate& c, const Measurement& g, const ClassModel& m,
                                 const ClassifierOptions& o) {
  double bottom = g.bottom_height;
  if (c.bottom_unseen()) bottom = g.top_height - m.size_mean.y();
  const double pose_slack =
      o.pose_height_error +
      g.centre_camera.norm() * std::tan(std::abs(o.pose_pitch_error_deg) * M_PI / 180.0);
  const double slack =
      (c.bottom_unseen() ? (m.size_max.y() - m.size_min.y()) / 2 + 0.05 : 0.0) + pose_slack;
  if (c.bottom_unseen() && c.top_unseen()) return true;
  return !(bottom < m.bottom_min - slack || bottom > m.bottom_max + slack);
}

// A landmark seen whole has the class's whole extent: the visibility allowance is for
// landmarks cut by the border or hidden, not for smaller things seen whole. A rectangle with
// its top and bottom edges both seen is no lower than the class's lowest (less 1.5 px of
// measurement): a low cabinet is no door. Its width is left out: one leaf of a double door
// is narrower than a door. A cylinder with all four sides seen is no squatter than the
// class's widest over its lowest (plus 1.5 px on each side): a sign of an extinguisher's
// colour is no extinguisher. (Its height alone would not do: an extinguisher's top is often
// measured short, its cap a region of its own.)
const char* part_seen_whole(const Candidate& c, const Measurement& g, const ClassModel& m) {
  const bool top_bottom_seen = !c.top_unseen() && !c.bottom_unseen();
  const bool sides_seen =
      !(c.clipped_left || c.occluded_left || c.clipped_right || c.occluded_right);
  const double w_px = std::max(1, c.box.width), h_px = std::max(1, c.box.height);
  if (m.shape == Shape::rectangle) {
    if (top_bottom_seen && g.size.y() < m.size_min.y() - 1.5 * g.size.y() / h_px)
      return "too small";
    return nullptr;
  }
  if (top_bottom_seen && sides_seen && g.size.y() > 0) {
    const double max_aspect = m.size_max.x() / m.size_min.y();
    if (g.size.x() / g.size.y() > max_aspect * (1.0 + 1.5 / w_px + 1.5 / h_px)) return "squat";
  }
  return nullptr;
}

struct ClassFit {
  const char* rejected = nullptr;  // the first test failed, null when the class fits
  double score = 0.0;
  double visibility_left = 0.0, visibility_right = 0.0;
};

ClassFit fit_class(const Candidate& c, const ClassModel& m, const LandmarkKnowledge& k,
                   const ClassifierOptions& o) {
  ClassFit f;
  const Measurement& g = c.measurement(m.shape);
  if (!m.colour_match(c.mean_hsv)) return {"colour"};
  if (c.fill < m.min_fill) return {"fill"};
  if (!c.stereo.ok || c.stereo.match_score < o.min_match_score) return {"stereo"};
  if (c.stereo.rms > o.max_plane_rms) return {"plane rms"};
  // A plane whose disparity falls to zero or below within the outline puts corners at or
  // behind the camera, where an upward ray runs down to the floor: no measurement at all.
  for (const Eigen::Vector3d& k : g.corners_camera)
    if (!(k.z() > 0.1)) return {"behind the camera"};
  if (m.shape == Shape::rectangle)
    if (const char* why = rectangle_rejection(c, g, o)) return {why};
  // Metric size: never larger than the class, and seen at least min_visibility of it.
  if (g.size.x() > m.size_max.x() || g.size.y() > m.size_max.y()) return {"too large"};
  if (const char* why = part_seen_whole(c, g, m)) return {why};
  const double vis_w = std::min(1.0, g.size.x() / m.size_min.x());
  const double vis_h = std::min(1.0, g.size.y() / m.size_min.y());
  f.visibility_left = vis_w * vis_h;
  f.visibility_right = f.visibility_left * c.stereo.right_inside;
  if (f.visibility_left < k.min_visibility || f.visibility_right < k.min_visibility)
    return {"visibility"};
  if (!stands_where_the_class_does(c, g, m, o)) return {"bottom height"};
  const double size_dev = (g.size - m.size_mean).cwiseQuotient(m.size_mean).norm();
  f.score = std::clamp(1.0 - size_dev, 0.0, 1.0) * c.stereo.match_score;
  return f;
}

}  // namespace

bool plausible_region(const Region& r, const LandmarkKnowledge& k) {
  // Too few pixels to measure (an extinguisher beyond about 9 m): not a feature yet.
  if (r.box.height < 30 || r.box.width < 6 || r.area < 150) return false;
  for (const ClassModel& m : k.classes)
    if (r.fill >= m.min_fill - 0.1 && m.colour_match(r.mean_hsv)) return true;
  return false;
}

Classification classify(const Candidate& c, const LandmarkKnowledge& k,
                        const ClassifierOptions& o) {
  Classification best;
  best.reason = "no class";
  std::string reason;
  for (const ClassModel& m : k.classes) {
    const ClassFit f = fit_class(c, m, k, o);
    if (f.rejected) {
      reason += (reason.empty() ? "" : "; ") + m.name + ": " + f.rejected;
      continue;
    }
    if (f.score > best.score || best.landmark_class.empty()) {
      best.landmark_class = m.name;
      best.score = f.score;
      best.visibility_left = f.visibility_left;
      best.visibility_right = f.visibility_right;
      best.reason = "ok";
    }
  }
  if (best.landmark_class.empty()) best.reason = reason.empty() ? "no class" : reason;
  return best;
}

}  // namespace comap::master::landmarks
