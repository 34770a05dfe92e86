#include "import_3dtk.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <istream>
#include <map>
#include <utility>

#include "geometry/angles.h"

namespace comap::slave {
namespace {

using geometry::kDeg;

[[noreturn]] void fail(const std::string& name, std::size_t line, const std::string& what) {
  throw Import3dtkError(line > 0 ? name + ":" + std::to_string(line) + ": " + what
                                 : name + ": " + what);
}

// The 3DTK -> comap axes (a reflection): x = z3, y = -x3, z = y3.
Eigen::Matrix3d axes_from_3dtk() {
  Eigen::Matrix3d C;
  C << 0, 0, 1, -1, 0, 0, 0, 1, 0;
  return C;
}

// Reads up to `max` numbers from a line; returns how many were read. Sets *bad to the first
// token that is not a number.
int read_numbers(const std::string& line, double* values, int max, std::string* bad) {
  const char* p = line.c_str();
  int n = 0;
  while (n < max) {
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    if (*p == '\0') break;
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\r')) {
      const char* stop = p + std::strcspn(p, " \t\r");
      *bad = std::string(p, stop);
      return -1;
    }
    values[n++] = v;
    p = end;
  }
  return n;
}

bool blank(const std::string& line) { return line.find_first_not_of(" \t\r") == std::string::npos; }

// The nearest proper rotation (SVD), for matrices printed with a few digits.
Eigen::Matrix3d orthonormalized(const Eigen::Matrix3d& R) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

// Points per 2D scan line: the most common spacing between fan restarts (consecutive valid
// directions more than 30 deg apart, far beyond a beam step).
int find_points_per_line(const std::vector<Eigen::Vector3d>& p, const std::vector<char>& valid) {
  std::vector<std::size_t> restarts;
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  bool have_previous = false;
  const double cos_jump = std::cos(30.0 * kDeg);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!valid[i]) continue;
    const Eigen::Vector3d d = p[i].normalized();
    if (have_previous && d.dot(previous) < cos_jump) restarts.push_back(i);
    previous = d;
    have_previous = true;
  }
  std::map<std::size_t, int> spacing;
  for (std::size_t i = 1; i < restarts.size(); ++i) ++spacing[restarts[i] - restarts[i - 1]];
  std::size_t best = 0;
  int best_count = 1;
  for (const auto& [n, count] : spacing)
    if (count > best_count && p.size() % n == 0) {
      best = n;
      best_count = count;
    }
  return static_cast<int>(best);
}

// Three numbers per line (extra columns such as reflectance are ignored), in centimetres.
std::vector<Eigen::Vector3d> read_points(std::istream& in, const std::string& name) {
  std::vector<Eigen::Vector3d> p3;
  p3.reserve(100000);
  std::string line, bad;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (blank(line)) continue;
    double v[3];
    const int n = read_numbers(line, v, 3, &bad);
    if (n < 0) fail(name, line_number, "'" + bad + "' is not a number");
    if (n < 3) fail(name, line_number, "expected 'x y z', got '" + line + "'");
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
      fail(name, line_number, "coordinate is not finite");
    p3.emplace_back(v[0], v[1], v[2]);
  }
  if (in.bad()) fail(name, line_number, "read error");
  if (p3.empty()) fail(name, 0, "no points");
  return p3;
}

// The returns within the options' range; `n_valid` receives how many.
std::vector<char> valid_returns(const std::vector<Eigen::Vector3d>& p3,
                                const Import3dtkOptions& options, std::size_t* n_valid) {
  std::vector<char> valid(p3.size());
  *n_valid = 0;
  for (std::size_t i = 0; i < p3.size(); ++i) {
    const double r = p3[i].norm() * 0.01;
    valid[i] = r >= options.min_range && r <= options.max_range && r > 0.0;
    *n_valid += valid[i];
  }
  return valid;
}

// The rotation axis: the direction every scan plane contains (the least eigenvector of the
// summed plane normals' scatter). `axis_cos` receives its cosine to the nearest 3DTK axis,
// whose index is returned.
int find_rotation_axis(const std::vector<Eigen::Vector3d>& p3, const std::vector<char>& valid,
                       int rows, int cols, double* axis_cos) {
  Eigen::Matrix3d normals = Eigen::Matrix3d::Zero();
  for (int r = 0; r < rows; ++r) {
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    int count = 0;
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * cols + c;
      if (!valid[i]) continue;
      const Eigen::Vector3d d = p3[i].normalized();
      scatter += d * d.transpose();
      ++count;
    }
    if (count < 3) continue;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> plane(scatter);
    const Eigen::Vector3d n = plane.eigenvectors().col(0);
    normals += n * n.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axis_solver(normals);
  const Eigen::Vector3d axis = axis_solver.eigenvectors().col(0);
  int axis_index;
  *axis_cos = axis.cwiseAbs().maxCoeff(&axis_index);
  return axis_index;
}

