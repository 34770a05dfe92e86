#pragma once
// The extractor's per-region measurement: a plausible region becomes a candidate
// (candidate.h) for the classifier. Its sides within two region-scale pixels of the image
// border are clipped; its stereo (region_stereo.h) gives the disparity plane; its mask's
// quadrilateral (mask_quad.h) is measured in 3D under both shape models; with a dense
// disparity, sides hidden by a nearer surface are marked occluded (side_occlusion.h).
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/stereo_camera.h"
#include "landmarks/candidate.h"
#include "landmarks/landmark_extractor_options.h"
#include "landmarks/preprocess.h"
#include "landmarks/region_growing.h"
#include "landmarks/region_stereo.h"

namespace comap::master::landmarks {

// What the per-region steps see of one stereo frame.
struct FrameView {
  const Preprocessed& pre;    // of the left image
  const cv::Mat& right_grey;  // CV_8U
  const cv::Mat& disparity;   // dense, CV_32F; empty when disabled
  const camera::StereoCamera& camera;
  const Eigen::Isometry3d& T_world_left;
};

// The sides of `box` cut by the border of an image of `image` size, `edge` pixels wide.
void mark_clipped_sides(const cv::Rect& box, const cv::Size& image, int edge, Candidate& c);

// The candidate of one region; when its stereo fails (`stereo.ok` false) nothing after the
// stereo is measured. `stereo` are the frame's stereo options (region_stereo_options).
Candidate measure_candidate(const Region& region, const Segmentation& seg, const FrameView& frame,
                            const RegionStereoOptions& stereo,
                            const LandmarkExtractorOptions& options);

// The stereo options of a frame: a dark frame's weaker outlines are still outlines, so the
// minimum edge gradient goes down with the exposure gain (to at least 0.4 of it).
RegionStereoOptions region_stereo_options(const RegionStereoOptions& options, double gain);

}  // namespace comap::master::landmarks
