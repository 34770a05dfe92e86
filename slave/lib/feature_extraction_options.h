#pragma once
// The parameters of the feature extraction (feature_extraction.h), each with the step that
// uses it: the region growing (range_region_growing.h), the region measurement
// (region_measurement.h) and the model fit (model_fit.h).
#include "range/beam_grid.h"

namespace comap::slave {

struct FeatureExtractionOptions {
  float chroma_tolerance = 0.05f;           // region growing: to the region's mean chromaticity
  float brightness_step_tolerance = 0.15f;  // region growing: |ln| brightness ratio to the
                                            // local brightness along the growth path
  float brightness_tolerance = 0.8f;        // ... and to the region's mean
  float intensity_tolerance = 0.20f;  // ... where the camera did not see: |ln| intensity ratio
  float edge_factor = 3.0f;           // range continuity, as in the triangulation (growing,
  float edge_noise = 0.02f;           // metres; measurement's occluder test)
  double plane_tolerance = 0.06;      // region growing: distance to the region's plane, m
  int min_pixels = 20;                // region growing: smaller regions are dropped
  double max_tilt_deg = 15.0;        // model fit, upright models: plane normal within this of level
  double max_view_angle_deg = 70.0;  // model fit: plane normal vs viewing direction
  double min_fill = 0.75;            // model fit: share of its rectangle a region must cover
  double flush_tolerance = 0.10;     // measurement, flush models: surface around within this
                                     // of the plane
  double min_flush_share = 0.5;      // model fit: ... for this share of the returns beyond
                                     // each side

  // The surface-continuity test of neighbouring returns (range/beam_grid.h).
  range::EdgeContinuity continuity() const { return {edge_factor, edge_noise}; }
};

}  // namespace comap::slave
