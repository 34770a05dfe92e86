#include "world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace comap::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinT = 1e-9;  // hits closer than this to the origin are ignored

Eigen::Vector2d right_of(const Eigen::Vector2d& normal) { return {-normal.y(), normal.x()}; }

// Box or cylinder signed distance (negative inside); exact for both shapes.
double signed_distance(const World::Primitive& p, const Eigen::Vector3d& x) {
  const Eigen::Vector3d d = x - p.centre;
  if (p.cylinder) {
    const double qr = std::hypot(d.x(), d.y()) - p.half.x();
    const double qz = std::abs(d.z()) - p.half.z();
    const double outside = std::hypot(std::max(qr, 0.0), std::max(qz, 0.0));
    return outside + std::min(std::max(qr, qz), 0.0);
  }
  const Eigen::Vector3d local(p.cos_yaw * d.x() + p.sin_yaw * d.y(),
                              -p.sin_yaw * d.x() + p.cos_yaw * d.y(), d.z());
  const Eigen::Vector3d q = local.cwiseAbs() - p.half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

bool strictly_inside(const World::Primitive& p, const Eigen::Vector3d& x) {
  const Eigen::Vector3d d = x - p.centre;
  if (std::abs(d.z()) >= p.half.z()) return false;
  if (p.cylinder) return d.x() * d.x() + d.y() * d.y() < p.half.x() * p.half.x();
  const double lx = p.cos_yaw * d.x() + p.sin_yaw * d.y();
  const double ly = -p.sin_yaw * d.x() + p.cos_yaw * d.y();
  return std::abs(lx) < p.half.x() && std::abs(ly) < p.half.y();
}

// Ray against an upright cylinder (rel = origin - its mid-axis point): the side, or a cap
// entered from outside, at kMinT < t < t_max, with the outward normal.
bool intersect_cylinder(const World::Primitive& p, const Eigen::Vector3d& rel,
                        const Eigen::Vector3d& d, const Eigen::Vector3d& inv_d, double t_max,
                        double& t_out, Eigen::Vector3d& n_out) {
  const double r = p.half.x(), hz = p.half.z();
  double best = kInf;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  // Side: |rel_xy + t d_xy| = r.
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-18) {
    const double b = rel.x() * d.x() + rel.y() * d.y();
    const double c = rel.x() * rel.x() + rel.y() * rel.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0.0 && c > 0.0) {  // c <= 0: the origin is inside the infinite cylinder
      const double t = (-b - std::sqrt(disc)) / a;
      if (t > kMinT && t < t_max) {
        const double z = rel.z() + t * d.z();
        if (std::abs(z) <= hz) {
          best = t;
          normal = Eigen::Vector3d(rel.x() + t * d.x(), rel.y() + t * d.y(), 0.0) / r;
        }
      }
    }
  }
  // Caps, entered from outside only.
  if (d.z() != 0.0) {
    const double cap = d.z() < 0.0 ? hz : -hz;
    if ((cap > 0.0 && rel.z() > hz) || (cap < 0.0 && rel.z() < -hz)) {
      const double t = (cap - rel.z()) * inv_d.z();
      if (t > kMinT && t < std::min(best, t_max)) {
        const double x = rel.x() + t * d.x(), y = rel.y() + t * d.y();
        if (x * x + y * y <= r * r) {
          best = t;
          normal = Eigen::Vector3d(0.0, 0.0, cap > 0.0 ? 1.0 : -1.0);
        }
      }
    }
  }
  if (best == kInf) return false;
  t_out = best;
  n_out = normal;
  return true;
}

// Ray against a box (rel = origin - its centre), slab test in the box's own frame: the
// entering face at kMinT < t < t_max, with its outward normal in the world frame.
bool intersect_box(const World::Primitive& p, const Eigen::Vector3d& rel, const Eigen::Vector3d& d,
                   const Eigen::Vector3d& inv_d, double t_max, double& t_out,
                   Eigen::Vector3d& n_out) {
  Eigen::Vector3d lo, ld, li;
  if (p.axis_aligned) {
    lo = rel;
    ld = d;
    li = inv_d;
  } else {
    const double c = p.cos_yaw, s = p.sin_yaw;
    lo = Eigen::Vector3d(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y(), rel.z());
    ld = Eigen::Vector3d(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
    li = Eigen::Vector3d(1.0 / ld.x(), 1.0 / ld.y(), inv_d.z());
  }
  double t_near = -kInf, t_far = kInf;
  int axis = -1;
  for (int i = 0; i < 3; ++i) {
    if (ld[i] == 0.0) {
      if (std::abs(lo[i]) > p.half[i]) return false;
      continue;
    }
    double t1 = (-p.half[i] - lo[i]) * li[i];
    double t2 = (p.half[i] - lo[i]) * li[i];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > t_near) {
      t_near = t1;
      axis = i;
    }
    if (t2 < t_far) t_far = t2;
  }
  if (axis < 0 || t_near > t_far || t_near <= kMinT || t_near >= t_max) return false;
  Eigen::Vector3d local_n = Eigen::Vector3d::Zero();
  local_n[axis] = ld[axis] > 0.0 ? -1.0 : 1.0;
  if (p.axis_aligned) {
    n_out = local_n;
  } else {
    const double c = p.cos_yaw, s = p.sin_yaw;
    n_out = Eigen::Vector3d(c * local_n.x() - s * local_n.y(), s * local_n.x() + c * local_n.y(),
                            local_n.z());
  }
  t_out = t_near;
  return true;
}

