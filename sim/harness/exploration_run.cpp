#include "exploration_run.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "geometry/pose.h"
#include "map/scan_points.h"
#include "mapping/scan_mapper.h"
#include "random.h"
#include "rosi_simulator.h"

namespace comap::sim {

namespace ex = master::exploration;

void ExplorationRunOptions::validate() const {
  const auto fail = [](const char* what) {
    throw std::invalid_argument(std::string("explore: ") + what);
  };
  if (slaves < 1 || slaves > 64) fail("slaves must be 1..64");
  if (!(dt > 0.0)) fail("dt must be > 0");
  if (!(scan_seconds >= 0.0)) fail("scan_seconds must be >= 0");
  if (!(heartbeat_seconds > 0.0)) fail("heartbeat_seconds must be > 0");
  if (!(max_seconds > 0.0)) fail("max_seconds must be > 0");
  if (!(start_spacing > 0.0)) fail("start_spacing must be > 0");
  if (!(area_margin >= 0.0)) fail("area_margin must be >= 0");
  if (!(path_clearance >= 0.0)) fail("path_clearance must be >= 0");
  drive.validate();
  follower.validate();
}

ex::ExplorationOptions planner_options_for(const World& world, const ExplorationRunOptions& o) {
  ex::ExplorationOptions p = o.planner;
  p.allocator = o.allocator;  // the run's allocator (o.planner's own default is coordinated)
  const auto& lo = world.spec().footprint_min;
  const auto& hi = world.spec().footprint_max;
  p.grid.origin = lo - Eigen::Vector2d::Constant(o.area_margin);
  p.grid.width = hi.x() - lo.x() + 2 * o.area_margin;
  p.grid.height = hi.y() - lo.y() + 2 * o.area_margin;
  p.grid.floor_z = world.spec().floor.height;
  p.grid.max_range = o.model.max_range;
  p.candidates.fan_degrees = o.model.fan_degrees;
  p.allocation.speed = o.follower.max_speed;
  p.allocation.scan_seconds = o.scan_seconds;
  // The body plus a clearance: the follower passes a waypoint within its tolerance, so it cuts
  // the corner of a doorway by up to that much; the body's radius alone leaves it none.
  p.traversability.robot_radius =
      std::max(p.traversability.robot_radius, o.drive.robot_radius + o.path_clearance);
  p.traversability.comfort_radius =
      std::max(p.traversability.comfort_radius, p.traversability.robot_radius);
  // What a robot stands on must hold its planning radius, or it is boxed in at the start.
  p.footprint_radius = std::max(p.footprint_radius, p.traversability.robot_radius + 0.1);
  return p;
}

namespace exploration_run_detail {

Eigen::Isometry3d pose3(const geometry::Pose2& p, double floor) {
  return geometry::planar_pose(p.x, p.y, floor, p.yaw);
}

geometry::Pose2 pose2(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d x_axis = T.linear().col(0);
  return {T.translation().x(), T.translation().y(), std::atan2(x_axis.y(), x_axis.x())};
}

// The slave's localized pose: its odometry corrected by the master's last registration of one
// of its scans (T_world_robot as registered times the inverse of the odometry it was sent
// with, applied on the left). Identity until the first correction.
struct Localization {
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
  geometry::Pose2 of(const geometry::Pose2& odometry) const {
    return pose2(correction * pose3(odometry, 0.0));
  }
};

// The slave's drive as the follower sees it: the localized estimate and blocked from the
// simulated base; the command is applied when the simulator advances.
class SimDrive : public slave::Drive {
 public:
  SimDrive(SimulatedDrive& base, const Localization& localization)
      : base_(base), localization_(localization) {}
  geometry::Pose2 estimate() const override { return localization_.of(base_.estimate()); }
  void command(const slave::DriveCommand& c) override { command_ = c; }
  bool blocked() const override { return base_.blocked(); }
  const slave::DriveCommand& last() const { return command_; }
  void clear() { command_ = {}; }

 private:
  SimulatedDrive& base_;
  const Localization& localization_;
  slave::DriveCommand command_;
};

enum class Phase { waiting, driving, scanning, silent };

struct Slave {
  std::string id;
  SimulatedDrive base;
  Localization localization;
  SimDrive drive;
  slave::PathFollower follower;
  Phase phase = Phase::waiting;
  std::uint64_t task = 0;
  double scan_end = 0.0;
  int scans = 0;
  // The odometer: metres and radians the odometry estimate moved, for its covariance.
  double odometer = 0.0, turned = 0.0;
  geometry::Pose2 last_odometry;

  geometry::Pose2 localized() const { return drive.estimate(); }

