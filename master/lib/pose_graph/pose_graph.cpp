#include "pose_graph/pose_graph.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <deque>
#include <stdexcept>

namespace comap::master {

void PoseGraphOptions::validate() const {
  auto require = [](bool ok, const char* field) {
    if (!ok)
      throw std::invalid_argument(std::string("pose graph option ") + field + " out of range");
  };
  require(odometry_translation_per_m >= 0, "odometry_translation_per_m");
  require(odometry_yaw_per_m >= 0, "odometry_yaw_per_m");
  require(odometry_yaw_per_rad >= 0, "odometry_yaw_per_rad");
  require(min_translation_sigma > 0, "min_translation_sigma");
  require(min_rotation_sigma > 0, "min_rotation_sigma");
  require(fix_trace_ratio > 0 && fix_trace_ratio <= 1, "fix_trace_ratio");
  require(registration_loss_scale > 0, "registration_loss_scale");
  require(max_iterations > 0, "max_iterations");
  require(function_tolerance > 0, "function_tolerance");
}

geometry::Matrix6d floored_covariance(const geometry::Matrix6d& covariance,
                                      const PoseGraphOptions& o) {
  geometry::Matrix6d c = 0.5 * (covariance + covariance.transpose());
  for (int i = 0; i < 3; ++i) c(i, i) += o.min_translation_sigma * o.min_translation_sigma;
  for (int i = 3; i < 6; ++i) c(i, i) += o.min_rotation_sigma * o.min_rotation_sigma;
  return c;
}

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// sqrt(I) with r^T r = e^T I e: the transposed Cholesky factor of the information.
geometry::Matrix6d square_root_information(const geometry::Matrix6d& covariance) {
  const geometry::Matrix6d information = covariance.inverse();
  const Eigen::LLT<geometry::Matrix6d> llt(0.5 * (information + information.transpose()));
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument("pose graph: a covariance is not positive definite");
  return llt.matrixL().transpose();
}

// r = sqrt(I) [R_a^T (p_b - p_a) - p_ab; 2 vec(q_ab^-1 q_a^-1 q_b)] (the header's residual);
// with a = the world (the identity) it is an anchor's.
struct RelativePoseError {
  RelativePoseError(const Eigen::Isometry3d& T_a_b, const geometry::Matrix6d& sqrt_information)
      : p_ab(T_a_b.translation()), q_ab(T_a_b.rotation()), sqrt_info(sqrt_information) {}

  template <typename T>
  bool operator()(const T* pa, const T* qa, const T* pb, const T* qb, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p_a(pa), p_b(pb);
    const Eigen::Map<const Eigen::Quaternion<T>> q_a(qa), q_b(qb);
    const Eigen::Quaternion<T> q_a_inverse = q_a.conjugate();
    const Eigen::Matrix<T, 3, 1> p_ab_estimated = q_a_inverse * (p_b - p_a);
    const Eigen::Quaternion<T> dq = q_ab.template cast<T>().conjugate() * (q_a_inverse * q_b);
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r.template head<3>() = p_ab_estimated - p_ab.template cast<T>();
    r.template tail<3>() = T(2.0) * dq.vec();
    r.applyOnTheLeft(sqrt_info.template cast<T>());
    return true;
  }

  Eigen::Vector3d p_ab;
  Eigen::Quaterniond q_ab;
  geometry::Matrix6d sqrt_info;
};

struct NodeData {
  std::string robot_id;
  std::uint32_t seq = 0;
  Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
  geometry::Matrix6d covariance = geometry::Matrix6d::Identity();
  double p[3] = {0, 0, 0};
  double q[4] = {0, 0, 0, 1};  // x y z w: Eigen's quaternion storage
};

Eigen::Isometry3d pose_of(const NodeData& n) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(n.q[3], n.q[0], n.q[1], n.q[2]).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(n.p[0], n.p[1], n.p[2]);
  return T;
}

void set_pose_of(NodeData& n, const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  n.q[0] = q.x();
  n.q[1] = q.y();
  n.q[2] = q.z();
  n.q[3] = q.w();
  for (int i = 0; i < 3; ++i) n.p[i] = T.translation()[i];
}

// The covariance that the motion from a to b added, in a's frame: the growth of the slave's
// covariance when it is positive definite, else the wheel-odometry model of the options.
geometry::Matrix6d odometry_covariance(const NodeData& a, const NodeData& b,
                                       const Eigen::Isometry3d& T_a_b, const PoseGraphOptions& o) {
  geometry::Matrix6d rotate = geometry::Matrix6d::Zero();
  rotate.topLeftCorner<3, 3>() = a.estimate.rotation().transpose();
  rotate.bottomRightCorner<3, 3>() = a.estimate.rotation().transpose();
  geometry::Matrix6d growth = rotate * (b.covariance - a.covariance) * rotate.transpose();
  growth = 0.5 * (growth + growth.transpose());
  const Eigen::SelfAdjointEigenSolver<geometry::Matrix6d> eig(growth);
  if (eig.eigenvalues().minCoeff() > 0.0) return growth;
  const double distance = T_a_b.translation().norm();
  const double turn = Eigen::AngleAxisd(T_a_b.rotation()).angle();
  const double sigma_t = o.odometry_translation_per_m * distance;
  const double sigma_yaw = o.odometry_yaw_per_m * distance + o.odometry_yaw_per_rad * turn;
  geometry::Matrix6d model = geometry::Matrix6d::Zero();
  for (int i = 0; i < 3; ++i) model(i, i) = sigma_t * sigma_t;
  model(5, 5) = sigma_yaw * sigma_yaw;  // roll and pitch: the floor only
  return model;
}

}  // namespace

