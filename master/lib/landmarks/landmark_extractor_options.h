#pragma once
// The options of every step of the landmark extractor (landmark_extractor.h).
#include "landmarks/classifier.h"
#include "landmarks/dense_stereo.h"
#include "landmarks/floor_from_stereo.h"
#include "landmarks/preprocess.h"
#include "landmarks/region_growing.h"
#include "landmarks/region_stereo.h"
#include "landmarks/sojka_corners.h"

namespace comap::master::landmarks {

struct LandmarkExtractorOptions {
  PreprocessOptions preprocess;
  RegionGrowingOptions regions;
  RegionStereoOptions stereo;
  bool dense_stereo = true;  // SGBM disparity for the whole frame (context and occlusion)
  DenseStereoOptions dense;
  ClassifierOptions classifier;
  CornerMethod corner_method = CornerMethod::sojka;
  CornerOptions corners;
  double corner_gate_px = 5.0;         // a detected corner replaces the region's corner within
  double corner_gate_fraction = 0.08;  // max(gate_px, fraction * smaller box side)
  // A door that stands against the surroundings by more than this (metres) in the dense
  // disparity is a cabinet or other free-standing box, not a door set in a wall.
  double max_door_protrusion = 0.2;
  // A cylinder (extinguisher) whose wall lies less than this (metres) behind its face on both
  // sides is flush with the wall: a sign or poster of its colour, not an object mounted on it.
  double min_cylinder_standoff = 0.05;
  // ... said only where that standoff makes at least this much disparity (pixels).
  double standoff_resolution_px = 0.4;
  // The dense disparity inside an accepted face may differ from its plane by at most
  // max(depth_agreement_px, depth_agreement_relative * plane) (depth_agreement.h).
  double depth_agreement_px = 1.5;
  double depth_agreement_relative = 0.2;
  // A surface nearer than the region's plane by this much (metres) beside a side occludes it.
  double occluder_margin = 0.3;
  // Dense stereo's disparity noise (pixels): an occluder must be nearer by more than it, and
  // a surface below a face that is within it of the floor (within floor_tolerance of z = 0,
  // metres) is taken for the floor.
  double dense_disparity_noise = 1.0;
  double floor_tolerance = 0.1;
  // Gravity and floor height from the dense disparity (floor_from_stereo.h) instead of the
  // frame's pose, when the floor is seen; the classifier's pose uncertainty is then the fit's
  // (at most the one it was given). Off by default until it passes every extractor case (a
  // door cut by the image border, a far door above a dim floor); eval-landmarks turns it on
  // (--no-floor-fit turns it off there).
  bool floor_from_stereo = false;
  FloorFitOptions floor;
  double fitted_pitch_error_deg = 0.5;
  double fitted_height_error = 0.03;
};

}  // namespace comap::master::landmarks
