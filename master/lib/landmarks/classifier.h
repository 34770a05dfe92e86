#pragma once
// Identification and classification of measured regions, and the learning phase that gives
// the classifier its prior knowledge.
//
// Geometric models: a door is a tall upright rectangle standing on the floor; a fire
// extinguisher a small upright cylinder (seen as a narrow rectangle). The learning phase
// (`learn_from_examples`) stores for every class its metric size range, the height of its
// bottom edge above the floor, how well it fills its box and its colour model (prototypes in
// HSV with tolerances), from labelled examples: sim frames with ground truth (the observed
// region colours, so night and day are both learned) or a YAML of measured objects.
// `classify` accepts a candidate for the class whose models it fits, and only when at least
// `min_visibility` of it is seen in both images.
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "landmarks/preprocess.h"
#include "landmarks/region_growing.h"
#include "landmarks/region_stereo.h"

namespace comap::master::landmarks {

enum class Shape { rectangle, cylinder };
const char* to_string(Shape shape);

struct ColourPrototype {
  cv::Vec3f hsv;  // H degrees 0..360, S, V 0..255
  bool achromatic = false;
  float hue_tolerance = 15.0f;  // degrees
  float s_min = 0, s_max = 255, v_min = 0, v_max = 255;
  int count = 0;
  bool matches(const cv::Vec3f& hsv) const;
};

struct ClassModel {
  std::string name;  // "door", "fire_extinguisher"
  Shape shape = Shape::rectangle;
  int examples = 0;
  Eigen::Vector2d size_mean = Eigen::Vector2d::Zero();  // width, height (m)
  Eigen::Vector2d size_min = Eigen::Vector2d::Zero();
  Eigen::Vector2d size_max = Eigen::Vector2d::Zero();
  double bottom_min = 0.0, bottom_max = 0.0;  // bottom edge above the floor (m)
  double min_fill = 0.8;                      // region area / box area
  // A handle at handle_height above the bottom, handle_inset from one vertical edge (a
  // door's lever): where it should show, the region has a hole.
  bool handle = false;
  double handle_height = 1.05, handle_inset = 0.12;
  std::vector<ColourPrototype> colours;
  const ColourPrototype* colour_match(const cv::Vec3f& hsv) const;
};

struct LandmarkKnowledge {
  std::vector<ClassModel> classes;
  double min_visibility = 0.75;  // share seen in both images for a feature to count
  const ClassModel* find(const std::string& name) const;
};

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
};

LandmarkKnowledge learn_from_examples(const std::vector<LabelledExample>& examples,
                                      const LearningOptions& options = {});

// The example a labelled box gives in one frame: the region that overlaps the box best
// (intersection over union >= min_iou) lends its observed colour and fill.
std::optional<LabelledExample> observe_example(const Segmentation& seg, const cv::Rect& box,
                                               const LabelledExample& label, double min_iou = 0.5);

// YAML of measured objects: `objects: [{class, shape, width, height, bottom, colour_rgb}]`
// with an optional `handle: [height, inset]`.
std::vector<LabelledExample> parse_measured_objects(const std::string& yaml_text,
                                                    const std::string& source_name);
std::vector<LabelledExample> load_measured_objects(const std::string& path);

// The knowledge file (strict keys: unknown or missing keys are errors naming file:line).
std::string knowledge_to_yaml(const LandmarkKnowledge& knowledge);
LandmarkKnowledge parse_knowledge(const std::string& yaml_text, const std::string& source_name);
LandmarkKnowledge load_knowledge(const std::string& path);
void save_knowledge(const LandmarkKnowledge& knowledge, const std::string& path);

// A region's 3D measurement under one shape model (left camera frame).
struct Measurement {
  std::array<Eigen::Vector3d, 4> corners_camera{};  // TL, TR, BR, BL
  Eigen::Vector3d centre_camera = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_camera = -Eigen::Vector3d::UnitZ();  // towards the camera
  Eigen::Vector2d size = Eigen::Vector2d::Zero();             // width, height (m)
  double bottom_height = 0.0, top_height = 0.0;               // world z of the bottom and top edges
  double view_angle = 0.0;      // radians between the normal and the line of sight
  double normal_world_z = 0.0;  // vertical component of the normal (0: an upright face)
};

// A region measured in 3D, ready for classification: `planar` takes the region for a flat
// face on its disparity plane (a door), `upright` for the silhouette of an upright body in
// the vertical plane square to the line of sight through its centre (a cylinder).
struct Candidate {
  int region = -1;
  cv::Rect box;
  cv::Vec3f mean_hsv;
  float fill = 0.0f;
  bool clipped_left = false, clipped_right = false, clipped_top = false, clipped_bottom = false;
  // A nearer surface borders the region on that side (dense stereo): the region's outline
  // there is the occluder's, not the landmark's.
  bool occluded_left = false, occluded_right = false, occluded_top = false, occluded_bottom = false;
  bool bottom_unseen() const { return clipped_bottom || occluded_bottom; }
  bool top_unseen() const { return clipped_top || occluded_top; }
  RegionStereo stereo;
  // The plane a flat face lies on: its surroundings' when they agree, else its outline's.
  const DisparityPlane& face_plane() const {
    return stereo.surround_ok ? stereo.surround_plane : stereo.plane;
  }
  std::array<cv::Point2f, 4> quad_px{};  // TL, TR, BR, BL
  std::array<double, 4> outline_off{};   // left, right, top, bottom: share off the side's line
  Measurement planar, upright;
  const Measurement& measurement(Shape shape) const {
    return shape == Shape::rectangle ? planar : upright;
  }
};

// Fills both measurements from the candidate's quad_px and stereo plane.
void measure(const camera::StereoCamera& camera, const Eigen::Isometry3d& T_world_left,
             Candidate& c);

struct ClassifierOptions {
  double max_view_angle = 1.40;  // 80 deg
  double max_plane_rms = 0.6;    // pixels
  double min_match_score = 0.6;
  double max_outline_off = 0.35;  // a rectangle's seen sides are straight
  double max_tilt = 0.35;         // radians between a rectangle's face and the vertical
};

struct Classification {
  std::string landmark_class;  // empty: rejected
  double score = 0.0;
  double visibility_left = 0.0, visibility_right = 0.0;
  std::string reason;  // why rejected (or "ok")
};

// Image-level test before any stereo: could the region be any class (colour, fill, size)?
bool plausible_region(const Region& region, const LandmarkKnowledge& knowledge);

Classification classify(const Candidate& candidate, const LandmarkKnowledge& knowledge,
                        const ClassifierOptions& options = {});

}  // namespace comap::master::landmarks
