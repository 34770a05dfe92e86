#include "landmarks/detected_landmark.h"

#include <algorithm>

namespace comap::master::landmarks {

LandmarkObservation DetectedLandmark::observation(std::int64_t stamp_ns) const {
  LandmarkObservation o;
  o.landmark_class = landmark_class;
  o.centre = centre_world;
  o.normal = normal_world;
  o.corners = corners_world;
  o.size = size;
  o.colour_rgb = colour_rgb;
  o.visibility = std::min(visibility_left, visibility_right);
  o.weight = 1.0 / std::max(1.0, distance * distance);
  o.stamp_ns = stamp_ns;
  return o;
}

}  // namespace comap::master::landmarks