// The sensor frame: x along the axis, right-handed, a signed permutation of 3DTK's axes:
// p_sensor = M * p3 / 100, det M = -1.
Eigen::Matrix3d sensor_axes(int axis_index) {
  Eigen::Matrix3d M;
  if (axis_index == 0)
    M << 1, 0, 0, 0, -1, 0, 0, 0, 1;
  else if (axis_index == 1)
    M << 0, 1, 0, 1, 0, 0, 0, 0, 1;
  else
    M << 0, 0, 1, 0, 1, 0, 1, 0, 0;
  return M;
}

// The rotation angle of one row: the direction of its scan plane in the sensor's y-z plane,
// turned so that the fan angle grows with the column, and unwrapped to `previous` (NaN for
// none). NaN for a row with fewer than three returns.
double row_angle(const std::vector<Eigen::Vector3d>& ps, const std::vector<char>& valid, int r,
                 int cols, double previous) {
  double syy = 0, syz = 0, szz = 0;
  int count = 0;
  for (int c = 0; c < cols; ++c) {
    const std::size_t i = static_cast<std::size_t>(r) * cols + c;
    if (!valid[i]) continue;
    const Eigen::Vector3d d = ps[i].normalized();
    syy += d.y() * d.y();
    syz += d.y() * d.z();
    szz += d.z() * d.z();
    ++count;
  }
  if (count < 3) return NAN;
  double angle = 0.5 * std::atan2(2.0 * syz, syy - szz);
  // Correlation of the signed fan angle with the column decides between angle and +pi.
  double sc = 0, st = 0, sct = 0;
  const double cu = std::cos(angle), su = std::sin(angle);
  for (int c = 0; c < cols; ++c) {
    const std::size_t i = static_cast<std::size_t>(r) * cols + c;
    if (!valid[i]) continue;
    const double t = std::atan2(cu * ps[i].y() + su * ps[i].z(), ps[i].x());
    sc += c;
    st += t;
    sct += c * t;
  }
  if (sct - sc * st / count < 0) angle += M_PI;
  if (std::isfinite(previous)) angle += 2.0 * M_PI * std::round((previous - angle) / (2.0 * M_PI));
  return angle;
}

// Rows without returns: interpolated (or extended) from the nearest rows that have them.
void fill_missing_rows(std::vector<double>& phi, const std::string& name) {
  const int rows = static_cast<int>(phi.size());
  std::vector<int> known;
  for (int r = 0; r < rows; ++r)
    if (std::isfinite(phi[r])) known.push_back(r);
  if (known.empty()) fail(name, 0, "no scan line has three valid points");
  for (int r = 0; r < rows; ++r) {
    if (std::isfinite(phi[r])) continue;
    auto after = std::lower_bound(known.begin(), known.end(), r);
    if (known.size() == 1) {
      phi[r] = phi[known[0]];
    } else {
      const int a = after == known.begin() ? known[0]
                    : after == known.end() ? known[known.size() - 2]
                                           : *(after - 1);
      const int b = after == known.begin() ? known[1]
                    : after == known.end() ? known.back()
                                           : *after;
      phi[r] = phi[a] + (phi[b] - phi[a]) * (r - a) / double(b - a);
    }
  }
}

// The fan angle per column: the median over rows, then a straight line through them;
// returns (angle of column 0, step).
std::pair<double, double> fan_line(const std::vector<Eigen::Vector3d>& ps,
                                   const std::vector<char>& valid, const std::vector<double>& phi,
                                   int cols) {
  const int rows = static_cast<int>(phi.size());
  std::vector<double> median_theta(cols, NAN), column_values;
  column_values.reserve(rows);
  for (int c = 0; c < cols; ++c) {
    column_values.clear();
    for (int r = 0; r < rows; ++r) {
      const std::size_t i = static_cast<std::size_t>(r) * cols + c;
      if (!valid[i]) continue;
      const double cu = std::cos(phi[r]), su = std::sin(phi[r]);
      column_values.push_back(std::atan2(cu * ps[i].y() + su * ps[i].z(), ps[i].x()));
    }
    if (column_values.empty()) continue;
    auto mid = column_values.begin() + column_values.size() / 2;
    std::nth_element(column_values.begin(), mid, column_values.end());
    median_theta[c] = *mid;
  }
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int c = 0; c < cols; ++c)
    if (std::isfinite(median_theta[c])) {
      n += 1;
      sx += c;
      sy += median_theta[c];
      sxx += double(c) * c;
      sxy += c * median_theta[c];
    }
  double theta0 = n > 0 ? sy / n : 0.0, theta_step = 0.0;
  if (n >= 2 && n * sxx - sx * sx > 0) {
    theta_step = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    theta0 = (sy - theta_step * sx) / n;
  }
  return {theta0, theta_step};
}

