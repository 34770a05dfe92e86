#include "landmarks/landmark_knowledge.h"

#include <cmath>

namespace comap::master::landmarks {

const char* to_string(Shape shape) { return shape == Shape::rectangle ? "rectangle" : "cylinder"; }

double hue_difference(double a, double b) {
  double d = std::abs(a - b);
  while (d > 360.0) d -= 360.0;
  return d > 180.0 ? 360.0 - d : d;
}

bool ColourPrototype::matches(const cv::Vec3f& c) const {
  if (c[1] < s_min || c[1] > s_max || c[2] < v_min || c[2] > v_max) return false;
  if (achromatic) return true;
  return hue_difference(c[0], hsv[0]) <= hue_tolerance;
}

const ColourPrototype* ClassModel::colour_match(const cv::Vec3f& c) const {
  static const ColourPrototype kAny = [] {
    ColourPrototype p;
    p.achromatic = true;  // no hue test; saturation and value over their whole ranges
    return p;
  }();
  if (any_colour) return &kAny;
  const ColourPrototype* best = nullptr;
  double best_d = 0;
  for (const auto& p : colours) {
    if (!p.matches(c)) continue;
    const double d = p.achromatic ? std::abs(c[2] - p.hsv[2]) : hue_difference(c[0], p.hsv[0]);
    if (!best || d < best_d) {
      best = &p;
      best_d = d;
    }
  }
  return best;
}

const ClassModel* LandmarkKnowledge::find(const std::string& name) const {
  for (const auto& c : classes)
    if (c.name == name) return &c;
  return nullptr;
}

}  // namespace comap::master::landmarks
