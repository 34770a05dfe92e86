#pragma once
// The learning phase that gives the classifier its prior knowledge (landmark_knowledge.h),
// from labelled examples: sim frames with ground truth (the observed region colours, so
// night and day are both learned) or a YAML of measured objects
// (landmark_knowledge_io.h). Per class:
//  - size: the mean, and the range seen widened by size_margin;
//  - bottom height: the range seen widened by bottom_margin (any height when none is known);
//  - fill: a low quantile of the fills seen less fill_margin, within [0.5, 0.9];
//  - handle: when at least 4 examples in 5 have one, at their mean position, and 4 in 5 of
//    those sit within 5 cm (height) and 8 cm (inset) of it: one place to look for it;
//  - colours: achromatic examples share one prototype, chromatic ones cluster by hue and
//    saturation; each prototype's tolerances cover its members, with margins, and any value
//    down to value_floor times the darkest seen (lighting varies). A class whose colours fall
//    into more than max_colour_prototypes clusters is not told by its colour: it takes any
//    (ClassModel::any_colour).
#include <Eigen/Core>
#include <limits>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "landmarks/landmark_knowledge.h"
#include "landmarks/region_growing.h"

namespace comap::master::landmarks {

// One labelled example. Size and bottom come from the truth or a tape measure; colour and
// fill are observed in an image when available (NaN / nullopt otherwise).
struct LabelledExample {
  std::string landmark_class;
  Shape shape = Shape::rectangle;
  Eigen::Vector2d size = Eigen::Vector2d::Zero();
  double bottom_height = std::numeric_limits<double>::quiet_NaN();
  std::optional<cv::Vec3f> observed_hsv;
  double fill = std::numeric_limits<double>::quiet_NaN();
  // Handle (lever) position when the object has one: height above its bottom, inset from
  // its latch edge (metres).
  std::optional<Eigen::Vector2d> handle;
};

struct LearningOptions {
  double size_margin = 0.08;      // relative margin around the sizes seen
  double bottom_margin = 0.08;    // metres around the bottom heights seen
  double fill_margin = 0.1;       // below that fill quantile (bounded to [0.5, 0.9])
  double fill_quantile = 0.03;    // of the fills seen
  double default_min_fill = 0.8;  // when no example has an observed fill
  float hue_cluster_deg = 22.0f;  // examples closer in hue (and saturation) share a prototype
  float saturation_cluster = 50.0f;
  float min_hue_tolerance = 10.0f;  // degrees
  float saturation_margin = 30.0f;
  float value_floor = 0.35f;  // v_min = this times the darkest seen (lighting varies); v_max 255
  float achromatic_saturation = 45.0f;
  int max_colour_prototypes = 6;  // more clusters than this: any colour (0: no limit)
};

// One model per class, classes in name order. Throws std::invalid_argument for an example
// without class or size.
LandmarkKnowledge learn_from_examples(const std::vector<LabelledExample>& examples,
                                      const LearningOptions& options = {});

// The colour prototypes of one class's observed colours (examples without one are skipped).
std::vector<ColourPrototype> learn_colours(const std::vector<const LabelledExample*>& examples,
                                           const LearningOptions& options);

// The example a labelled box gives in one frame: the region that overlaps the box best
// (intersection over union >= min_iou) lends its observed colour and fill.
std::optional<LabelledExample> observe_example(const Segmentation& seg, const cv::Rect& box,
                                               const LabelledExample& label, double min_iou = 0.5);

}  // namespace comap::master::landmarks