double rect_distance(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double height,
                     const Eigen::Vector3d& p) {
  const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
  const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
  return std::sqrt(dx * dx + dy * dy + (p.z() - height) * (p.z() - height));
}

// Cell centres of n = ceil(length / spacing) equal steps over [-half, half].
template <typename F>
void lattice(double half, double spacing, F&& f) {
  const int n = std::max(1, static_cast<int>(std::ceil(2.0 * half / spacing - 1e-9)));
  const double step = 2.0 * half / n;
  for (int i = 0; i < n; ++i) f(-half + (i + 0.5) * step);
}

}  // namespace

const char* to_string(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::floor:
      return "floor";
    case SurfaceKind::ceiling:
      return "ceiling";
    case SurfaceKind::wall:
      return "wall";
    case SurfaceKind::furniture:
      return "furniture";
    case SurfaceKind::door_leaf:
      return "door_leaf";
    case SurfaceKind::door_frame:
      return "door_frame";
    case SurfaceKind::door_handle:
      return "door_handle";
    case SurfaceKind::extinguisher:
      return "extinguisher";
  }
  return "unknown";
}

const char* to_string(Door::HandleShape shape) {
  switch (shape) {
    case Door::HandleShape::lever:
      return "lever";
    case Door::HandleShape::knob:
      return "knob";
    case Door::HandleShape::bar:
      return "bar";
  }
  return "unknown";
}

const char* to_string(Decal::Type type) {
  switch (type) {
    case Decal::Type::poster:
      return "poster";
    case Decal::Type::window:
      return "window";
  }
  return "unknown";
}

std::array<Eigen::Vector3d, 4> Decal::corners() const {
  const Eigen::Vector3d u = right() * (size.x() / 2), up(0, 0, size.y() / 2);
  return {centre - u - up, centre + u - up, centre + u + up, centre - u + up};
}

Eigen::Vector2d Decal::face_coordinates(const Eigen::Vector3d& p) const {
  return {(p - centre).dot(right()), p.z() - centre.z()};
}

bool Decal::on_frame(const Eigen::Vector2d& uv) const {
  if (!has_frame) return false;
  const double hw = size.x() / 2, hh = size.y() / 2, half_bar = kFrameWidth / 4;
  return std::abs(uv.x()) > hw - kFrameWidth || std::abs(uv.y()) > hh - kFrameWidth ||
         std::abs(uv.x()) < half_bar || std::abs(uv.y()) < half_bar;
}

bool Decal::covers(const Eigen::Vector3d& point, const Eigen::Vector3d& n) const {
  constexpr double kOnFace = 2e-3;
  if (n.x() * normal.x() + n.y() * normal.y() < 0.999) return false;
  const Eigen::Vector3d rel = point - centre;
  return std::abs(rel.x() * normal.x() + rel.y() * normal.y()) <= kOnFace &&
         std::abs(rel.z()) <= size.y() / 2 &&
         std::abs(rel.x() * normal.y() - rel.y() * normal.x()) <= size.x() / 2;
}

const Material& Decal::material_at(const Eigen::Vector3d& point) const {
  return on_frame(face_coordinates(point)) ? frame : material;
}

std::array<Eigen::Vector3d, 4> Door::corners(double floor_height) const {
  const Eigen::Vector2d u = right_of(normal) * (width / 2);
  const Eigen::Vector2d front = centre + normal * (wall_thickness / 2 + kLeafProud);
  const auto at = [&](const Eigen::Vector2d& xy, double z) {
    return Eigen::Vector3d(xy.x(), xy.y(), z);
  };
  return {at(front - u, floor_height), at(front + u, floor_height),
          at(front + u, floor_height + height), at(front - u, floor_height + height)};
}

