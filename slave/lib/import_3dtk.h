#pragma once
// Import of 3DTK (The 3D Toolkit, slam6D) scans: `scanNNN.3d` points with the `.pose`
// odometry and the `.frames` registration result, as a comap range image and poses.
//
// Frames. 3DTK is left-handed: x right, y up, z forward, centimetres. comap's robot and world
// frames are right-handed SI: x forward, y left, z up. A 3DTK point p3 maps to
//     p_robot = C * p3 / 100,   C = [0 0 1; -1 0 0; 0 1 0]   (x = z3, y = -x3, z = y3),
// C is a reflection (det -1). A 3DTK transform T3 (R3, t3 in cm; maps scan coordinates into
// 3DTK world coordinates) becomes T_world_robot = (C R3 C^T, C t3 / 100), a proper rigid
// transform; the world frame is scan000's robot frame in these axes.
//
// Sensor model. The points of a `.3d` file come one 2D scan line after another. The number
// of points per line is found from the data (where the fan restarts), the rotation axis from
// the scan planes (the axis is the line all planes share; it is snapped to the nearest 3DTK
// coordinate axis), then the image's sensor frame has x along that axis, and each line's
// rotation angle phi and each column's fan angle theta are estimated so that
//     p_sensor = beam_point(|p|, theta[col], phi[row])        (range/range_image.h)
// reproduces the points; `FanFit` reports how well. For the rotating SICK of the 3DTK sample
// data: 226 scan lines of 360 points (the fan restarts every 360 points, so 81,360 points
// are 226 x 360, not 360 lines of 226); the axis is 3DTK x, theta = 0 .. 179.5 deg in 0.5 deg
// steps (beam 0 lies on the axis), phi = 41.3 .. 157.6 deg in 0.517 deg steps, and the sensor
// frame is p_sensor = (x3, -y3, z3) / 100, i.e. T_robot_sensor turns sensor x -> robot -y
// (right), sensor y -> robot -z (down), sensor z -> robot x (forward). The beam model
// reproduces those points to 3 um rms (40 um at worst): RangeImage needs no extension.
//
// Missing returns: (0,0,0), ranges below `min_range` and beyond `max_range` (the SICK
// reports 32.77 m for no echo) become range 0.
#include <Eigen/Geometry>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "range/range_image.h"

namespace comap::slave {

class Import3dtkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Import3dtkOptions {
  int points_per_line = 0;  // 0: find it from the data
  double min_range = 0.02;  // metres; closer returns are missing
  double max_range = 30.0;  // metres; farther returns are missing
};

// How the estimated fan geometry reproduces the measured points.
struct FanFit {
  int rotation_axis = 0;            // 3DTK axis the scanner turns about (0 x, 1 y, 2 z)
  double axis_deviation_deg = 0.0;  // between the estimated axis and that coordinate axis
  double theta_first_deg = 0.0;     // fan angle of column 0
  double theta_step_deg = 0.0;      // fan angle step between columns (a linear fit)
  double phi_first_deg = 0.0, phi_last_deg = 0.0;
  double phi_step_min_deg = 0.0, phi_step_max_deg = 0.0;  // between successive rows
  double rms_residual_m = 0.0;  // |beam_point(r, theta, phi) - p| over valid points
  double max_residual_m = 0.0;
  std::size_t valid_points = 0, missing_points = 0;
};

struct Frame3dtk {
  Eigen::Isometry3d T_world_robot = Eigen::Isometry3d::Identity();
  int colour = 0;  // slam6D's colour code of the line (which algorithm produced it)
};

struct Scan3dtk {
  range::RangeImage image;  // rows = 2D scan lines, cols = points per line
  Eigen::Isometry3d T_robot_sensor = Eigen::Isometry3d::Identity();
  FanFit fit;
  std::optional<Eigen::Isometry3d> T_world_robot_odometry;  // from .pose
  std::vector<Frame3dtk> frames;                            // from .frames, in file order

  // slam6D's final registered pose (last line of .frames): a reference, not ground truth.
  std::optional<Eigen::Isometry3d> T_world_robot_registered() const {
    if (frames.empty()) return std::nullopt;
    return frames.back().T_world_robot;
  }
};

// Streams; `name` appears in error messages ("name:line: what").
Scan3dtk parse_3dtk_points(std::istream& in, const std::string& name,
                           const Import3dtkOptions& options = {});
Eigen::Isometry3d parse_3dtk_pose(std::istream& in, const std::string& name);
std::vector<Frame3dtk> parse_3dtk_frames(std::istream& in, const std::string& name);

// Reads `path` (a .3d file) and, when they exist beside it, the .pose and .frames files.
Scan3dtk load_3dtk_scan(const std::string& path, const Import3dtkOptions& options = {});

// The conversions documented above.
Eigen::Vector3d point_from_3dtk(const Eigen::Vector3d& p_cm);  // into the robot frame, m
Eigen::Isometry3d transform_from_3dtk(const Eigen::Matrix4d& T_cm);

}  // namespace comap::slave
