#include "mapping/scan_mapper.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pose_graph/tangent_convention.h"
#include "registration/staged_registration.h"

namespace comap::master {

ScanMapper::ScanMapper(const ScanMapperOptions& options)
    : options_(options), graph_(options.graph) {
  staged_.coarse_d_max = options.coarse_d_max;
  staged_.coarse_iterations = options.coarse_iterations;
  staged_.fine = options.registration;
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
  for (const double d : options.coarse_d_max)
    if (!(d >= options.registration.d_max_final && d <= options.target.search_cell_size))
      throw std::invalid_argument(
          "scan mapper: coarse_d_max stages must lie in [registration.d_max_final, "
          "target.search_cell_size]");
  if (options.coarse_iterations < 1)
    throw std::invalid_argument("scan mapper: coarse_iterations must be >= 1");
  if (!(std::isfinite(options.registration_max_range) && options.registration_max_range >= 0))
    throw std::invalid_argument(
        "scan mapper: registration_max_range must be a finite length >= 0 (0: every point)");
}

registration::RegistrationTarget ScanMapper::target_of(const map::ScanPoints& scan) const {
  const double r = options_.registration_max_range;
  if (r <= 0) return registration::RegistrationTarget::build(scan.points, options_.target);
  const float r2 = static_cast<float>(r * r);
  std::vector<Eigen::Vector3f> near;
  near.reserve(scan.points.size());
  for (const auto& p : scan.points)
    if (p.squaredNorm() <= r2) near.push_back(p);
  return registration::RegistrationTarget::build(near, options_.target);
}

const registration::PreparedSource& ScanMapper::source_of(PoseGraph::Node node) {
  auto& source = sources_[node];
  if (!source)
    source = registration::PreparedSource::prepare(targets_[node].points(),
                                                   options_.registration.source_voxel_size);
  return *source;
}

std::vector<PoseGraph::Node> ScanMapper::overlapping_scans(PoseGraph::Node node,
                                                           std::size_t limit) const {
  const Eigen::Isometry3d T_world_new = graph_.pose(node);
  const auto& points = targets_[node].points();
  std::vector<std::pair<double, PoseGraph::Node>> by_overlap;
  for (PoseGraph::Node n = 0; n < targets_.size(); ++n) {
    if (n == node || targets_[n].empty() || (held_[n] && held_[node])) continue;
    if (edge_of_.count({std::min(n, node), std::max(n, node)})) continue;
    const Eigen::Isometry3d T_world_n = graph_.pose(n);
    if ((T_world_n.translation() - T_world_new.translation()).norm() > options_.overlap_radius)
      continue;
    const Eigen::Isometry3f T_n_new = (T_world_n.inverse() * T_world_new).cast<float>();
    int tried = 0, near = 0;
    float d2 = 0;
    for (std::size_t i = 0; i < points.size();
         i += static_cast<std::size_t>(options_.overlap_stride)) {
      ++tried;
      if (targets_[n].nearest(T_n_new * points[i], static_cast<float>(options_.overlap_distance),
                              &d2) >= 0)
        ++near;
    }
    const double overlap = tried > 0 ? static_cast<double>(near) / tried : 0.0;
    if (overlap >= options_.min_overlap) by_overlap.emplace_back(-overlap, n);
  }
  const std::size_t k = std::min(limit, by_overlap.size());
  std::partial_sort(by_overlap.begin(), by_overlap.begin() + k, by_overlap.end());
  std::vector<PoseGraph::Node> out;
  for (std::size_t i = 0; i < k; ++i) out.push_back(by_overlap[i].second);
  return out;
}

bool ScanMapper::measure(PoseGraph::Node a, PoseGraph::Node b, long edge, MappedScan& out) {
  const Eigen::Isometry3d T_a_b = graph_.pose(a).inverse() * graph_.pose(b);
  const auto result = registration::register_staged(source_of(b), targets_[a], T_a_b, staged_);
  ++out.registrations_tried;
  // The prior: how far the slave's estimate of b may be off, in the registration's convention.
  const auto decision = registration::gate_registration(
      result, T_a_b,
      registration_covariance_from_graph(T_a_b, floored_covariance(covariance_[b], options_.graph)),
      options_.gate);
  const geometry::Matrix6d information =
      graph_information_from_registration(result.T_target_source, result.information);
  // A lone plane (a wall, the floor) pins only half the pose and its information is singular:
  // refused as the gate refuses a degenerate scene, not a factor the graph cannot take.
  const registration::GateReason refusal =
      !decision.applied
          ? decision.reason
          : (PoseGraph::usable_information(information) ? registration::GateReason::none
                                                        : registration::GateReason::degenerate);
  if (refusal != registration::GateReason::none) {
    ++out.refused[std::string(registration::gate_reason_name(refusal))];
    if (edge >= 0 && edges_[edge].active) {
      graph_.remove_registration(edges_[edge].factor);
      edges_[edge].active = false;
    }
    if (edge >= 0) edges_[edge].seed = T_a_b;
    return false;
  }
  if (edge < 0) {
    Edge e;
    e.a = a;
    e.b = b;
    e.factor = graph_.add_registration(a, b, result.T_target_source, information);
    e.seed = T_a_b;
    e.measured = result.T_target_source;
    e.active = true;
    edge_of_[{std::min(a, b), std::max(a, b)}] = edges_.size();
    edges_.push_back(e);
  } else {
    Edge& e = edges_[edge];
    graph_.replace_registration(e.factor, result.T_target_source, information);
    e.seed = T_a_b;
    e.measured = result.T_target_source;
    e.active = true;
  }
  ++out.registrations_applied;
  return true;
}

namespace scan_mapper_detail {

bool moved_beyond(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to, double translation,
                  double rotation) {
  const Eigen::Isometry3d d = from.inverse() * to;
  return d.translation().norm() > translation || Eigen::AngleAxisd(d.rotation()).angle() > rotation;
}

}  // namespace scan_mapper_detail

void ScanMapper::refine(MappedScan& out) {
  using scan_mapper_detail::moved_beyond;
  const double dt = options_.reregister_translation, dr = options_.reregister_rotation;
  for (int round = 0; round < options_.refine_rounds; ++round) {
    bool changed = false;
    // Registrations whose seed the optimization corrected: measured again from where the
    // graph puts the two scans now (a better seed: a false minimum of the first is left).
    for (std::size_t k = 0; k < edges_.size(); ++k) {
      if (out.registrations_tried >= options_.max_registrations) break;
      const Edge& e = edges_[k];
      const Eigen::Isometry3d now = graph_.pose(e.a).inverse() * graph_.pose(e.b);
      if (!moved_beyond(e.seed, now, dt, dr)) continue;
      measure(e.a, e.b, static_cast<long>(k), out);
      changed = true;
    }
    // Scans that moved since they chose their neighbours: new overlaps (a loop closed).
    for (PoseGraph::Node n = 0; n < targets_.size(); ++n) {
      if (out.registrations_tried >= options_.max_registrations) break;
      if (held_[n] || !moved_beyond(linked_at_[n], graph_.pose(n), dt, dr)) continue;
      linked_at_[n] = graph_.pose(n);
      for (PoseGraph::Node m :
           overlapping_scans(n, static_cast<std::size_t>(options_.neighbours))) {
        if (out.registrations_tried >= options_.max_registrations) break;
        // Older scan as the target, as when it was added.
        measure(std::min(m, n), std::max(m, n), -1, out);
        changed = true;
      }
    }
    if (!changed) break;
    out.graph = graph_.optimize();
  }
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
  auto target = target_of(scan);
  const PoseGraph::Node node = graph_.add_scan(robot_id, seq, T_world_sensor_estimate, covariance);
  graph_.set_pose(node, T_world_sensor_fused);
  graph_.hold(node);
  targets_.push_back(std::move(target));
  sources_.emplace_back();
  fused_.push_back(T_world_sensor_fused);
  covariance_.push_back(covariance);
  held_.push_back(true);
  linked_at_.push_back(T_world_sensor_fused);
  return node;
}

std::vector<ScanMapper::Link> ScanMapper::links() const {
  std::vector<Link> out;
  for (const Edge& e : edges_) out.push_back({e.a, e.b, e.measured, e.active});
  return out;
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
  auto target = target_of(scan);
  out.node = graph_.add_scan(robot_id, seq, T_world_sensor_estimate, covariance);
  targets_.push_back(std::move(target));
  sources_.emplace_back();
  covariance_.push_back(covariance);
  held_.push_back(false);
  linked_at_.push_back(graph_.pose(out.node));

  for (PoseGraph::Node j :
       overlapping_scans(out.node, static_cast<std::size_t>(options_.neighbours)))
    measure(j, out.node, -1, out);
  out.graph = graph_.optimize();
  refine(out);
  out.T_world_sensor = graph_.pose(out.node);
  fused_.push_back(out.T_world_sensor);
  out.moved = moved_scans();
  return out;
}

}  // namespace comap::master