double Door::handle_inset() const {
  switch (handle_shape) {
    case HandleShape::knob:
      return 0.07;
    case HandleShape::bar:
      return 0.08;
    case HandleShape::lever:
      break;
  }
  return 0.12;
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> Door::glazing(int leaf) const {
  const double leaf_width = (width - (leaves - 1) * kLeafGap) / leaves;
  const double left = -width / 2 + leaf * (leaf_width + kLeafGap);
  const double inset = std::min(0.15, 0.25 * leaf_width);
  return {{left + inset, std::min(1.25, 0.6 * height)}, {left + leaf_width - inset, height - 0.2}};
}

Eigen::Vector3d Door::face_centre(double floor_height) const {
  const Eigen::Vector2d front = centre + normal * (wall_thickness / 2 + kLeafProud);
  return {front.x(), front.y(), floor_height + height / 2};
}

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("world: " + what);
}

}  // namespace

World::World(WorldSpec spec) : spec_(std::move(spec)) {
  require(spec_.ceiling.height > spec_.floor.height, "ceiling must be above the floor");
  require((spec_.footprint_max - spec_.footprint_min).minCoeff() > 0.0, "footprint is empty");
  add_walls();
  add_furniture();
  for (std::size_t i = 0; i < spec_.doors.size(); ++i) add_door(i);
  add_extinguishers();
  check_extent();
  build_grid();
  check_decals_lie_flat();
}

void World::check_extent() const {
  // Beyond this the grid's cell indices (int) and the lattices of the surface samples would
  // overflow; a building is far smaller.
  const auto within = [](double v) { return std::isfinite(v) && std::abs(v) <= kMaxExtent; };
  const auto check = [&](const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double z0, double z1,
                         const std::string& what) {
    require(within(lo.x()) && within(lo.y()) && within(hi.x()) && within(hi.y()) && within(z0) &&
                within(z1),
            what + " reaches beyond " + std::to_string(static_cast<int>(kMaxExtent)) +
                " m of the origin");
  };
  check(spec_.footprint_min, spec_.footprint_max, spec_.floor.height, spec_.ceiling.height,
        "the footprint, floor or ceiling");
  const auto name = [&](const Primitive& p) -> std::string {
    const auto e = static_cast<std::size_t>(p.element);
    switch (p.kind) {
      case SurfaceKind::wall:
        return "wall '" + spec_.walls[e].name + "'";
      case SurfaceKind::furniture:
        return "furniture '" + spec_.furniture[e].name + "'";
      case SurfaceKind::door_leaf:
      case SurfaceKind::door_frame:
      case SurfaceKind::door_handle:
        return "door '" + spec_.doors[e].name + "'";
      case SurfaceKind::extinguisher:
        return "extinguisher '" + spec_.extinguishers[e].name + "'";
      default:
        return to_string(p.kind);
    }
  };
  for (const Primitive& p : primitives_)
    check(p.xy_min, p.xy_max, p.centre.z() - p.half.z(), p.centre.z() + p.half.z(), name(p));
}

void World::add_walls() {
  const WorldSpec& s = spec_;
  const double storey = s.ceiling.height - s.floor.height;
  for (std::size_t i = 0; i < s.walls.size(); ++i) {
    const Wall& w = s.walls[i];
    const Eigen::Vector2d along = w.to - w.from;
    const double length = along.norm();
    require(length > 0.0 && w.thickness > 0.0 && w.height >= 0.0, "bad wall '" + w.name + "'");
    const double height = w.height > 0.0 ? w.height : storey;
    const Eigen::Vector2d mid = (w.from + w.to) / 2;
    add_box({mid.x(), mid.y(), s.floor.height + height / 2},
            {length / 2 + w.thickness / 2, w.thickness / 2, height / 2},
            std::atan2(along.y(), along.x()), w.material, SurfaceKind::wall, static_cast<int>(i));
  }
}

void World::add_furniture() {
  const WorldSpec& s = spec_;
  for (std::size_t i = 0; i < s.furniture.size(); ++i) {
    const Furniture& f = s.furniture[i];
    require(f.size.minCoeff() > 0.0, "bad furniture '" + f.name + "'");
    if (f.cylinder) {
      require(f.size.x() == f.size.y(), "furniture '" + f.name + "': a cylinder is round");
      add_cylinder({f.centre.x(), f.centre.y(), f.base}, f.size.x() / 2, f.size.z(), f.material,
                   SurfaceKind::furniture, static_cast<int>(i));
      continue;
    }
    add_box({f.centre.x(), f.centre.y(), f.base + f.size.z() / 2}, f.size / 2, f.yaw, f.material,
            SurfaceKind::furniture, static_cast<int>(i));
  }
}

