#pragma once
// The cooperation loop in one process and in simulated time: the master's exploration
// planner (master/lib/exploration) hands out tasks, each slave follows its path with the
// slave's path follower (slave/lib/path_follower.h) on a simulated drive (collisions with the
// world, drifting odometry: sim/lib/simulated_drive.h), takes a simulated RoSi scan at the
// target (scan_seconds) and reports it; the master registers it (register_scans), the slave
// corrects its odometry by the registered pose, and the master fuses it into the planner's
// grid at that pose and re-plans. Messages pass as function calls at once (no DDS, no loss, no
// delay): the same allocator and slave code as a deployment would run, without the transport.
//
// What is truth here: the true poses drive the simulated scanner and the collisions, and
// score the run (surface_coverage.h: completeness against the world's surfaces); the planner
// and the follower see only estimates and scans.
//
// A silent slave (silent_slave >= 0) stops at silent_at: no reports, no motion; its task must
// time out and go to another slave.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "exploration/exploration_planner.h"
#include "mapping/scan_mapper.h"
#include "path_follower.h"
#include "range/range_image.h"
#include "simulated_drive.h"
#include "surface_coverage.h"
#include "world.h"

namespace comap::sim {

struct ExplorationRunOptions {
  int slaves = 4;
  master::exploration::Allocator allocator = master::exploration::Allocator::coordinated;
  std::uint64_t seed = 1;
  geometry::Pose2 start{1.0, 5.0, 0.0};  // the first slave; the others behind it along yaw
  double start_spacing = 1.0;            // metres between the slaves' start positions
  double dt = 0.1;                       // control step, seconds
  double scan_seconds = 6.0;             // a RoSi half turn
  double heartbeat_seconds = 1.0;
  double replan_idle_seconds = 2.0;  // how often idle slaves ask again
  double max_seconds = 3600.0;
  double area_margin = 2.0;     // the area of operation: the footprint plus this (configuration)
  double path_clearance = 0.0;  // metres planned paths keep beyond the body's radius
  range::RosiModel model;
  Eigen::Isometry3d T_robot_sensor = Eigen::Isometry3d(Eigen::Translation3d(0.2, 0.0, 0.6));
  SimulatedDriveOptions drive;
  slave::FollowerOptions follower;
  master::exploration::ExplorationOptions planner;
  int silent_slave = -1;
  double silent_at = 0.0;
  // The master registers every scan (master::ScanMapper: registration and pose graph, seeded by
  // the odometry) and the slave corrects its odometry by the registered pose; the planner's
  // grid takes the scans at the corrected poses. Off: the slaves drive on raw odometry.
  bool register_scans = true;
  master::ScanMapperOptions mapping;

  void validate() const;
};

struct RobotRunResult {
  std::string id;
  double path_length = 0.0;  // metres driven (true)
  int scans = 0;
  double idle_seconds = 0.0;  // no task, not scanning, before the run ended
  int tasks = 0, failures = 0;
  double final_drift = 0.0;  // metres between the raw odometry and the truth at the end
  double final_error = 0.0;  // metres between the localized estimate and the truth at the end
};

struct CurvePoint {
  double t = 0.0, completeness = 0.0;
};

struct ExplorationRunResult {
  double time_to_90 = -1.0, time_to_95 = -1.0;  // seconds, -1 when never reached
  double end_time = 0.0;
  bool finished = false;  // the planner had nothing left to do (else max_seconds)
  double completeness = 0.0;
  int scans = 0;
  int registered_scans = 0, registrations_applied = 0;  // with register_scans
  int timeouts = 0;                                     // tasks released after their deadline
  int overlap_checks = 0;  // plans checked for overlapping targets (every one)
  std::size_t reference_samples = 0;
  std::vector<RobotRunResult> robots;
  std::vector<CurvePoint> curve;  // after every scan
};

// Runs one exploration; coverage must hold the reference survey (its covered part is reset).
// Throws std::logic_error if two held targets ever overlap.
ExplorationRunResult run_exploration(const World& world, SurfaceCoverage& coverage,
                                     const ExplorationRunOptions& options);

// The planner's options for a world: the grid over the footprint plus area_margin, the RoSi's
// fan, the follower's speed, paths path_clearance beyond the body (the rest as given).
master::exploration::ExplorationOptions planner_options_for(const World& world,
                                                            const ExplorationRunOptions& options);

}  // namespace comap::sim
