#include "landmarks/landmark_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace comap::master::landmarks {

LandmarkMap::Update LandmarkMap::add(const LandmarkObservation& o) {
  if (o.landmark_class.empty()) throw std::invalid_argument("landmark observation without class");
  if (!o.centre.allFinite() || !o.size.allFinite() || !(o.weight > 0))
    throw std::invalid_argument("landmark observation with non-finite values or weight <= 0");
  map::LandmarkPatch* best = nullptr;
  double best_d = 0.0;
  for (map::LandmarkPatch& p : patches_) {
    if (p.landmark_class != o.landmark_class) continue;
    const double gate =
        std::max(options_.min_gate,
                 options_.gate_size_fraction * std::max(p.size.maxCoeff(), o.size.maxCoeff()));
    const double d = (p.position - o.centre).norm();
    if (d <= gate && (!best || d < best_d)) {
      best = &p;
      best_d = d;
    }
  }
  if (!best) {
    map::LandmarkPatch p;
    p.id = next_id_++;
    p.landmark_class = o.landmark_class;
    p.position = o.centre;
    p.normal = o.normal.normalized();
    p.corners = o.corners;
    p.size = o.size;
    p.colour_rgb = o.colour_rgb;
    p.visibility = o.visibility;
    p.observations = 1;
    p.weight = o.weight;
    p.first_seen_ns = p.last_seen_ns = o.stamp_ns;
    patches_.push_back(p);
    return {p.id, true};
  }
  map::LandmarkPatch& p = *best;
  const double a = o.weight / (p.weight + o.weight);  // share of the new observation
  p.position += a * (o.centre - p.position);
  for (int i = 0; i < 4; ++i) p.corners[i] += a * (o.corners[i] - p.corners[i]);
  p.size += a * (o.size - p.size);
  Eigen::Vector3d n = o.normal.normalized();
  if (n.dot(p.normal) < 0) n = -n;
  p.normal = (p.normal + a * (n - p.normal)).normalized();
  for (int c = 0; c < 3; ++c)
    p.colour_rgb[c] = static_cast<std::uint8_t>(std::lround(
        p.colour_rgb[c] + a * (static_cast<double>(o.colour_rgb[c]) - p.colour_rgb[c])));
  p.visibility = std::max(p.visibility, o.visibility);
  p.weight += o.weight;
  ++p.observations;
  p.first_seen_ns = std::min(p.first_seen_ns, o.stamp_ns);
  p.last_seen_ns = std::max(p.last_seen_ns, o.stamp_ns);
  return {p.id, false};
}

const map::LandmarkPatch* LandmarkMap::find(std::uint32_t id) const {
  for (const auto& p : patches_)
    if (p.id == id) return &p;
  return nullptr;
}

std::vector<map::LandmarkPatch> LandmarkMap::query(const std::string& landmark_class,
                                                   const std::optional<Eigen::Vector3d>& near,
                                                   double radius) const {
  std::vector<map::LandmarkPatch> out;
  for (const auto& p : patches_) {
    if (!landmark_class.empty() && p.landmark_class != landmark_class) continue;
    if (near && (p.position - *near).norm() > radius) continue;
    out.push_back(p);
  }
  if (near)
    std::stable_sort(
        out.begin(), out.end(), [&](const map::LandmarkPatch& a, const map::LandmarkPatch& b) {
          return (a.position - *near).squaredNorm() < (b.position - *near).squaredNorm();
        });
  return out;
}

namespace {
nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

nlohmann::json to_json(const map::LandmarkPatch& p) {
  nlohmann::json corners = nlohmann::json::array();
  for (const auto& c : p.corners) corners.push_back(vec(c));
  return {{"id", p.id},
          {"class", p.landmark_class},
          {"position", vec(p.position)},
          {"normal", vec(p.normal)},
          {"corners", corners},
          {"size", {p.size.x(), p.size.y()}},
          {"colour_rgb", {p.colour_rgb[0], p.colour_rgb[1], p.colour_rgb[2]}},
          {"visibility", p.visibility},
          {"observations", p.observations},
          {"first_seen_ns", p.first_seen_ns},
          {"last_seen_ns", p.last_seen_ns}};
}

nlohmann::json to_json(const std::vector<map::LandmarkPatch>& patches) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : patches) a.push_back(to_json(p));
  return a;
}

}  // namespace comap::master::landmarks