void World::add_door(std::size_t i) {
  const WorldSpec& s = spec_;
  const Door& d = s.doors[i];
  require(d.width > 0.0 && d.height > 0.0 && d.wall_thickness > 0.0 &&
              std::abs(d.normal.norm() - 1.0) < 1e-6 && (d.leaves == 1 || d.leaves == 2) &&
              d.handle_height > 0.0 && d.handle_height < d.height,
          "bad door '" + d.name + "'");
  const int e = static_cast<int>(i);
  const Eigen::Vector2d u = right_of(d.normal);
  const double yaw = std::atan2(u.y(), u.x());  // local x along u, local y along the normal
  const double z0 = s.floor.height;
  const double fw = Door::kFrameWidth;
  const auto at = [&](double along, double z) {
    const Eigen::Vector2d xy = d.centre + u * along;
    return Eigen::Vector3d(xy.x(), xy.y(), z);
  };
  const double leaf_depth = d.wall_thickness / 2 + Door::kLeafProud;
  const double leaf_width = (d.width - (d.leaves - 1) * Door::kLeafGap) / d.leaves;
  for (int leaf = 0; leaf < d.leaves; ++leaf) {
    const double mid = -d.width / 2 + leaf * (leaf_width + Door::kLeafGap) + leaf_width / 2;
    add_box(at(mid, z0 + d.height / 2), {leaf_width / 2, leaf_depth, d.height / 2}, yaw, d.leaf,
            SurfaceKind::door_leaf, e);
  }
  if (d.has_frame) {
    const double frame_depth = d.wall_thickness / 2 + Door::kFrameProud;
    for (const double side : {-1.0, 1.0})
      add_box(at(side * (d.width + fw) / 2, z0 + (d.height + fw) / 2),
              {fw / 2, frame_depth, (d.height + fw) / 2}, yaw, d.frame, SurfaceKind::door_frame, e);
    add_box(at(0, z0 + d.height + fw / 2), {d.width / 2, frame_depth, fw / 2}, yaw, d.frame,
            SurfaceKind::door_frame, e);
  }
  // Handles on both faces near the latch edge (both sides of the meeting edge of a double
  // door). Half sizes along the face, out of it, up.
  Eigen::Vector3d half(0.06, 0.025, 0.012);  // a lever, 12 cm long
  if (d.handle_shape == Door::HandleShape::knob) half = Eigen::Vector3d(0.03, 0.03, 0.03);
  if (d.handle_shape == Door::HandleShape::bar) half = Eigen::Vector3d(0.015, 0.025, 0.2);
  std::vector<double> alongs;
  if (d.leaves == 2) {
    alongs = {-(Door::kLeafGap / 2 + d.handle_inset()), Door::kLeafGap / 2 + d.handle_inset()};
  } else {
    alongs = {(d.handle_right ? 1.0 : -1.0) * (d.width / 2 - d.handle_inset())};
  }
  for (const double along : alongs)
    for (const double side : {-1.0, 1.0}) {
      const Eigen::Vector3d c = at(along, z0 + d.handle_height);
      const Eigen::Vector2d off = d.normal * side * (leaf_depth + half.y());
      add_box(c + Eigen::Vector3d(off.x(), off.y(), 0.0), half, yaw, d.handle,
              SurfaceKind::door_handle, e);
    }
}

void World::add_extinguishers() {
  const WorldSpec& s = spec_;
  for (std::size_t i = 0; i < s.extinguishers.size(); ++i) {
    const Extinguisher& x = s.extinguishers[i];
    require(x.radius > 0.0 && x.height > 0.0, "bad extinguisher '" + x.name + "'");
    add_cylinder(x.base, x.radius, x.height, x.material, SurfaceKind::extinguisher,
                 static_cast<int>(i));
  }
}

void World::check_decals_lie_flat() const {
  for (const Decal& d : spec_.decals) {
    require(d.size.minCoeff() > 0.0 && std::abs(d.normal.norm() - 1.0) < 1e-6,
            "bad decal '" + d.name + "'");
    const Eigen::Vector3d n(d.normal.x(), d.normal.y(), 0.0);
    const Eigen::Vector3d u = d.right(), up = Eigen::Vector3d::UnitZ();
    const double a = d.size.x() / 2 - 1e-3, b = d.size.y() / 2 - 1e-3;
    for (const Eigen::Vector3d& p :
         {d.centre, Eigen::Vector3d(d.centre - a * u - b * up),
          Eigen::Vector3d(d.centre + a * u - b * up), Eigen::Vector3d(d.centre + a * u + b * up),
          Eigen::Vector3d(d.centre - a * u + b * up)}) {
      constexpr double kStandOff = 0.05;
      const auto hit = raycast(p + kStandOff * n, -n, 2 * kStandOff);
      require(hit && std::abs(hit->distance - kStandOff) < 1e-3 && hit->normal.dot(n) > 0.999 &&
                  (hit->kind == SurfaceKind::wall || hit->kind == SurfaceKind::furniture),
              "decal '" + d.name + "' does not lie flat on a wall or furniture face");
    }
  }
}