  Slave(std::string name, const World& w, const geometry::Pose2& start,
        const SimulatedDriveOptions& d, const slave::FollowerOptions& f, std::uint64_t seed)
      : id(std::move(name)),
        base(w, start, d, seed),
        drive(base, localization),
        follower(f),
        last_odometry(base.estimate()) {}
};

// The covariance the slave states for its odometry estimate after `odometer` metres and
// `turned` radians, from its configured wheel-odometry model (the drive options' nominal
// figures; drift_scale is the simulator's knob and the slave does not know it): scale error
// translation_per_m of the distance; heading a random walk of yaw_deg_per_10m per 10 m and
// yaw_deg_per_90deg per 90 degrees turned; the floor pins z, roll and pitch. Order x y z roll
// pitch yaw.
geometry::Matrix6d odometry_covariance(const SimulatedDriveOptions& d, double odometer,
                                       double turned) {
  const double st = d.translation_per_m * odometer + 0.005;
  const double syaw2 = std::pow(d.yaw_deg_per_10m * geometry::kDeg, 2) * odometer / 10.0 +
                       std::pow(d.yaw_deg_per_90deg * geometry::kDeg, 2) * turned / (M_PI / 2) +
                       std::pow(0.1 * geometry::kDeg, 2);
  geometry::Matrix6d C = geometry::Matrix6d::Zero();
  C(0, 0) = C(1, 1) = st * st;
  C(2, 2) = 1e-4;
  C(3, 3) = C(4, 4) = std::pow(0.2 * geometry::kDeg, 2);
  C(5, 5) = syaw2;
  return C;
}

}  // namespace exploration_run_detail

ExplorationRunResult run_exploration(const World& world, SurfaceCoverage& coverage,
                                     const ExplorationRunOptions& o) {
  using namespace exploration_run_detail;
  o.validate();
  coverage.reset_covered();
  const double floor = world.spec().floor.height;
  std::vector<std::string> ids;
  std::vector<std::unique_ptr<Slave>> slaves;
  for (int i = 0; i < o.slaves; ++i) {
    ids.push_back("rosi-" + std::to_string(i + 1));
    geometry::Pose2 s = o.start;
    s.x -= i * o.start_spacing * std::cos(o.start.yaw);
    s.y -= i * o.start_spacing * std::sin(o.start.yaw);
    if (i > 0) {  // behind the first one; if that is a wall, ahead of it
      geometry::Pose2 ahead = o.start;
      ahead.x += i * o.start_spacing * std::cos(o.start.yaw);
      ahead.y += i * o.start_spacing * std::sin(o.start.yaw);
      if (body_collides(world, s.x, s.y, o.drive.robot_radius, o.drive.body_min_z,
                        o.drive.body_max_z))
        s = ahead;
    }
    if (body_collides(world, s.x, s.y, o.drive.robot_radius, o.drive.body_min_z,
                      o.drive.body_max_z))
      throw std::invalid_argument("explore: the start of " + ids.back() + " is inside a solid");
    slaves.push_back(std::make_unique<Slave>(ids.back(), world, s, o.drive, o.follower,
                                             derive_seed(o.seed, stable_hash(ids.back()))));
  }
  ex::ExplorationPlanner planner(planner_options_for(world, o), ids);
  std::unique_ptr<master::ScanMapper> mapper;
  if (o.register_scans) mapper = std::make_unique<master::ScanMapper>(o.mapping);
  ExplorationRunResult result;
  result.reference_samples = coverage.num_reference();
  result.robots.resize(slaves.size());
  for (std::size_t i = 0; i < slaves.size(); ++i) result.robots[i].id = ids[i];

  const auto deliver = [&](const std::vector<ex::Task>& issued) {
    for (const auto& t : issued) {
      Slave& s = *slaves[t.robot];
      if (s.phase == Phase::silent) continue;  // lost on the way: it never hears of it
      s.task = t.id;
      s.follower.start(t.waypoints, t.target.yaw);
      s.phase = Phase::driving;
      ++result.robots[t.robot].tasks;
    }
    // A driving slave whose task was withdrawn stops and waits.
    for (std::size_t i = 0; i < slaves.size(); ++i) {
      Slave& s = *slaves[i];
      const auto& held = planner.task(static_cast<int>(i));
      if (s.phase == Phase::driving && (!held || held->id != s.task)) {
        s.follower.stop();
        s.drive.clear();
        s.phase = Phase::waiting;
      }
    }
  };
  const auto plan = [&](double now) {
    deliver(planner.plan(now));
    ++result.overlap_checks;
    // The run's own check of the invariant, on what the slaves hold.
    for (std::size_t a = 0; a < slaves.size(); ++a)
      for (std::size_t b = a + 1; b < slaves.size(); ++b) {
        const auto& ta = planner.task(static_cast<int>(a));
        const auto& tb = planner.task(static_cast<int>(b));
        if (ta && tb &&
            ex::targets_overlap(ta->target, tb->target, o.planner.allocation.min_separation))
          throw std::logic_error("explore: overlapping targets held by " + ids[a] + " and " +
                                 ids[b]);
      }
  };

  double t = 0.0, next_heartbeat = 0.0, last_plan = 0.0;
  for (std::size_t i = 0; i < slaves.size(); ++i)
    planner.report_pose(static_cast<int>(i), slaves[i]->localized(), t);
  plan(t);
  const int steps = static_cast<int>(std::ceil(o.max_seconds / o.dt));
  for (int step = 0; step <= steps; ++step) {
    t = step * o.dt;
    bool replan = false;
    for (std::size_t i = 0; i < slaves.size(); ++i) {
      Slave& s = *slaves[i];
      const int r = static_cast<int>(i);
      if (o.silent_slave == r && t >= o.silent_at && s.phase != Phase::silent) {
        s.phase = Phase::silent;
        s.follower.stop();
      }
      switch (s.phase) {
        case Phase::silent:
          break;
        case Phase::driving: {
          const auto state = s.follower.step(s.drive, o.dt);
          if (state == slave::FollowState::arrived) {
            s.phase = Phase::scanning;
            s.scan_end = t + o.scan_seconds;
            planner.report_scanning(r, t);
          } else if (state == slave::FollowState::failed) {
            planner.report_failure(r, s.task, t, s.follower.contact());
            ++result.robots[i].failures;
            s.phase = Phase::waiting;
            replan = true;
          }
          s.base.advance(s.drive.last().v, s.drive.last().w, o.dt);
          {
            const geometry::Pose2& e = s.base.estimate();
            s.odometer += std::hypot(e.x - s.last_odometry.x, e.y - s.last_odometry.y);
            s.turned += std::abs(geometry::wrap_angle(e.yaw - s.last_odometry.yaw));
            s.last_odometry = e;
          }
          break;
        }
        case Phase::scanning:
          if (t + 1e-9 >= s.scan_end) {
            const Eigen::Isometry3d T_true = pose3(s.base.truth(), floor) * o.T_robot_sensor;
            const auto image = simulate_scan(world, o.model, T_true, ScanNoise{},
                                             derive_seed(o.seed, 1000003ULL * (i + 1) + s.scans));
            const auto local = range::to_points(image);
            if (mapper) {
              // The master registers the scan, seeded by the odometry it is sent with; the
              // slave corrects its odometry by the result (a fix from the master).
              map::ScanPoints points;
              points.points = local;
              const Eigen::Isometry3d T_world_odometry = pose3(s.base.estimate(), floor);
              const master::MappedScan mapped =
                  mapper->add(s.id, static_cast<std::uint32_t>(s.scans), points,
                              T_world_odometry * o.T_robot_sensor,
                              odometry_covariance(o.drive, s.odometer, s.turned));
              s.localization.correction =
                  mapped.T_world_sensor * o.T_robot_sensor.inverse() * T_world_odometry.inverse();
              ++result.registered_scans;
              result.registrations_applied += mapped.registrations_applied;
            }
            const Eigen::Isometry3d T_est = pose3(s.localized(), floor) * o.T_robot_sensor;
            std::vector<Eigen::Vector3f> truth_pts(local.size()), est_pts(local.size());
            for (std::size_t k = 0; k < local.size(); ++k) {
              const Eigen::Vector3d p = local[k].cast<double>();
              truth_pts[k] = (T_true * p).cast<float>();
              est_pts[k] = (T_est * p).cast<float>();
            }
            coverage.cover(truth_pts);
            planner.add_scan(r, s.localized(), T_est.translation(), est_pts, t);
            ++s.scans;
            ++result.scans;
            result.curve.push_back({t, coverage.completeness()});
            const double c = coverage.completeness();
            if (result.time_to_90 < 0 && c >= 0.90) result.time_to_90 = t;
            if (result.time_to_95 < 0 && c >= 0.95) result.time_to_95 = t;
            s.phase = Phase::waiting;
            replan = true;
          }
          break;
        case Phase::waiting:
          result.robots[i].idle_seconds += o.dt;
          break;
      }
    }
    if (t >= next_heartbeat) {
      next_heartbeat += o.heartbeat_seconds;
      for (std::size_t i = 0; i < slaves.size(); ++i)
        if (slaves[i]->phase != Phase::silent)
          planner.report_pose(static_cast<int>(i), slaves[i]->localized(), t);
    }
    const auto expired = planner.expire(t);
    result.timeouts += static_cast<int>(expired.size());
    if (!expired.empty()) replan = true;
    bool someone_waits = false;
    for (const auto& s : slaves) someone_waits |= s->phase == Phase::waiting;
    if (someone_waits && t - last_plan >= o.replan_idle_seconds) replan = true;
    if (replan) {
      plan(t);
      last_plan = t;
    }
    bool all_quiet = true;
    for (const auto& s : slaves)
      all_quiet &= s->phase == Phase::waiting || s->phase == Phase::silent;
    if (all_quiet && planner.finished()) {
      result.finished = true;
      break;
    }
  }
  result.end_time = t;
  result.completeness = coverage.completeness();
  // Idle time after the end is not idle time: the run ended for everyone.
  for (std::size_t i = 0; i < slaves.size(); ++i) {
    result.robots[i].path_length = slaves[i]->base.distance();
    result.robots[i].scans = slaves[i]->scans;
    const auto& a = slaves[i]->base.truth();
    const auto& b = slaves[i]->base.estimate();
    result.robots[i].final_drift = std::hypot(a.x - b.x, a.y - b.y);
    const auto c = slaves[i]->localized();
    result.robots[i].final_error = std::hypot(a.x - c.x, a.y - c.y);
  }
  return result;
}

}  // namespace comap::sim