// The range image of the fitted beam model, and how well it reproduces the points.
void fill_image(const std::vector<Eigen::Vector3d>& ps, const std::vector<char>& valid,
                const std::vector<double>& phi, double theta0, double theta_step, int cols,
                Scan3dtk& scan) {
  const int rows = static_cast<int>(phi.size());
  range::RangeImage& image = scan.image;
  image.rows = rows;
  image.cols = cols;
  image.beam_angles.resize(cols);
  image.row_angles.resize(rows);
  image.ranges.assign(ps.size(), 0.0f);
  for (int c = 0; c < cols; ++c) image.beam_angles[c] = static_cast<float>(theta0 + theta_step * c);
  for (int r = 0; r < rows; ++r) image.row_angles[r] = static_cast<float>(phi[r]);
  FanFit& fit = scan.fit;
  double sum_sq = 0;
  std::size_t n_valid = 0;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * cols + c;
      if (!valid[i]) continue;
      ++n_valid;
      const float range = static_cast<float>(ps[i].norm());
      image.ranges[i] = range;
      const Eigen::Vector3d model =
          range::beam_point(range, image.beam_angles[c], image.row_angles[r]).cast<double>();
      const double e = (model - ps[i]).norm();
      sum_sq += e * e;
      fit.max_residual_m = std::max(fit.max_residual_m, e);
    }
  fit.valid_points = n_valid;
  fit.missing_points = ps.size() - n_valid;
  fit.rms_residual_m = std::sqrt(sum_sq / static_cast<double>(n_valid));
  fit.theta_first_deg = theta0 / kDeg;
  fit.theta_step_deg = theta_step / kDeg;
  fit.phi_first_deg = phi.front() / kDeg;
  fit.phi_last_deg = phi.back() / kDeg;
  fit.phi_step_min_deg = INFINITY;
  fit.phi_step_max_deg = -INFINITY;
  for (int r = 0; r + 1 < rows; ++r) {
    fit.phi_step_min_deg = std::min(fit.phi_step_min_deg, (phi[r + 1] - phi[r]) / kDeg);
    fit.phi_step_max_deg = std::max(fit.phi_step_max_deg, (phi[r + 1] - phi[r]) / kDeg);
  }
  if (rows < 2) fit.phi_step_min_deg = fit.phi_step_max_deg = 0.0;
}

}  // namespace

Eigen::Vector3d point_from_3dtk(const Eigen::Vector3d& p_cm) {
  return axes_from_3dtk() * p_cm * 0.01;
}

Eigen::Isometry3d transform_from_3dtk(const Eigen::Matrix4d& T_cm) {
  const Eigen::Matrix3d C = axes_from_3dtk();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = C * orthonormalized(T_cm.topLeftCorner<3, 3>()) * C.transpose();
  T.translation() = C * T_cm.topRightCorner<3, 1>() * 0.01;
  return T;
}