struct PoseGraph::Impl {
  PoseGraphOptions options;
  // Fast removal: a re-measured registration replaces its factor without a scan of them all.
  ceres::Problem problem{[] {
    ceres::Problem::Options o;
    o.enable_fast_removal = true;
    return o;
  }()};
  std::deque<NodeData> nodes;  // stable addresses: Ceres holds pointers into them
  std::map<std::pair<std::string, std::uint32_t>, Node> index;
  std::map<std::string, Node> last_of_robot;
  PoseGraphSummary counts;
  NodeData world;  // the identity pose, constant: what anchors hold a scan to
  struct RegistrationFactor {
    Node a = 0, b = 0;
    ceres::ResidualBlockId id = nullptr;
  };
  std::vector<RegistrationFactor> registrations;  // by handle

  void add_block(NodeData& n) {
    problem.AddParameterBlock(n.p, 3);
    problem.AddParameterBlock(n.q, 4, new ceres::EigenQuaternionManifold());
  }
  // An anchor is the relative residual against the world: a constant identity pose.
  void anchor(NodeData& n) {
    const auto sqrt_info = square_root_information(floored_covariance(n.covariance, options));
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RelativePoseError, 6, 3, 4, 3, 4>(
                                 new RelativePoseError(n.estimate, sqrt_info)),
                             nullptr, world.p, world.q, n.p, n.q);
    ++counts.anchors;
  }
};

PoseGraph::PoseGraph(const PoseGraphOptions& options) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = options;
  impl_->add_block(impl_->world);
  impl_->problem.SetParameterBlockConstant(impl_->world.p);
  impl_->problem.SetParameterBlockConstant(impl_->world.q);
}

PoseGraph::~PoseGraph() = default;

PoseGraph::Node PoseGraph::add_scan(const std::string& robot_id, std::uint32_t seq,
                                    const Eigen::Isometry3d& T_world_estimate,
                                    const geometry::Matrix6d& covariance) {
  if (!geometry::is_rigid(T_world_estimate) || !covariance.allFinite())
    throw std::invalid_argument("pose graph: scan " + robot_id + "#" + std::to_string(seq) +
                                " has a non-rigid pose or a non-finite covariance");
  Impl& g = *impl_;
  // Checked before anything changes: a covariance the graph cannot weigh refuses the scan
  // whole (std::invalid_argument) instead of leaving a node without its factor.
  square_root_information(floored_covariance(covariance, g.options));
  const auto last = g.last_of_robot.find(robot_id);
  const bool first_of_robot = last == g.last_of_robot.end();
  const Node previous_node = first_of_robot ? 0 : last->second;
  if (!first_of_robot && g.nodes[previous_node].seq >= seq)
    throw std::invalid_argument("pose graph: scan " + robot_id + "#" + std::to_string(seq) +
                                " is not after the robot's last scan");
  const Node node = g.nodes.size();
  g.nodes.emplace_back();
  NodeData& n = g.nodes.back();
  n.robot_id = robot_id;
  n.seq = seq;
  n.estimate = T_world_estimate;
  n.covariance = covariance;
  g.index[{robot_id, seq}] = node;
  g.last_of_robot[robot_id] = node;
  ++g.counts.nodes;
  if (first_of_robot) {
    set_pose_of(n, T_world_estimate);
    g.add_block(n);
    g.anchor(n);
    return node;
  }
  NodeData& previous = g.nodes[previous_node];
  const Eigen::Isometry3d T_a_b = previous.estimate.inverse() * T_world_estimate;
  set_pose_of(n, pose_of(previous) * T_a_b);
  g.add_block(n);
  const auto sqrt_info = square_root_information(
      floored_covariance(odometry_covariance(previous, n, T_a_b, g.options), g.options));
  g.problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RelativePoseError, 6, 3, 4, 3, 4>(
                                 new RelativePoseError(T_a_b, sqrt_info)),
                             nullptr, previous.p, previous.q, n.p, n.q);
  ++g.counts.odometry_factors;
  const double trace_before = previous.covariance.topLeftCorner<3, 3>().trace();
  const double trace_now = covariance.topLeftCorner<3, 3>().trace();
  if (trace_now <= g.options.fix_trace_ratio * trace_before) g.anchor(n);
  return node;
}

