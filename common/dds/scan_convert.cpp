#include "dds/scan_convert.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "dds/bounded_string.h"
#include "dds/cdr.h"

namespace comap::dds {

namespace {

template <typename Seq, typename T>
void point_to(Seq& seq, std::vector<T>& storage) {
  seq._maximum = seq._length = static_cast<std::uint32_t>(storage.size());
  seq._buffer = storage.empty() ? nullptr : storage.data();
  seq._release = false;
}

template <typename Seq>
auto copy_out(const Seq& seq) {
  using T = std::remove_pointer_t<decltype(seq._buffer)>;
  return std::vector<std::remove_const_t<T>>(seq._buffer, seq._buffer + seq._length);
}

}  // namespace

comap_msg_Pose to_wire(const Eigen::Isometry3d& T) {
  comap_msg_Pose pose{};
  const Eigen::Vector3d t = T.translation();
  // A non-rigid linear part is passed through unnormalized so the receiver can reject it.
  const Eigen::Quaterniond q(T.linear());
  for (int i = 0; i < 3; ++i) pose.translation[i] = t[i];
  pose.rotation_xyzw[0] = q.x();
  pose.rotation_xyzw[1] = q.y();
  pose.rotation_xyzw[2] = q.z();
  pose.rotation_xyzw[3] = q.w();
  return pose;
}

Eigen::Isometry3d from_wire(const comap_msg_Pose& pose) {
  // The homogeneous quaternion-to-matrix formula, which equals |q|^2 times a rotation: a
  // corrupt (non-unit) quaternion stays visibly non-rigid for validation to reject, instead
  // of being silently "repaired" by normalizing it.
  const double x = pose.rotation_xyzw[0], y = pose.rotation_xyzw[1], z = pose.rotation_xyzw[2],
               w = pose.rotation_xyzw[3];
  Eigen::Matrix3d R;
  R << w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x),   //
      2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(pose.translation[0], pose.translation[1], pose.translation[2]);
  return T;
}

std::uint16_t range_to_mm(float metres) {
  if (!(metres > 0.0f) || !std::isfinite(metres)) return 0;
  const float mm = std::round(metres * 1000.0f);
  return mm > 65535.0f ? 0 : static_cast<std::uint16_t>(mm);
}

WireScan::WireScan(const scan::ScanRecord& record)
    : beam_angles_(record.image.beam_angles), row_angles_(record.image.row_angles) {
  copy_bounded(msg_.robot_id, record.robot_id);
  msg_.seq = record.seq;
  msg_.stamp = to_nanoseconds(record.stamp);
  msg_.T_world_robot = to_wire(record.T_world_robot);
  msg_.T_robot_sensor = to_wire(record.T_robot_sensor);
  for (int i = 0; i < 36; ++i) msg_.pose_covariance[i] = record.pose_covariance(i / 6, i % 6);
  msg_.image.rows = static_cast<std::uint16_t>(std::clamp(record.image.rows, 0, 65535));
  msg_.image.cols = static_cast<std::uint16_t>(std::clamp(record.image.cols, 0, 65535));
  ranges_mm_.resize(record.image.ranges.size());
  std::transform(record.image.ranges.begin(), record.image.ranges.end(), ranges_mm_.begin(),
                 range_to_mm);
  intensities_ = record.image.intensities;
  colours_rgb_ = record.image.colours_rgb;
  colour_seen_ = record.image.colour_seen;
  features_.reserve(record.features.size());
  for (const auto& f : record.features) {
    comap_msg_Feature w{};
    copy_bounded(w.feature_class, f.feature_class);
    for (int i = 0; i < 3; ++i) {
      w.centre[i] = f.centre[i];
      w.normal[i] = f.normal[i];
    }
    for (int c = 0; c < 4; ++c)
      for (int i = 0; i < 3; ++i) w.corners[3 * c + i] = f.corners[c][i];
    w.size[0] = f.size[0];
    w.size[1] = f.size[1];
    w.confidence = f.confidence;
    features_.push_back(w);
  }
  point_to(msg_.image.beam_angles, beam_angles_);
  point_to(msg_.image.row_angles, row_angles_);
  point_to(msg_.image.ranges_mm, ranges_mm_);
  point_to(msg_.image.intensities, intensities_);
  point_to(msg_.image.colours_rgb, colours_rgb_);
  point_to(msg_.image.colour_seen, colour_seen_);
  point_to(msg_.features, features_);
  if (record.mesh_recipe) {
    msg_.mesh.edge_factor = record.mesh_recipe->edge_factor;
    msg_.mesh.range_noise = record.mesh_recipe->range_noise;
    msg_.mesh.noise_factor = record.mesh_recipe->noise_factor;
    msg_.mesh.close_half_turn = record.mesh_recipe->close_half_turn;
  }
}

