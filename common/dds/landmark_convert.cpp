#include "dds/landmark_convert.h"

#include "dds/bounded_string.h"

namespace comap::dds {

comap_msg_Landmark to_wire(const map::LandmarkPatch& p) {
  comap_msg_Landmark msg{};
  msg.landmark_id = p.id;
  copy_bounded(msg.landmark_class, p.landmark_class);
  msg.stamp = p.last_seen_ns;
  for (int i = 0; i < 3; ++i) {
    msg.centre[i] = p.position[i];
    msg.normal[i] = p.normal[i];
    msg.colour_rgb[i] = p.colour_rgb[i];
  }
  for (int c = 0; c < 4; ++c)
    for (int i = 0; i < 3; ++i) msg.corners[3 * c + i] = p.corners[c][i];
  msg.size[0] = p.size.x();
  msg.size[1] = p.size.y();
  msg.visibility = static_cast<float>(p.visibility);
  msg.observations = p.observations;
  return msg;
}

map::LandmarkPatch from_wire(const comap_msg_Landmark& msg) {
  map::LandmarkPatch p;
  p.id = msg.landmark_id;
  p.landmark_class.assign(msg.landmark_class,
                          strnlen(msg.landmark_class, sizeof msg.landmark_class));
  p.last_seen_ns = msg.stamp;
  for (int i = 0; i < 3; ++i) {
    p.position[i] = msg.centre[i];
    p.normal[i] = msg.normal[i];
    p.colour_rgb[i] = msg.colour_rgb[i];
  }
  for (int c = 0; c < 4; ++c)
    for (int i = 0; i < 3; ++i) p.corners[c][i] = msg.corners[3 * c + i];
  p.size = Eigen::Vector2d(msg.size[0], msg.size[1]);
  p.visibility = msg.visibility;
  p.observations = msg.observations;
  return p;
}

}  // namespace comap::dds
