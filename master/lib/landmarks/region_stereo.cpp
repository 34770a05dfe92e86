#include "landmarks/region_stereo.h"

#include <array>

#include "landmarks/coarse_disparity.h"
#include "landmarks/disparity_plane.h"
#include "landmarks/outline_matching.h"
#include "landmarks/surroundings_plane.h"

namespace comap::master::landmarks {

RegionStereo match_region(const cv::Mat& left_grey, const cv::Mat& left_dx,
                          const cv::Mat& right_grey, const cv::Rect& box_in, const cv::Mat& mask,
                          const RegionStereoOptions& o) {
  RegionStereo out;
  const cv::Rect image(0, 0, left_grey.cols, left_grey.rows);
  const cv::Rect box = box_in & image;
  if (box.width < 4 || box.height < 8 || mask.size() != box_in.size()) return out;

  // 1. Coarse disparity.
  const CoarseMatch coarse = coarse_disparity(left_grey, right_grey, box, o);
  if (!coarse.ok) return out;
  out.coarse_disparity = coarse.disparity;
  out.match_score = coarse.score;
  const double d0 = out.coarse_disparity;
  out.right_inside = right_inside(box, d0, image.width);
  if (out.match_score < o.min_match_score || d0 < o.min_disparity || d0 > o.max_disparity)
    return out;

  // 2. Boundary edges row by row, each side around its strip's disparity.
  const OutlineRows rows = outline_rows(mask, box_in, box, image.height, o);
  if (rows.size() < 3) return out;
  const std::array<SideStrip, 2> strips =
      match_side_strips(left_grey, right_grey, rows, box, d0, o);
  out.side_disparity[0] = strips[0].disparity;
  out.side_disparity[1] = strips[1].disparity;
  const OutlineMatch outline = match_outline(left_grey, left_dx, right_grey, rows, box, strips, o);
  std::vector<DisparityPoint> pts = outline.points;
  out.samples.reserve(pts.size());
  for (const DisparityPoint& p : pts)
    out.samples.emplace_back(static_cast<float>(p.u), static_cast<float>(p.v),
                             static_cast<float>(p.d));
  out.sides = (outline.per_side[0] >= kMinSidePoints) + (outline.per_side[1] >= kMinSidePoints);
  if (pts.size() < 6 || out.sides == 0) return out;
  if (out.sides == 1 && lend_strip_disparity(outline, rows, strips, o, pts)) out.sides = 2;

  // 3. Robust plane fit; with one side only, a vertical line of points cannot tell the
  // slope along u, so the plane is taken fronto-parallel along u.
  const bool fit_a = out.sides == 2;
  const PlaneFit edge_fit = fit_plane(pts, fit_a, d0);
  out.plane = edge_fit.plane;
  out.edge_points = edge_fit.inliers;
  out.rms = edge_fit.rms;
  const double dc = out.plane.at(box.x + 0.5 * box.width, box.y + 0.5 * box.height);
  out.ok = edge_fit.inliers >= 6 && dc >= o.min_disparity && dc <= o.max_disparity;
  if (!out.ok || !o.surroundings) return out;

  // 4. The surroundings, for a face flush with its wall.
  const SurroundingsPlane surround =
      surroundings_plane(left_grey, right_grey, box, pts, out.plane, dc, fit_a,
                         outline.per_side[0] >= kMinSidePoints, o);
  out.surround_points = surround.points;
  out.surround_ok = surround.ok;
  if (surround.ok) out.surround_plane = surround.plane;
  return out;
}

}  // namespace comap::master::landmarks