bool World::intersect(const Primitive& primitive, const Eigen::Vector3d& origin,
                      const Eigen::Vector3d& unit_dir, const Eigen::Vector3d& inv_d, double t_max,
                      double& t, Eigen::Vector3d& normal) {
  const Eigen::Vector3d rel = origin - primitive.centre;
  return primitive.cylinder ? intersect_cylinder(primitive, rel, unit_dir, inv_d, t_max, t, normal)
                            : intersect_box(primitive, rel, unit_dir, inv_d, t_max, t, normal);
}

int World::decal_at(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const {
  for (std::size_t i = 0; i < spec_.decals.size(); ++i)
    if (spec_.decals[i].covers(point, normal)) return static_cast<int>(i);
  return -1;
}

void World::add_box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double yaw,
                    const Material& material, SurfaceKind kind, int element) {
  Primitive p;
  p.kind = kind;
  p.element = element;
  p.centre = centre;
  p.half = half;
  p.reflectivity = material.reflectivity;
  p.colour = material.colour;
  // Yaw a multiple of 90 deg: an axis-aligned box with its halves swapped as needed. Reduced
  // to [-pi, pi] first, so any finite yaw counts its quarter turns in range.
  yaw = std::remainder(yaw, 2 * M_PI);
  const double quarter = yaw / (M_PI / 2);
  const double k = std::round(quarter);
  if (std::abs(quarter - k) < 1e-9) {
    if (static_cast<long>(std::abs(k)) % 2 == 1) std::swap(p.half.x(), p.half.y());
    p.axis_aligned = true;
  } else {
    p.axis_aligned = false;
    p.cos_yaw = std::cos(yaw);
    p.sin_yaw = std::sin(yaw);
  }
  const double ex = std::abs(p.cos_yaw) * p.half.x() + std::abs(p.sin_yaw) * p.half.y();
  const double ey = std::abs(p.sin_yaw) * p.half.x() + std::abs(p.cos_yaw) * p.half.y();
  p.xy_min = Eigen::Vector2d(centre.x() - ex, centre.y() - ey);
  p.xy_max = Eigen::Vector2d(centre.x() + ex, centre.y() + ey);
  primitives_.push_back(p);
}

void World::add_cylinder(const Eigen::Vector3d& base, double radius, double height,
                         const Material& material, SurfaceKind kind, int element) {
  Primitive p;
  p.cylinder = true;
  p.kind = kind;
  p.element = element;
  p.centre = base + Eigen::Vector3d(0, 0, height / 2);
  p.half = Eigen::Vector3d(radius, radius, height / 2);
  p.reflectivity = material.reflectivity;
  p.colour = material.colour;
  p.xy_min = base.head<2>() - Eigen::Vector2d::Constant(radius);
  p.xy_max = base.head<2>() + Eigen::Vector2d::Constant(radius);
  primitives_.push_back(p);
}

void World::build_grid() {
  Eigen::Vector2d lo = spec_.footprint_min, hi = spec_.footprint_max;
  for (const Primitive& p : primitives_) {
    lo = lo.cwiseMin(p.xy_min);
    hi = hi.cwiseMax(p.xy_max);
  }
  // Half-metre cells: a few primitives per cell for office-sized rooms, and a ray of 8 m
  // walks at most ~30 cells.
  // Larger cells for a world beyond ~500 m, so the grid stays within 1024 x 1024 cells.
  cell_ = std::max(0.5, (hi - lo).maxCoeff() / 1024.0);
  grid_min_ = lo - Eigen::Vector2d::Constant(1e-6);
  nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - grid_min_.x()) / cell_ + 1e-9)));
  ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - grid_min_.y()) / cell_ + 1e-9)));
  // The cells each primitive's footprint box covers, then the CSR lists in two passes (count,
  // fill), in primitive order within a cell. No list per cell: a world of a few primitives
  // spanning a 1024 x 1024 grid made a million small vectors (seconds under a sanitizer).
  const std::size_t n_cells = static_cast<std::size_t>(nx_) * ny_;
  struct Span {
    int x0, x1, y0, y1;
  };
  std::vector<Span> spans(primitives_.size());
  std::uint64_t entries = 0;
  for (std::size_t i = 0; i < primitives_.size(); ++i) {
    const Primitive& p = primitives_[i];
    const auto cell_of = [&](double v, double origin, int n) {
      return std::clamp(static_cast<int>(std::floor((v - origin) / cell_)), 0, n - 1);
    };
    Span& s = spans[i];
    s.x0 = cell_of(p.xy_min.x() - 1e-9, grid_min_.x(), nx_);
    s.x1 = cell_of(p.xy_max.x() + 1e-9, grid_min_.x(), nx_);
    s.y0 = cell_of(p.xy_min.y() - 1e-9, grid_min_.y(), ny_);
    s.y1 = cell_of(p.xy_max.y() + 1e-9, grid_min_.y(), ny_);
    entries +=
        static_cast<std::uint64_t>(s.x1 - s.x0 + 1) * static_cast<std::uint64_t>(s.y1 - s.y0 + 1);
  }
  // A building's elements each cover a few cells; only elements as large as the world itself,
  // many of them, reach this (and its memory: 4 bytes an entry).
  require(entries <= kMaxGridEntries,
          "its " + std::to_string(primitives_.size()) + " solids cover " + std::to_string(entries) +
              " grid cells of " + std::to_string(cell_) + " m (limit " +
              std::to_string(kMaxGridEntries) + "): elements far larger than rooms");
  cell_start_.assign(n_cells + 1, 0);
  for (const Span& s : spans)
    for (int y = s.y0; y <= s.y1; ++y)
      for (int x = s.x0; x <= s.x1; ++x) ++cell_start_[static_cast<std::size_t>(y) * nx_ + x + 1];
  for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.assign(static_cast<std::size_t>(entries), 0);
  std::vector<std::uint32_t> next(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < spans.size(); ++i) {
    const Span& s = spans[i];
    for (int y = s.y0; y <= s.y1; ++y)
      for (int x = s.x0; x <= s.x1; ++x)
        cell_items_[next[static_cast<std::size_t>(y) * nx_ + x]++] = static_cast<std::uint32_t>(i);
  }
}

