#include "landmark_map_eval.h"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>

namespace comap::sim {

namespace {

struct Truth {
  std::string name, cls;
  std::vector<Eigen::Vector3d> centres;
};

std::vector<Truth> truths_of(const World& world) {
  std::vector<Truth> truths;
  const auto& spec = world.spec();
  for (const auto& d : spec.doors) {
    const Eigen::Vector3d front = d.face_centre(spec.floor.height);
    const Eigen::Vector3d back = front - Eigen::Vector3d(d.normal.x(), d.normal.y(), 0) *
                                             (d.wall_thickness + 2 * Door::kLeafProud);
    truths.push_back({d.name, "door", {front, back}});
  }
  for (const auto& e : spec.extinguishers)
    truths.push_back({e.name, "fire_extinguisher", {e.base + Eigen::Vector3d(0, 0, e.height / 2)}});
  return truths;
}

nlohmann::json& class_entry(nlohmann::json& per_class, const std::string& cls) {
  auto& c = per_class[cls];
  if (c.is_null())
    c = {{"truth", 0}, {"found", 0}, {"false_positives", 0}, {"missed", nlohmann::json::array()}};
  return c;
}

double distance_to(const nlohmann::json& landmark, const Truth& t) {
  const auto& p = landmark.at("position");
  const Eigen::Vector3d position(p.at(0).get<double>(), p.at(1).get<double>(),
                                 p.at(2).get<double>());
  double d = std::numeric_limits<double>::infinity();
  for (const auto& c : t.centres) d = std::min(d, (position - c).norm());
  return d;
}

}  // namespace

nlohmann::json score_landmark_map(const nlohmann::json& found, const World& world, double gate) {
  if (!found.is_array()) throw std::invalid_argument("a landmark map is a JSON array");
  std::vector<bool> used(found.size(), false);
  nlohmann::json per_class = nlohmann::json::object();
  nlohmann::json matches = nlohmann::json::array();
  std::map<std::string, std::vector<double>> errors;
  for (const Truth& t : truths_of(world)) {
    auto& c = class_entry(per_class, t.cls);
    c["truth"] = c.value("truth", 0) + 1;
    int best = -1;
    double best_d = gate;
    for (std::size_t i = 0; i < found.size(); ++i) {
      if (used[i] || found[i].value("class", "") != t.cls) continue;
      const double d = distance_to(found[i], t);
      if (d < best_d) best_d = d, best = static_cast<int>(i);
    }
    if (best < 0) {
      c["missed"].push_back(t.name);
      continue;
    }
    used[best] = true;
    errors[t.cls].push_back(best_d);
    matches.push_back({{"truth", t.name},
                       {"class", t.cls},
                       {"landmark_id", found[best]["id"]},
                       {"centre_error", best_d},
                       {"observations", found[best]["observations"]}});
  }
  for (std::size_t i = 0; i < found.size(); ++i) {
    auto& c = class_entry(per_class, found[i].value("class", ""));
    c["found"] = c.value("found", 0) + 1;
    if (!used[i]) c["false_positives"] = c.value("false_positives", 0) + 1;
  }
  for (auto& [cls, e] : errors) {
    std::sort(e.begin(), e.end());
    per_class[cls]["matched"] = e.size();
    per_class[cls]["centre_error_median"] = e[e.size() / 2];
    per_class[cls]["centre_error_max"] = e.back();
  }
  return {{"gate", gate}, {"per_class", per_class}, {"matches", matches}};
}

}  // namespace comap::sim
