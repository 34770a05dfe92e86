#include "landmarks/surroundings_plane.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "landmarks/window_matching.h"

namespace comap::master::landmarks {

namespace {

// Grey-level standard deviation of a window (rows y0..y1, columns x0..x1 inclusive).
double window_spread(const cv::Mat& grey, int y0, int y1, int x0, int x1, int half) {
  double sum = 0, sum2 = 0;
  for (int yy = y0; yy <= y1; ++yy) {
    const std::uint8_t* row = grey.ptr<std::uint8_t>(yy);
    for (int xx = x0; xx <= x1; ++xx) {
      sum += row[xx];
      sum2 += static_cast<double>(row[xx]) * row[xx];
    }
  }
  const double n = (2.0 * half + 1) * (2.0 * half + 1);
  return std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
}

// The largest difference between two planes at the points the agreement is judged at.
double plane_deviation(const DisparityPlane& joint, const DisparityPlane& outline,
                       const cv::Rect& box, bool both_sides, bool left_seen) {
  const double cu = box.x + 0.5 * box.width, cv_ = box.y + 0.5 * box.height;
  const double left_u = box.x, right_u = box.x + box.width;
  if (both_sides)
    return std::max({std::abs(joint.at(cu, cv_) - outline.at(cu, cv_)),
                     std::abs(joint.at(left_u, cv_) - outline.at(left_u, cv_)),
                     std::abs(joint.at(right_u, cv_) - outline.at(right_u, cv_))});
  // One side seen (the other beyond the right image's border): the outline's plane has no
  // slope along u, so only the seen side can be compared; the surroundings give the slope.
  const double seen_u = left_seen ? left_u : right_u;
  return std::max(std::abs(joint.at(seen_u, box.y + 0.25 * box.height) -
                           outline.at(seen_u, box.y + 0.25 * box.height)),
                  std::abs(joint.at(seen_u, box.y + 0.75 * box.height) -
                           outline.at(seen_u, box.y + 0.75 * box.height)));
}

}  // namespace

std::vector<DisparityPoint> surroundings_points(const cv::Mat& left_grey, const cv::Mat& right_grey,
                                                const cv::Rect& box, const DisparityPlane& plane,
                                                const RegionStereoOptions& o) {
  const cv::Rect image(0, 0, left_grey.cols, left_grey.rows);
  const int hw = o.patch_half, step = o.patch_step;
  const int gap = std::max(4, static_cast<int>(o.surround_gap * box.width));
  const int band =
      std::max({3 * step, static_cast<int>(o.surround_band * box.width), o.min_surround_band});
  const cv::Rect bands[3] = {
      cv::Rect(box.x - gap - band, box.y, band, box.height),
      cv::Rect(box.x + box.width + gap, box.y, band, box.height),
      cv::Rect(box.x - gap - band / 2, box.y - gap - band, box.width + 2 * gap + band, band)};
  const cv::Rect safe(hw + 2, hw, image.width - 2 * hw - 4, image.height - 2 * hw);
  std::vector<DisparityPoint> points;
  for (const cv::Rect& bnd : bands) {
    const cv::Rect r = bnd & safe;
    for (int y = r.y + step / 2; y < r.y + r.height; y += step) {
      for (int x = r.x + step / 2; x < r.x + r.width; x += step) {
        const int y0 = y - hw, y1 = y + hw, x0 = x - hw, x1 = x + hw;
        // Texture enough to match.
        if (window_spread(left_grey, y0, y1, x0, x1, hw) < o.min_patch_std) continue;
        const int di = static_cast<int>(std::lround(plane.at(x, y)));
        const DisparityMatch m =
            best_disparity(left_grey, right_grey, y0, y1, x0, x1, di - 2, di + 2);
        if (m.disparity < 0 || m.score < o.min_patch_score) continue;
        const double d = refine_disparity(left_grey, right_grey, y0, y1, x0, x1, m.disparity);
        points.push_back({static_cast<double>(x), static_cast<double>(y), d, 1.0});
      }
    }
  }
  return points;
}

SurroundingsPlane surroundings_plane(const cv::Mat& left_grey, const cv::Mat& right_grey,
                                     const cv::Rect& box,
                                     const std::vector<DisparityPoint>& outline,
                                     const DisparityPlane& outline_plane, double d_centre,
                                     bool both_sides, bool left_seen,
                                     const RegionStereoOptions& o) {
  SurroundingsPlane out;
  std::vector<DisparityPoint> all = outline;
  for (auto& e : all) e.w = o.edge_weight;
  const std::vector<DisparityPoint> context =
      surroundings_points(left_grey, right_grey, box, outline_plane, o);
  all.insert(all.end(), context.begin(), context.end());
  out.points = static_cast<int>(context.size());
  if (out.points < o.min_surround_points) return out;
  const PlaneFit joint = fit_plane(all, true, d_centre);
  // Only when the surroundings agree with the outline (the face is flush with them).
  const double dev = plane_deviation(joint.plane, outline_plane, box, both_sides, left_seen);
  if (dev <= o.max_surround_deviation && joint.inliers >= o.min_surround_points) {
    out.plane = joint.plane;
    out.ok = true;
  }
  return out;
}

}  // namespace comap::master::landmarks