std::optional<World::PlaneHit> World::floor_or_ceiling_hit(const Eigen::Vector3d& o,
                                                           const Eigen::Vector3d& d,
                                                           const Eigen::Vector3d& inv_d,
                                                           double max_range) const {
  if (d.z() == 0.0) return std::nullopt;
  const bool down = d.z() < 0.0;
  const double h = down ? spec_.floor.height : spec_.ceiling.height;
  const double t = (h - o.z()) * inv_d.z();
  if (!(t > kMinT && t <= max_range)) return std::nullopt;
  const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
  if (!(x >= spec_.footprint_min.x() && x <= spec_.footprint_max.x() &&
        y >= spec_.footprint_min.y() && y <= spec_.footprint_max.y()))
    return std::nullopt;
  return PlaneHit{t, Eigen::Vector3d(0, 0, down ? 1.0 : -1.0),
                  down ? SurfaceKind::floor : SurfaceKind::ceiling};
}

bool World::clip_to_grid(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                         const Eigen::Vector3d& inv_d, double& t_enter, double& t_exit) const {
  const double gx[2] = {grid_min_.x(), grid_min_.x() + nx_ * cell_};
  const double gy[2] = {grid_min_.y(), grid_min_.y() + ny_ * cell_};
  for (int a = 0; a < 2; ++a) {
    const double oa = o[a], da = d[a];
    const double* g = a == 0 ? gx : gy;
    if (da == 0.0) {
      if (!(oa >= g[0] && oa <= g[1])) return false;
    } else {
      double t1 = (g[0] - oa) * inv_d[a], t2 = (g[1] - oa) * inv_d[a];
      if (t1 > t2) std::swap(t1, t2);
      t_enter = std::max(t_enter, t1);
      t_exit = std::min(t_exit, t2);
    }
  }
  return t_enter <= t_exit;
}

int World::nearest_primitive_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                 const Eigen::Vector3d& inv_d, double max_range, double& best_t,
                                 Eigen::Vector3d& best_n) const {
  double t_enter = 0.0, t_exit = std::min(best_t, max_range);
  if (!clip_to_grid(o, d, inv_d, t_enter, t_exit)) return -1;
  int best_prim = -1;
  const double px = o.x() + t_enter * d.x(), py = o.y() + t_enter * d.y();
  int ix = std::clamp(static_cast<int>(std::floor((px - grid_min_.x()) / cell_)), 0, nx_ - 1);
  int iy = std::clamp(static_cast<int>(std::floor((py - grid_min_.y()) / cell_)), 0, ny_ - 1);
  const int step_x = d.x() > 0.0 ? 1 : -1, step_y = d.y() > 0.0 ? 1 : -1;
  double next_x = kInf, next_y = kInf, delta_x = kInf, delta_y = kInf;
  if (d.x() != 0.0) {
    next_x = (grid_min_.x() + (ix + (d.x() > 0.0 ? 1 : 0)) * cell_ - o.x()) * inv_d.x();
    delta_x = cell_ * std::abs(inv_d.x());
  }
  if (d.y() != 0.0) {
    next_y = (grid_min_.y() + (iy + (d.y() > 0.0 ? 1 : 0)) * cell_ - o.y()) * inv_d.y();
    delta_y = cell_ * std::abs(inv_d.y());
  }
  for (;;) {
    const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const std::uint32_t id = cell_items_[k];
      double t;
      Eigen::Vector3d n;
      if (intersect(primitives_[id], o, d, inv_d, std::min(best_t, max_range), t, n)) {
        best_t = t;
        best_n = n;
        best_prim = static_cast<int>(id);
      }
    }
    // A hit inside this cell is nearer than anything in the cells beyond.
    const double cell_exit = std::min(next_x, next_y);
    if (best_t <= cell_exit || cell_exit >= t_exit) break;
    if (next_x < next_y) {
      ix += step_x;
      next_x += delta_x;
      if (ix < 0 || ix >= nx_) break;
    } else {
      iy += step_y;
      next_y += delta_y;
      if (iy < 0 || iy >= ny_) break;
    }
  }
  return best_prim;
}