Scan3dtk parse_3dtk_points(std::istream& in, const std::string& name,
                           const Import3dtkOptions& options) {
  const std::vector<Eigen::Vector3d> p3 = read_points(in, name);
  std::size_t n_valid = 0;
  const std::vector<char> valid = valid_returns(p3, options, &n_valid);
  if (n_valid < 3) fail(name, 0, "fewer than 3 valid points");

  // Lines.
  const int per_line =
      options.points_per_line > 0 ? options.points_per_line : find_points_per_line(p3, valid);
  if (per_line <= 0)
    fail(name, 0, "cannot find the points per scan line from the data (set points_per_line)");
  if (p3.size() % static_cast<std::size_t>(per_line) != 0)
    fail(name, 0,
         std::to_string(p3.size()) + " points are not a whole number of lines of " +
             std::to_string(per_line));
  const int rows = static_cast<int>(p3.size() / static_cast<std::size_t>(per_line));
  const int cols = per_line;

  // The sensor frame about the rotation axis, the rotation angle per row, the fan per column.
  double axis_cos = 0.0;
  const int axis_index = find_rotation_axis(p3, valid, rows, cols, &axis_cos);
  const Eigen::Matrix3d M = sensor_axes(axis_index);
  std::vector<Eigen::Vector3d> ps(p3.size());
  for (std::size_t i = 0; i < p3.size(); ++i) ps[i] = M * p3[i] * 0.01;
  std::vector<double> phi(rows, NAN);
  for (int r = 0; r < rows; ++r) phi[r] = row_angle(ps, valid, r, cols, r > 0 ? phi[r - 1] : NAN);
  fill_missing_rows(phi, name);
  const auto [theta0, theta_step] = fan_line(ps, valid, phi, cols);

  Scan3dtk scan;
  fill_image(ps, valid, phi, theta0, theta_step, cols, scan);
  scan.fit.rotation_axis = axis_index;
  scan.fit.axis_deviation_deg = std::acos(std::min(1.0, axis_cos)) / kDeg;
  // p_robot = C * p3 / 100 = C * M^-1 * p_sensor.
  scan.T_robot_sensor.linear() = axes_from_3dtk() * M.transpose();
  return scan;
}

Eigen::Isometry3d parse_3dtk_pose(std::istream& in, const std::string& name) {
  std::string line, bad;
  std::size_t line_number = 0;
  double values[2][3];
  int got = 0;
  while (got < 2 && std::getline(in, line)) {
    ++line_number;
    if (blank(line)) continue;
    const int n = read_numbers(line, values[got], 3, &bad);
    if (n < 0) fail(name, line_number, "'" + bad + "' is not a number");
    if (n < 3)
      fail(
          name, line_number,
          got == 0 ? "expected the position 'x y z' (cm)" : "expected the angles 'rx ry rz' (deg)");
    for (double v : values[got])
      if (!std::isfinite(v)) fail(name, line_number, "value is not finite");
    ++got;
  }
  if (got < 2)
    fail(name, line_number, got == 0 ? "empty pose file" : "missing the angle line 'rx ry rz'");
  // 3DTK's EulerToMatrix4: R = Rx * Ry * Rz, angles in degrees, position in cm.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(values[1][0] * kDeg, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(values[1][1] * kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(values[1][2] * kDeg, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = Eigen::Vector3d(values[0][0], values[0][1], values[0][2]);
  return transform_from_3dtk(T);
}

std::vector<Frame3dtk> parse_3dtk_frames(std::istream& in, const std::string& name) {
  std::vector<Frame3dtk> frames;
  std::string line, bad;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (blank(line)) continue;
    double v[17];
    const int n = read_numbers(line, v, 17, &bad);
    if (n < 0) fail(name, line_number, "'" + bad + "' is not a number");
    if (n < 16)
      fail(name, line_number,
           "expected 16 numbers of a 4x4 matrix (column-major) and a colour, got " +
               std::to_string(n));
    Eigen::Matrix4d T;
    for (int k = 0; k < 16; ++k) {
      if (!std::isfinite(v[k])) fail(name, line_number, "matrix entry is not finite");
      T(k % 4, k / 4) = v[k];  // column-major
    }
    if (std::fabs(T(3, 0)) > 1e-6 || std::fabs(T(3, 1)) > 1e-6 || std::fabs(T(3, 2)) > 1e-6 ||
        std::fabs(T(3, 3) - 1.0) > 1e-6)
      fail(name, line_number, "last matrix row is not 0 0 0 1 (not a rigid transform)");
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 ||
        R.determinant() < 0)
      fail(name, line_number, "rotation part is not a rotation");
    frames.push_back({transform_from_3dtk(T), n >= 17 ? static_cast<int>(v[16]) : 0});
  }
  if (in.bad()) fail(name, line_number, "read error");
  return frames;
}

Scan3dtk load_3dtk_scan(const std::string& path, const Import3dtkOptions& options) {
  std::ifstream points(path);
  if (!points) fail(path, 0, std::string("cannot open: ") + std::strerror(errno));
  Scan3dtk scan = parse_3dtk_points(points, path, options);
  const std::string stem = path.size() > 3 && path.compare(path.size() - 3, 3, ".3d") == 0
                               ? path.substr(0, path.size() - 3)
                               : path;
  if (std::ifstream pose(stem + ".pose"); pose)
    scan.T_world_robot_odometry = parse_3dtk_pose(pose, stem + ".pose");
  if (std::ifstream frames(stem + ".frames"); frames)
    scan.frames = parse_3dtk_frames(frames, stem + ".frames");
  return scan;
}

}  // namespace comap::slave