scan::ScanRecord from_wire(const comap_msg_Scan& msg) {
  scan::ScanRecord record;
  record.robot_id.assign(msg.robot_id, strnlen(msg.robot_id, sizeof msg.robot_id));
  record.seq = msg.seq;
  record.stamp = from_nanoseconds(msg.stamp);
  record.T_world_robot = from_wire(msg.T_world_robot);
  record.T_robot_sensor = from_wire(msg.T_robot_sensor);
  for (int i = 0; i < 36; ++i) record.pose_covariance(i / 6, i % 6) = msg.pose_covariance[i];
  auto& image = record.image;
  image.rows = msg.image.rows;
  image.cols = msg.image.cols;
  image.beam_angles = copy_out(msg.image.beam_angles);
  image.row_angles = copy_out(msg.image.row_angles);
  image.ranges.resize(msg.image.ranges_mm._length);
  for (std::uint32_t i = 0; i < msg.image.ranges_mm._length; ++i)
    image.ranges[i] = msg.image.ranges_mm._buffer[i] * 0.001f;
  image.intensities = copy_out(msg.image.intensities);
  image.colours_rgb = copy_out(msg.image.colours_rgb);
  image.colour_seen = copy_out(msg.image.colour_seen);
  record.features.reserve(msg.features._length);
  for (std::uint32_t k = 0; k < msg.features._length; ++k) {
    const comap_msg_Feature& w = msg.features._buffer[k];
    scan::Feature f;
    f.feature_class.assign(w.feature_class, strnlen(w.feature_class, sizeof w.feature_class));
    f.centre = Eigen::Vector3d(w.centre[0], w.centre[1], w.centre[2]);
    f.normal = Eigen::Vector3d(w.normal[0], w.normal[1], w.normal[2]);
    for (int c = 0; c < 4; ++c)
      f.corners[c] = Eigen::Vector3d(w.corners[3 * c], w.corners[3 * c + 1], w.corners[3 * c + 2]);
    f.size = Eigen::Vector2d(w.size[0], w.size[1]);
    f.confidence = w.confidence;
    record.features.push_back(f);
  }
  // All zero is "no mesh". Anything else is a recipe, for validation to accept or reject: a
  // NaN or negative edge factor must not pass as "no mesh", nor a NaN beside a zero one.
  if (msg.mesh.edge_factor != 0 || msg.mesh.range_noise != 0 || msg.mesh.noise_factor != 0) {
    range::TriangulationOptions recipe;
    recipe.edge_factor = msg.mesh.edge_factor;
    recipe.range_noise = msg.mesh.range_noise;
    recipe.noise_factor = msg.mesh.noise_factor;
    recipe.close_half_turn = msg.mesh.close_half_turn;
    record.mesh_recipe = recipe;
  }
  return record;
}

scan::ScanRecord scan_from_cdr(const std::vector<std::uint8_t>& bytes) {
  return from_wire(*decode_cdr_as<comap_msg_Scan>(bytes, &comap_msg_Scan_desc));
}

}  // namespace comap::dds