bool World::on_glazing(int door, const Eigen::Vector3d& point,
                       const Eigen::Vector3d& normal) const {
  const Door& d = spec_.doors[door];
  if (!d.glazed || std::abs(normal.z()) > 0.5) return false;
  if (std::abs(normal.head<2>().dot(d.normal)) < 0.9) return false;  // an edge, not a face
  const Eigen::Vector2d uv((point.head<2>() - d.centre).dot(right_of(d.normal)),
                           point.z() - spec_.floor.height);
  for (int leaf = 0; leaf < d.leaves; ++leaf) {
    const auto [lo, hi] = d.glazing(leaf);
    if ((uv.array() >= lo.array()).all() && (uv.array() <= hi.array()).all()) return true;
  }
  return false;
}

void World::shade_primitive_hit(const Primitive& p, Hit& hit) const {
  hit.reflectivity = p.reflectivity;
  hit.colour = p.colour;
  hit.kind = p.kind;
  hit.element = p.element;
  if (p.kind == SurfaceKind::door_leaf) {
    if (on_glazing(p.element, hit.point, hit.normal)) {
      hit.colour = spec_.doors[p.element].glass.colour;
      hit.reflectivity = spec_.doors[p.element].glass.reflectivity;
    }
    return;
  }
  if (spec_.decals.empty() || p.cylinder ||
      (p.kind != SurfaceKind::wall && p.kind != SurfaceKind::furniture))
    return;
  hit.decal = decal_at(hit.point, hit.normal);
  if (hit.decal >= 0) {
    const Material& m = spec_.decals[hit.decal].material_at(hit.point);
    hit.reflectivity = m.reflectivity;
    hit.colour = m.colour;
  }
}

std::optional<Hit> World::raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                  double max_range) const {
  const Eigen::Vector3d inv_d = d.cwiseInverse();
  double best_t = kInf;
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
  SurfaceKind plane_kind = SurfaceKind::floor;
  // Floor or ceiling first: they bound every ray that leaves the horizontal, and so shorten
  // the walk through the solids.
  if (const auto plane = floor_or_ceiling_hit(o, d, inv_d, max_range)) {
    best_t = plane->distance;
    best_n = plane->normal;
    plane_kind = plane->kind;
  }
  const int best_prim = nearest_primitive_hit(o, d, inv_d, max_range, best_t, best_n);

  if (best_t > max_range) return std::nullopt;
  Hit hit;
  hit.distance = best_t;
  hit.point = o + best_t * d;
  hit.normal = best_n;
  if (best_prim >= 0) {
    shade_primitive_hit(primitives_[best_prim], hit);
  } else {
    const Plane& plane = plane_kind == SurfaceKind::floor ? spec_.floor : spec_.ceiling;
    hit.reflectivity = plane.material.reflectivity;
    hit.colour = plane.material.colour;
    hit.kind = plane_kind;
    hit.element = -1;
  }
  return hit;
}

double World::distance_to_surface(const Eigen::Vector3d& p) const {
  double best =
      std::min(rect_distance(spec_.footprint_min, spec_.footprint_max, spec_.floor.height, p),
               rect_distance(spec_.footprint_min, spec_.footprint_max, spec_.ceiling.height, p));
  for (const Primitive& prim : primitives_) {
    // The footprint rectangle bounds the distance from below: skip far primitives cheaply.
    const double dx = std::max({prim.xy_min.x() - p.x(), 0.0, p.x() - prim.xy_max.x()});
    const double dy = std::max({prim.xy_min.y() - p.y(), 0.0, p.y() - prim.xy_max.y()});
    if (dx * dx + dy * dy >= best * best) continue;
    best = std::min(best, std::abs(signed_distance(prim, p)));
  }
  return best;
}

