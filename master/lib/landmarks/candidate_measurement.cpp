#include "landmarks/candidate_measurement.h"

#include <algorithm>

#include "landmarks/mask_quad.h"
#include "landmarks/side_occlusion.h"

namespace comap::master::landmarks {

void mark_clipped_sides(const cv::Rect& box, const cv::Size& image, int edge, Candidate& c) {
  c.clipped_left = box.x < edge;
  c.clipped_top = box.y < edge;
  c.clipped_right = box.br().x > image.width - edge;
  c.clipped_bottom = box.br().y > image.height - edge;
}

Candidate measure_candidate(const Region& r, const Segmentation& seg, const FrameView& frame,
                            const RegionStereoOptions& stereo,
                            const LandmarkExtractorOptions& options) {
  const cv::Mat mask = region_mask(seg, r.label, r.box);
  Candidate c;
  c.region = r.label;
  c.box = r.box;
  c.mean_hsv = r.mean_hsv;
  c.fill = r.fill;
  mark_clipped_sides(r.box, frame.pre.grey.size(), 2 * seg.scale, c);
  c.stereo = match_region(frame.pre.grey, frame.pre.dx, frame.right_grey, r.box, mask, stereo);
  if (!c.stereo.ok) return c;
  c.quad_px = mask_quad(mask, r.box.tl(), &c.outline_off);
  measure(frame.camera, frame.T_world_left, c);
  if (!frame.disparity.empty()) {
    const std::array<bool, 4> occluded = occluded_sides(frame.disparity, r.box, c.stereo.plane,
                                                        frame.camera, frame.T_world_left, options);
    c.occluded_left = occluded[0];
    c.occluded_right = occluded[1];
    c.occluded_top = occluded[2];
    c.occluded_bottom = occluded[3];
  }
  return c;
}

RegionStereoOptions region_stereo_options(const RegionStereoOptions& options, double gain) {
  RegionStereoOptions o = options;
  o.min_edge_gradient = std::max(options.min_edge_gradient / gain, 0.4 * options.min_edge_gradient);
  return o;
}

}  // namespace comap::master::landmarks