namespace {

// The registration factor's square-root information (the registration's information with the
// floor of every sigma); throws std::invalid_argument for a bad measurement.
geometry::Matrix6d registration_sqrt_information(const Eigen::Isometry3d& T_a_b,
                                                 const geometry::Matrix6d& information,
                                                 const PoseGraphOptions& options) {
  if (!geometry::is_rigid(T_a_b) || !information.allFinite())
    throw std::invalid_argument(
        "pose graph: a registration with a non-rigid pose or "
        "non-finite information");
  if (!PoseGraph::usable_information(information))
    throw std::invalid_argument(
        "pose graph: a registration's information is not positive definite");
  const geometry::Matrix6d covariance = information.inverse();
  return square_root_information(floored_covariance(covariance, options));
}

}  // namespace

bool PoseGraph::usable_information(const geometry::Matrix6d& information) {
  if (!information.allFinite()) return false;
  const Eigen::LDLT<geometry::Matrix6d> ldlt(0.5 * (information + information.transpose()));
  return ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.vectorD().minCoeff() > 0;
}

PoseGraph::Registration PoseGraph::add_registration(Node a, Node b, const Eigen::Isometry3d& T_a_b,
                                                    const geometry::Matrix6d& information) {
  Impl& g = *impl_;
  if (a >= g.nodes.size() || b >= g.nodes.size() || a == b)
    throw std::invalid_argument("pose graph: a registration needs two distinct known scans");
  const auto sqrt_info = registration_sqrt_information(T_a_b, information, g.options);
  const ceres::ResidualBlockId id =
      g.problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RelativePoseError, 6, 3, 4, 3, 4>(
                                     new RelativePoseError(T_a_b, sqrt_info)),
                                 new ceres::CauchyLoss(g.options.registration_loss_scale),
                                 g.nodes[a].p, g.nodes[a].q, g.nodes[b].p, g.nodes[b].q);
  g.registrations.push_back({a, b, id});
  ++g.counts.registration_factors;
  return g.registrations.size() - 1;
}

void PoseGraph::replace_registration(Registration registration, const Eigen::Isometry3d& T_a_b,
                                     const geometry::Matrix6d& information) {
  Impl& g = *impl_;
  if (registration >= g.registrations.size())
    throw std::invalid_argument("pose graph: replace_registration of an unknown registration");
  const auto sqrt_info = registration_sqrt_information(T_a_b, information, g.options);
  Impl::RegistrationFactor& f = g.registrations[registration];
  if (f.id)
    g.problem.RemoveResidualBlock(f.id);
  else
    ++g.counts.registration_factors;
  f.id =
      g.problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RelativePoseError, 6, 3, 4, 3, 4>(
                                     new RelativePoseError(T_a_b, sqrt_info)),
                                 new ceres::CauchyLoss(g.options.registration_loss_scale),
                                 g.nodes[f.a].p, g.nodes[f.a].q, g.nodes[f.b].p, g.nodes[f.b].q);
}

void PoseGraph::remove_registration(Registration registration) {
  Impl& g = *impl_;
  if (registration >= g.registrations.size())
    throw std::invalid_argument("pose graph: remove_registration of an unknown registration");
  Impl::RegistrationFactor& f = g.registrations[registration];
  if (!f.id) return;
  g.problem.RemoveResidualBlock(f.id);
  f.id = nullptr;
  --g.counts.registration_factors;
}

PoseGraphSummary PoseGraph::optimize() {
  Impl& g = *impl_;
  PoseGraphSummary s = g.counts;
  if (g.nodes.empty()) {
    s.usable = true;
    return s;
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = g.options.max_iterations;
  options.function_tolerance = g.options.function_tolerance;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &g.problem, &summary);
  s.usable = summary.IsSolutionUsable();
  s.iterations = static_cast<int>(summary.iterations.size());
  s.initial_cost = summary.initial_cost;
  s.final_cost = summary.final_cost;
  return s;
}

Eigen::Isometry3d PoseGraph::pose(Node node) const { return pose_of(impl_->nodes.at(node)); }
const Eigen::Isometry3d& PoseGraph::estimate(Node node) const {
  return impl_->nodes.at(node).estimate;
}
const std::string& PoseGraph::robot_id(Node node) const { return impl_->nodes.at(node).robot_id; }
std::uint32_t PoseGraph::seq(Node node) const { return impl_->nodes.at(node).seq; }
std::size_t PoseGraph::size() const { return impl_->nodes.size(); }

long PoseGraph::find(const std::string& robot_id, std::uint32_t seq) const {
  const auto it = impl_->index.find({robot_id, seq});
  return it == impl_->index.end() ? -1 : static_cast<long>(it->second);
}

void PoseGraph::set_pose(Node node, const Eigen::Isometry3d& T_world_robot) {
  if (!geometry::is_rigid(T_world_robot))
    throw std::invalid_argument("pose graph: set_pose with a non-rigid pose");
  set_pose_of(impl_->nodes.at(node), T_world_robot);
}

void PoseGraph::hold(Node node) {
  NodeData& n = impl_->nodes.at(node);
  impl_->problem.SetParameterBlockConstant(n.p);
  impl_->problem.SetParameterBlockConstant(n.q);
}

}  // namespace comap::master