bool World::inside_any(const Eigen::Vector3d& p) const {
  const int ix = static_cast<int>(std::floor((p.x() - grid_min_.x()) / cell_));
  const int iy = static_cast<int>(std::floor((p.y() - grid_min_.y()) / cell_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return false;
  const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
  for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k)
    if (strictly_inside(primitives_[cell_items_[k]], p)) return true;
  return false;
}

bool World::inside_solid(const Eigen::Vector3d& p) const {
  if (p.z() < spec_.floor.height || p.z() > spec_.ceiling.height) return true;
  return inside_any(p);
}

void World::for_each_surface_sample(double spacing,
                                    const std::function<void(const SurfacePoint&)>& visit) const {
  if (!(spacing > 0.0)) throw std::invalid_argument("sample_surfaces: spacing must be > 0");
  constexpr double kProbe = 0.002;   // a buried surface has solid 2 mm in front of it
  constexpr double kOutside = 1e-3;  // tolerance of the footprint test
  const Eigen::Vector2d& lo = spec_.footprint_min;
  const Eigen::Vector2d& hi = spec_.footprint_max;
  const auto emit = [&](const Eigen::Vector3d& x, const Eigen::Vector3d& n, SurfaceKind kind,
                        int element) {
    if (x.x() < lo.x() - kOutside || x.x() > hi.x() + kOutside || x.y() < lo.y() - kOutside ||
        x.y() > hi.y() + kOutside)
      return;
    if (inside_solid(x + kProbe * n)) return;
    SurfacePoint s;
    s.position = x.cast<float>();
    s.normal = n.cast<float>();
    s.kind = kind;
    s.element = element;
    visit(s);
  };

  // Floor and ceiling over the footprint.
  const Eigen::Vector2d mid = (lo + hi) / 2, half = (hi - lo) / 2;
  for (const bool is_floor : {true, false}) {
    const double z = is_floor ? spec_.floor.height : spec_.ceiling.height;
    const Eigen::Vector3d n(0, 0, is_floor ? 1.0 : -1.0);
    const SurfaceKind kind = is_floor ? SurfaceKind::floor : SurfaceKind::ceiling;
    lattice(half.y(), spacing, [&](double v) {
      lattice(half.x(), spacing,
              [&](double u) { emit(Eigen::Vector3d(mid.x() + u, mid.y() + v, z), n, kind, -1); });
    });
  }

  for (const Primitive& p : primitives_) {
    if (p.cylinder) {
      const double r = p.half.x(), hz = p.half.z();
      const int around = std::max(6, static_cast<int>(std::ceil(2 * M_PI * r / spacing)));
      lattice(hz, spacing, [&](double z) {
        for (int i = 0; i < around; ++i) {
          const double a = (i + 0.5) * 2 * M_PI / around;
          const Eigen::Vector3d n(std::cos(a), std::sin(a), 0.0);
          emit(p.centre + r * n + Eigen::Vector3d(0, 0, z), n, p.kind, p.element);
        }
      });
      const int rings = std::max(1, static_cast<int>(std::ceil(r / spacing)));
      for (const double side : {-1.0, 1.0}) {
        const Eigen::Vector3d n(0, 0, side);
        for (int k = 0; k < rings; ++k) {
          const double rho = (k + 0.5) * r / rings;
          const int count = std::max(1, static_cast<int>(std::ceil(2 * M_PI * rho / spacing)));
          for (int i = 0; i < count; ++i) {
            const double a = (i + 0.5) * 2 * M_PI / count;
            emit(p.centre + Eigen::Vector3d(rho * std::cos(a), rho * std::sin(a), side * hz), n,
                 p.kind, p.element);
          }
        }
      }
      continue;
    }
    const auto to_world = [&](const Eigen::Vector3d& v) {
      return Eigen::Vector3d(p.cos_yaw * v.x() - p.sin_yaw * v.y(),
                             p.sin_yaw * v.x() + p.cos_yaw * v.y(), v.z());
    };
    for (int axis = 0; axis < 3; ++axis) {
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      for (const double side : {-1.0, 1.0}) {
        Eigen::Vector3d n_local = Eigen::Vector3d::Zero();
        n_local[axis] = side;
        const Eigen::Vector3d n = to_world(n_local);
        lattice(p.half[a1], spacing, [&](double u) {
          lattice(p.half[a2], spacing, [&](double v) {
            Eigen::Vector3d local;
            local[axis] = side * p.half[axis];
            local[a1] = u;
            local[a2] = v;
            emit(p.centre + to_world(local), n, p.kind, p.element);
          });
        });
      }
    }
  }
}

std::vector<SurfacePoint> World::sample_surfaces(double spacing) const {
  std::vector<SurfacePoint> out;
  for_each_surface_sample(spacing, [&](const SurfacePoint& s) { out.push_back(s); });
  return out;
}

}  // namespace comap::sim
