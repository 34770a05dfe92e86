#pragma once
// The classifier's prior knowledge: per landmark class its geometric model (a door is a tall
// upright rectangle standing on the floor, a fire extinguisher a small upright cylinder seen
// as a narrow rectangle), its metric size range, the height of its bottom edge above the
// floor, how well it fills its box, its handle when it has one, and its colour model
// (prototypes in HSV with tolerances). Learned by landmark_learning.h, stored by
// landmark_knowledge_io.h, used by classifier.h.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace comap::master::landmarks {

enum class Shape { rectangle, cylinder };
const char* to_string(Shape shape);

// Angular distance of two hues in degrees, 0..180.
double hue_difference(double a, double b);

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
  // The class is not told by its paint (doors come in any): every colour matches, and what
  // colour still says is the homogeneity of the region (region growing keeps regions of one
  // colour). Learned when the examples' colours fall into more clusters than the learning's
  // max_colour_prototypes; written `colours: any`.
  bool any_colour = false;
  // The matching prototype closest in hue (in value for achromatic ones), or null; with
  // any_colour, a prototype that matches every colour.
  const ColourPrototype* colour_match(const cv::Vec3f& hsv) const;
};

struct LandmarkKnowledge {
  std::vector<ClassModel> classes;
  double min_visibility = 0.75;  // share seen in both images for a feature to count
  const ClassModel* find(const std::string& name) const;
};

}  // namespace comap::master::landmarks
