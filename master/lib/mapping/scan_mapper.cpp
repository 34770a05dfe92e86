#include "mapping/scan_mapper.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pose_graph/tangent_convention.h"
#include "registration/point_to_plane_icp.h"

namespace comap::master {

ScanMapper::ScanMapper(const ScanMapperOptions& options)
    : options_(options), graph_(options.graph) {
  if (options.neighbours < 0) throw std::invalid_argument("scan mapper: neighbours < 0");
  if (!(options.overlap_radius > 0) || !(options.overlap_distance > 0) ||
      options.overlap_stride < 1 || !(options.min_overlap >= 0 && options.min_overlap <= 1))
    throw std::invalid_argument(
        "scan mapper: overlap_radius, overlap_distance, overlap_stride "
        "or min_overlap out of range");
  if (!(options.move_translation > 0) || !(options.move_rotation > 0))
    throw std::invalid_argument("scan mapper: move_translation and move_rotation must be > 0");
  registration::validate(options.target);
  registration::validate(options.registration);
}

std::vector<PoseGraph::Node> ScanMapper::overlapping_scans(const map::ScanPoints& scan,
                                                           PoseGraph::Node node) const {
  const Eigen::Isometry3d T_world_new = graph_.pose(node);
  std::vector<std::pair<double, PoseGraph::Node>> by_overlap;
  for (PoseGraph::Node n = 0; n < node; ++n) {
    if (targets_[n].empty()) continue;
    const Eigen::Isometry3d T_world_n = graph_.pose(n);
    if ((T_world_n.translation() - T_world_new.translation()).norm() > options_.overlap_radius)
      continue;
    const Eigen::Isometry3f T_n_new = (T_world_n.inverse() * T_world_new).cast<float>();
    int tried = 0, near = 0;
    float d2 = 0;
    for (std::size_t i = 0; i < scan.points.size();
         i += static_cast<std::size_t>(options_.overlap_stride)) {
      ++tried;
      if (targets_[n].nearest(T_n_new * scan.points[i],
                              static_cast<float>(options_.overlap_distance), &d2) >= 0)
        ++near;
    }
    const double overlap = tried > 0 ? static_cast<double>(near) / tried : 0.0;
    if (overlap >= options_.min_overlap) by_overlap.emplace_back(-overlap, n);
  }
  const std::size_t k = std::min<std::size_t>(options_.neighbours, by_overlap.size());
  std::partial_sort(by_overlap.begin(), by_overlap.begin() + k, by_overlap.end());
  std::vector<PoseGraph::Node> out;
  for (std::size_t i = 0; i < k; ++i) out.push_back(by_overlap[i].second);
  return out;
}

std::vector<ScanMove> ScanMapper::moved_scans() {
  std::vector<ScanMove> moved;
  for (PoseGraph::Node n = 0; n < fused_.size(); ++n) {
    const Eigen::Isometry3d now = graph_.pose(n);
    const Eigen::Isometry3d change = fused_[n].inverse() * now;
    if (change.translation().norm() <= options_.move_translation &&
        Eigen::AngleAxisd(change.rotation()).angle() <= options_.move_rotation)
      continue;
    moved.push_back({n, fused_[n], now});
    fused_[n] = now;
  }
  return moved;
}

PoseGraph::Node ScanMapper::restore(const std::string& robot_id, std::uint32_t seq,
                                    const map::ScanPoints& scan,
                                    const Eigen::Isometry3d& T_world_sensor_estimate,
                                    const geometry::Matrix6d& covariance,
                                    const Eigen::Isometry3d& T_world_sensor_fused) {
  auto target = registration::RegistrationTarget::build(scan.points, options_.target);
  const PoseGraph::Node node = graph_.add_scan(robot_id, seq, T_world_sensor_estimate, covariance);
  graph_.set_pose(node, T_world_sensor_fused);
  graph_.hold(node);
  targets_.push_back(std::move(target));
  fused_.push_back(T_world_sensor_fused);
  return node;
}

void apply_to_map(const MappedScan& mapped, const map::ScanPoints& scan,
                  const std::vector<map::ScanPoints>& moved_points, map::VoxelMap& map) {
  if (moved_points.size() != mapped.moved.size())
    throw std::invalid_argument("apply_to_map: one point set per moved scan is needed");
  map.insert(scan, mapped.T_world_sensor);
  for (std::size_t k = 0; k < mapped.moved.size(); ++k)
    map.move(moved_points[k], mapped.moved[k].from, mapped.moved[k].to);
}

MappedScan ScanMapper::add(const std::string& robot_id, std::uint32_t seq,
                           const map::ScanPoints& scan,
                           const Eigen::Isometry3d& T_world_sensor_estimate,
                           const geometry::Matrix6d& covariance) {
  MappedScan out;
  out.T_world_sensor_estimate = T_world_sensor_estimate;
  // Built before the graph learns of the scan, so a failure leaves nodes, targets and fused
  // poses aligned.
  auto target = registration::RegistrationTarget::build(scan.points, options_.target);
  out.node = graph_.add_scan(robot_id, seq, T_world_sensor_estimate, covariance);
  targets_.push_back(std::move(target));

  const Eigen::Isometry3d T_world_new = graph_.pose(out.node);
  for (PoseGraph::Node j : overlapping_scans(scan, out.node)) {
    const Eigen::Isometry3d T_j_new = graph_.pose(j).inverse() * T_world_new;
    const auto result =
        registration::register_scan(scan.points, targets_[j], T_j_new, options_.registration);
    ++out.registrations_tried;
    // The prior: how far the slave's estimate may be off, in the registration's convention.
    const auto decision = registration::gate_registration(
        result, T_j_new,
        registration_covariance_from_graph(T_j_new, floored_covariance(covariance, options_.graph)),
        options_.gate);
    if (!decision.applied) {
      ++out.refused[std::string(registration::gate_reason_name(decision.reason))];
      continue;
    }
    graph_.add_registration(
        j, out.node, result.T_target_source,
        graph_information_from_registration(result.T_target_source, result.information));
    ++out.registrations_applied;
  }
  out.graph = graph_.optimize();
  out.T_world_sensor = graph_.pose(out.node);
  fused_.push_back(out.T_world_sensor);
  out.moved = moved_scans();
  return out;
}

}  // namespace comap::master
