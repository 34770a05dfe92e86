#include "world_generator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "random.h"

namespace comap::sim {

const char* to_string(WorldLayout layout) {
  switch (layout) {
    case WorldLayout::corridor:
      return "corridor";
    case WorldLayout::rooms:
      return "rooms";
    case WorldLayout::open:
      return "open";
  }
  return "unknown";
}

namespace world_generator {

struct Paint {
  const char* name;
  Rgb colour;
  double reflectivity;
};

// Door leaf paints: wood tones, whites and greys, colours.
const Paint kLeafPaints[] = {
    {"oak", {186, 140, 90}, 0.45},         {"beech", {205, 168, 118}, 0.50},
    {"walnut", {112, 76, 50}, 0.30},       {"cherry", {150, 80, 55}, 0.35},
    {"maple", {220, 190, 145}, 0.55},      {"teak", {140, 100, 60}, 0.40},
    {"white", {238, 238, 235}, 0.80},      {"off_white", {225, 220, 205}, 0.75},
    {"light_grey", {195, 197, 200}, 0.65}, {"mid_grey", {150, 152, 155}, 0.50},
    {"anthracite", {65, 68, 72}, 0.20},    {"black", {35, 35, 38}, 0.08},
    {"steel_grey", {130, 135, 140}, 0.50}, {"red", {180, 30, 35}, 0.35},
    {"blue", {30, 70, 170}, 0.30},         {"green", {40, 140, 70}, 0.35},
    {"yellow", {220, 190, 40}, 0.60},      {"orange", {215, 110, 35}, 0.50},
    {"teal", {30, 130, 135}, 0.35},        {"purple", {110, 50, 130}, 0.30},
    {"navy", {25, 35, 80}, 0.15},          {"bordeaux", {110, 25, 40}, 0.20},
    {"sky_blue", {120, 170, 210}, 0.55},   {"mint", {150, 200, 170}, 0.60},
    {"olive", {120, 120, 50}, 0.35},
};
const Paint kFramePaints[] = {{"frame_white", {240, 240, 240}, 0.80},
                              {"frame_dark", {60, 60, 60}, 0.20},
                              {"frame_steel", {190, 192, 196}, 0.85}};
const Paint kHandlePaints[] = {{"handle_steel", {200, 200, 205}, 0.90},
                               {"handle_black", {30, 30, 30}, 0.08},
                               {"handle_brass", {180, 150, 70}, 0.70}};
const Paint kGlass[] = {{"door_glass", {205, 222, 242}, 0.10},
                        {"door_glass_tinted", {120, 140, 150}, 0.10}};
const Paint kWallPaints[] = {{"plaster_white", {235, 232, 225}, 0.80},
                             {"plaster_cream", {230, 220, 195}, 0.75},
                             {"plaster_grey", {210, 210, 208}, 0.70},
                             {"plaster_blue", {205, 215, 225}, 0.70},
                             {"plaster_green", {210, 222, 205}, 0.70}};
const Paint kFloors[] = {{"carpet_grey", {80, 85, 95}, 0.25},
                         {"carpet_blue", {55, 65, 95}, 0.20},
                         {"linoleum", {170, 165, 150}, 0.45},
                         {"wood_floor", {160, 120, 80}, 0.40},
                         {"floor_concrete", {150, 150, 145}, 0.50}};
const Paint kReds[] = {{"ext_red", {200, 20, 20}, 0.55},
                       {"ext_red_dark", {170, 15, 20}, 0.50},
                       {"ext_red_bright", {215, 35, 25}, 0.60},
                       {"ext_red_orange", {205, 50, 25}, 0.55}};
const Paint kSigns[] = {{"sign_red", {205, 35, 30}, 0.45}, {"sign_green", {30, 150, 80}, 0.40}};

template <typename T, std::size_t N>
const T& pick(Rng& rng, const T (&list)[N]) {
  return list[std::min<std::size_t>(N - 1, static_cast<std::size_t>(rng.uniform() * N))];
}

double uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform(); }
int integer(Rng& rng, int lo, int hi) {  // lo..hi inclusive
  return std::min(hi, lo + static_cast<int>(rng.uniform() * (hi - lo + 1)));
}
// Centimetre steps keep the files readable.
double cm(double v) { return std::round(v * 100.0) / 100.0; }

// One world's materials: each paint once, its colour jittered per world (a paint mixed at
// another shop), so no two worlds share exact colours.
class Palette {
 public:
  explicit Palette(Rng& rng) : rng_(rng) {}
  Material get(const Paint& p) {
    for (const Material& m : used_)
      if (m.name == p.name) return m;
    Material m;
    m.name = p.name;
    auto jitter = [&](std::uint8_t c) {
      return static_cast<std::uint8_t>(std::clamp(c + integer(rng_, -10, 10), 0, 255));
    };
    m.colour = {jitter(p.colour.r), jitter(p.colour.g), jitter(p.colour.b)};
    m.reflectivity = p.reflectivity;
    used_.push_back(m);
    return m;
  }

 private:
  Rng& rng_;
  std::vector<Material> used_;
};

// A wall face: the stretch along the wall (0 at `from`) and what already takes part of it.
struct Face {
  int wall = -1;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // on the face, at the wall's `from`
  Eigen::Vector2d along = Eigen::Vector2d::UnitX();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitY();
  double length = 0.0;
  bool usable = true;  // false: outside the footprint (the outer walls' outside faces)
  std::vector<std::pair<double, double>> taken;

  bool is_free(double lo, double hi) const {
    if (lo < 0.0 || hi > length) return false;
    for (const auto& [a, b] : taken)
      if (lo < b && hi > a) return false;
    return true;
  }
  Eigen::Vector2d at(double s) const { return origin + s * along; }
};

class Builder {
 public:
  Builder(std::uint64_t seed, WorldSpec& spec)
      : rng_(derive_seed(seed, 0x90e1d)), palette_(rng_), s_(spec) {}

  Rng& rng() { return rng_; }
  Palette& palette() { return palette_; }

  void wall(const std::string& name, Eigen::Vector2d from, Eigen::Vector2d to, double thickness,
            const Material& m, int preferred_side = 0) {
    Wall w;
    w.name = name;
    w.from = from;
    w.to = to;
    w.thickness = thickness;
    w.material = m;
    s_.walls.push_back(w);
    preferred_.push_back(preferred_side);
  }

  // Faces of every wall, with the stretches other walls meet (plus 0.3 m) taken.
  void build_faces() {
    faces_.clear();
    for (std::size_t i = 0; i < s_.walls.size(); ++i) {
      const Wall& w = s_.walls[i];
      const Eigen::Vector2d along = (w.to - w.from).normalized();
      for (const double side : {1.0, -1.0}) {
        Face f;
        f.wall = static_cast<int>(i);
        f.along = along;
        f.normal = side * Eigen::Vector2d(-along.y(), along.x());
        f.origin = w.from + f.normal * (w.thickness / 2);
        f.length = (w.to - w.from).norm();
        const Eigen::Vector2d probe = f.at(f.length / 2) + 0.05 * f.normal;
        f.usable = (probe.array() > s_.footprint_min.array()).all() &&
                   (probe.array() < s_.footprint_max.array()).all();
        for (std::size_t j = 0; j < s_.walls.size(); ++j) {
          if (j == i) continue;
          const Wall& o = s_.walls[j];
          // The other wall's rectangle (ends extended), in this face's coordinates.
          const Eigen::Vector2d oa = (o.to - o.from).normalized();
          const Eigen::Vector2d a = o.from - oa * (o.thickness / 2);
          const Eigen::Vector2d b = o.to + oa * (o.thickness / 2);
          const Eigen::Vector2d on(-oa.y(), oa.x());
          double s_lo = 1e9, s_hi = -1e9, n_lo = 1e9, n_hi = -1e9;
          for (const Eigen::Vector2d& p : {a, b})
            for (const double k : {-1.0, 1.0}) {
              const Eigen::Vector2d q = p + k * on * (o.thickness / 2) - f.origin;
              s_lo = std::min(s_lo, q.dot(f.along));
              s_hi = std::max(s_hi, q.dot(f.along));
              n_lo = std::min(n_lo, q.dot(f.normal));
              n_hi = std::max(n_hi, q.dot(f.normal));
            }
          if (n_hi < -1e-6 || n_lo > 0.3) continue;  // not against this face
          f.taken.push_back({s_lo - 0.3, s_hi + 0.3});
        }
        faces_.push_back(f);
      }
    }
  }

  // A random free stretch of `width` (plus `margin` each side) on a usable face; the face
  // index and the stretch's centre along it, or false. `need_both`: the wall's other face
  // must be free there too (a door), where that face is usable.
  bool find_spot(double width, double margin, bool need_both, int& face, double& centre,
                 const std::vector<int>& candidates = {}) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const int fi = candidates.empty()
                         ? integer(rng_, 0, static_cast<int>(faces_.size()) - 1)
                         : candidates[integer(rng_, 0, static_cast<int>(candidates.size()) - 1)];
      const Face& f = faces_[fi];
      if (!f.usable || f.length < width + 2 * margin) continue;
      const double c = cm(uniform(rng_, width / 2 + margin, f.length - width / 2 - margin));
      const double lo = c - width / 2 - margin, hi = c + width / 2 + margin;
      if (!f.is_free(lo, hi)) continue;
      if (need_both) {
        const Face& other = faces_[fi ^ 1];  // same `from`, same coordinates along
        if (other.usable && !other.is_free(lo, hi)) continue;
      }
      face = fi;
      centre = c;
      return true;
    }
    return false;
  }
  void take(int face, double lo, double hi, bool both) {
    faces_[face].taken.push_back({lo, hi});
    if (both) faces_[face ^ 1].taken.push_back({lo, hi});
  }

  // Faces of one wall, preferred side first (for a door's front).
  std::vector<Face>& faces() { return faces_; }
  int preferred(int wall) const { return preferred_[wall]; }

 private:
  Rng rng_;
  Palette palette_;
  WorldSpec& s_;
  std::vector<int> preferred_;
  std::vector<Face> faces_;
};

}  // namespace world_generator

WorldLayout generated_layout(std::uint64_t seed) {
  Rng rng(derive_seed(seed, 0x1a70));
  const double u = rng.uniform();
  return u < 0.45 ? WorldLayout::corridor : u < 0.75 ? WorldLayout::rooms : WorldLayout::open;
}

WorldSpec generate_world(std::uint64_t seed) {
  using namespace world_generator;
  const WorldLayout layout = generated_layout(seed);
  WorldSpec s;
  s.name = "generated-" + std::to_string(seed) + "-" + to_string(layout);
  Builder b(seed, s);
  Rng& rng = b.rng();
  Palette& paint = b.palette();

  const double W = cm(uniform(rng, 12.0, 30.0)), D = cm(uniform(rng, 10.0, std::min(20.0, W)));
  const double storey = cm(uniform(rng, 2.5, 3.2));
  s.footprint_min = Eigen::Vector2d::Zero();
  s.footprint_max = Eigen::Vector2d(W, D);
  s.floor.height = 0.0;
  s.floor.material = paint.get(pick(rng, kFloors));
  s.ceiling.height = storey;
  s.ceiling.material = paint.get({"ceiling_tile", {245, 245, 240}, 0.85});
  const Material outer = paint.get({"concrete", {190, 190, 185}, 0.60});
  const Material inner = paint.get(pick(rng, kWallPaints));

  // Outer walls, 0.2 m, their inside faces on the footprint.
  b.wall("south", {-0.1, -0.1}, {W + 0.1, -0.1}, 0.2, outer, 1);
  b.wall("north", {W + 0.1, D + 0.1}, {-0.1, D + 0.1}, 0.2, outer, 1);
  b.wall("west", {-0.1, D + 0.1}, {-0.1, -0.1}, 0.2, outer, 1);
  b.wall("east", {W + 0.1, -0.1}, {W + 0.1, D + 0.1}, 0.2, outer, 1);
  constexpr double t = 0.12;
  std::vector<int> door_walls;  // interior walls that take doors
  auto add_inner = [&](const std::string& name, Eigen::Vector2d from, Eigen::Vector2d to,
                       int preferred) {
    door_walls.push_back(static_cast<int>(s.walls.size()));
    b.wall(name, from, to, t, inner, preferred);
  };
  int rooms = 0;
  if (layout == WorldLayout::corridor) {
    const double cw = cm(uniform(rng, 1.6, 2.6));
    const double yc = cm(uniform(rng, 0.35 * D, 0.65 * D));
    const double ys = yc - cw / 2 - t / 2, yn = yc + cw / 2 + t / 2;
    // Corridor walls run west to east; the corridor lies to the left of the south one.
    add_inner("corridor-south", {0.0, ys}, {W, ys}, 1);
    add_inner("corridor-north", {W, yn}, {0.0, yn}, 1);
    for (const double side : {-1.0, 1.0}) {
      double x = cm(uniform(rng, 3.5, 7.0));
      int k = 0;
      while (x < W - 3.0) {
        const std::string name =
            std::string(side < 0 ? "partition-s" : "partition-n") + std::to_string(++k);
        if (side < 0)
          b.wall(name, {x, 0.0}, {x, ys - t / 2}, t, inner, 0);
        else
          b.wall(name, {x, yn + t / 2}, {x, D}, t, inner, 0);
        ++rooms;
        x = cm(x + uniform(rng, 3.5, 7.0));
      }
      ++rooms;
    }
  } else if (layout == WorldLayout::rooms) {
    const int nx = integer(rng, 2, 3);
    for (int i = 1; i < nx; ++i) {
      const double x = cm(W * i / nx + uniform(rng, -1.0, 1.0));
      add_inner("partition-x" + std::to_string(i), {x, 0.0}, {x, D}, 0);
    }
    const double y = cm(D / 2 + uniform(rng, -1.0, 1.0));
    add_inner("partition-y", {0.0, y}, {W, y}, 0);
    rooms = 2 * nx;
  } else {
    const int n = integer(rng, 1, 2);
    for (int i = 0; i < n; ++i) {
      const double a = cm(uniform(rng, 3.5, std::min(7.0, W / 3))),
                   c = cm(uniform(rng, 3.0, std::min(6.0, D / 2)));
      // Room i in the south-west (i = 0) or north-east (i = 1) corner; its walls face out.
      if (i == 0) {
        add_inner("room1-east", {a, 0.0}, {a, c}, -1);  // fronts face out of the room
        add_inner("room1-north", {a, c}, {0.0, c}, -1);
      } else {
        add_inner("room2-west", {W - a, D}, {W - a, D - c}, -1);
        add_inner("room2-south", {W - a, D - c}, {W, D - c}, -1);
      }
      ++rooms;
    }
    ++rooms;
  }
  b.build_faces();
  auto& faces = b.faces();

  // Doors: about one per room in the interior walls, and one or two exits in outer walls.
  std::vector<int> inner_faces, outer_faces;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const int w = faces[i].wall;
    const bool is_door_wall =
        std::find(door_walls.begin(), door_walls.end(), w) != door_walls.end();
    if (is_door_wall) inner_faces.push_back(static_cast<int>(i));
    if (w < 4 && faces[i].usable) outer_faces.push_back(static_cast<int>(i));
  }
  const int n_doors = std::max(3, rooms + integer(rng, -1, 1));
  const int n_exits = integer(rng, 1, 2);
  for (int k = 0; k < n_doors + n_exits; ++k) {
    const bool exit = k >= n_doors;
    Door d;
    d.leaves = rng.uniform() < 0.2 ? 2 : 1;
    d.width = cm(d.leaves == 2 ? uniform(rng, 1.1, 1.25) : uniform(rng, 0.75, 1.05));
    d.height = cm(std::min(uniform(rng, 1.95, 2.25), storey - Door::kFrameWidth - 0.05));
    d.has_frame = rng.uniform() < 0.7;
    d.glazed = rng.uniform() < 0.25;
    const double u = rng.uniform();
    d.handle_shape = u < 0.6   ? Door::HandleShape::lever
                     : u < 0.8 ? Door::HandleShape::knob
                               : Door::HandleShape::bar;
    d.handle_height = cm(uniform(rng, 0.9, 1.1));
    d.handle_right = rng.uniform() < 0.5;
    d.leaf = paint.get(pick(rng, kLeafPaints));
    if (d.has_frame) d.frame = rng.uniform() < 0.2 ? d.leaf : paint.get(pick(rng, kFramePaints));
    d.handle = paint.get(pick(rng, kHandlePaints));
    if (d.glazed) d.glass = paint.get(pick(rng, kGlass));
    const double span = d.width + 2 * Door::kFrameWidth;
    int fi = -1;
    double c = 0.0;
    if (!b.find_spot(span, 0.25, true, fi, c, exit ? outer_faces : inner_faces)) continue;
    const Face& f = faces[fi];
    const Wall& w = s.walls[f.wall];
    // The front faces the wall's preferred side when it has one (the corridor), else this face.
    int side = b.preferred(f.wall);
    const Eigen::Vector2d left(-f.along.y(), f.along.x());
    Eigen::Vector2d normal = f.normal;
    if (side != 0 && !exit) normal = static_cast<double>(side) * left;
    if (!exit && side == 0 && rng.uniform() < 0.5 && faces[fi ^ 1].usable) normal = -f.normal;
    d.normal = normal;
    d.centre = f.at(c) - f.normal * (w.thickness / 2);
    d.wall_thickness = w.thickness;
    d.name = (exit ? "exit-" : "door-") + std::to_string(s.doors.size() + 1);
    b.take(fi, c - span / 2 - 0.25, c + span / 2 + 0.25, true);
    s.doors.push_back(d);
  }

  // Fire extinguishers: on the floor against a wall, or hung with the bottom at 0.6-1.2 m.
  std::vector<int> usable;
  for (std::size_t i = 0; i < faces.size(); ++i)
    if (faces[i].usable) usable.push_back(static_cast<int>(i));
  const int n_ext = integer(rng, 2, 5);
  for (int k = 0; k < n_ext; ++k) {
    Extinguisher x;
    x.radius = cm(uniform(rng, 0.06, 0.10));
    x.height = cm(uniform(rng, 0.35, 0.70));
    x.material = paint.get(pick(rng, kReds));
    const bool hung = rng.uniform() < 0.65;
    const double bottom = hung ? cm(uniform(rng, 0.6, 1.2)) : 0.0;
    int fi = -1;
    double c = 0.0;
    if (!b.find_spot(2 * x.radius, 0.2, false, fi, c, usable)) continue;
    const Face& f = faces[fi];
    const Eigen::Vector2d xy = f.at(c) + f.normal * (x.radius + (hung ? 0.02 : 0.03));
    x.base = Eigen::Vector3d(xy.x(), xy.y(), bottom);
    x.name = "ext-" + std::to_string(s.extinguishers.size() + 1);
    b.take(fi, c - x.radius - 0.2, c + x.radius + 0.2, false);
    s.extinguishers.push_back(x);
    if (hung && rng.uniform() < 0.5 && bottom + x.height + 0.45 < storey) {
      Decal sign;
      sign.name = "sign-" + x.name;
      sign.type = Decal::Type::poster;
      const Eigen::Vector2d p = f.at(c);
      sign.centre = Eigen::Vector3d(p.x(), p.y(), bottom + x.height + 0.25);
      sign.normal = f.normal;
      sign.size = Eigen::Vector2d(0.2, 0.25);
      sign.material = paint.get(pick(rng, kSigns));
      s.decals.push_back(sign);
    }
  }

  // Distractors against walls: cabinets and lockers (some door-sized, in door paints), bins.
  const int n_cab = integer(rng, 2, 6);
  for (int k = 0; k < n_cab; ++k) {
    Furniture f;
    const bool locker = rng.uniform() < 0.35;
    f.size = locker ? Eigen::Vector3d(cm(uniform(rng, 0.6, 0.95)), cm(uniform(rng, 0.4, 0.5)),
                                      cm(uniform(rng, 1.8, 2.1)))
                    : Eigen::Vector3d(cm(uniform(rng, 0.4, 1.2)), cm(uniform(rng, 0.35, 0.6)),
                                      cm(uniform(rng, 0.8, 2.0)));
    f.size.z() = std::min(f.size.z(), storey - 0.1);
    f.material = rng.uniform() < 0.5 ? paint.get(pick(rng, kLeafPaints))
                                     : paint.get({"cabinet_grey", {130, 135, 140}, 0.5});
    int fi = -1;
    double c = 0.0;
    if (!b.find_spot(f.size.x(), 0.1, false, fi, c, usable)) continue;
    const Face& face = faces[fi];
    f.centre = face.at(c) + face.normal * (f.size.y() / 2 + 0.01);
    f.yaw = std::atan2(face.along.y(), face.along.x());
    f.base = 0.0;
    f.name = (locker ? "locker-" : "cabinet-") + std::to_string(s.furniture.size() + 1);
    b.take(fi, c - f.size.x() / 2 - 0.1, c + f.size.x() / 2 + 0.1, false);
    s.furniture.push_back(f);
  }
  const int n_bins = integer(rng, 1, 3);
  for (int k = 0; k < n_bins; ++k) {
    Furniture f;
    f.cylinder = true;
    const double r = cm(uniform(rng, 0.12, 0.2));
    f.size = Eigen::Vector3d(2 * r, 2 * r, cm(uniform(rng, 0.3, 0.6)));
    f.material = rng.uniform() < 0.5 ? paint.get({"bin_red", {190, 30, 28}, 0.45})
                                     : paint.get({"bin_black", {40, 40, 42}, 0.1});
    int fi = -1;
    double c = 0.0;
    if (!b.find_spot(2 * r, 0.1, false, fi, c, usable)) continue;
    const Face& face = faces[fi];
    f.centre = face.at(c) + face.normal * (r + 0.03);
    f.name = "bin-" + std::to_string(s.furniture.size() + 1);
    b.take(fi, c - r - 0.1, c + r + 0.1, false);
    s.furniture.push_back(f);
  }
  // Desks standing free, away from walls, doors and extinguishers.
  const int n_desks = integer(rng, 0, 4);
  for (int k = 0, attempt = 0; k < n_desks && attempt < 200; ++attempt) {
    const Eigen::Vector2d c(cm(uniform(rng, 1.5, W - 1.5)), cm(uniform(rng, 1.5, D - 1.5)));
    bool clear = true;
    for (const Wall& w : s.walls) {
      const Eigen::Vector2d ab = w.to - w.from;
      const double tt = std::clamp((c - w.from).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      if ((w.from + tt * ab - c).norm() < 1.4) clear = false;
    }
    for (const Door& d : s.doors)
      if ((d.centre - c).norm() < 2.5) clear = false;
    for (const Extinguisher& x : s.extinguishers)
      if ((x.base.head<2>() - c).norm() < 2.0) clear = false;
    if (!clear) continue;
    Furniture f;
    f.name = "desk-" + std::to_string(s.furniture.size() + 1);
    f.centre = c;
    f.size = Eigen::Vector3d(1.6, 0.8, 0.75);
    f.yaw = rng.uniform() < 0.5 ? 0.0 : M_PI / 2;
    f.material = paint.get(rng.uniform() < 0.5 ? Paint{"laminate", {225, 225, 220}, 0.7}
                                               : Paint{"desk_wood", {150, 110, 70}, 0.45});
    s.furniture.push_back(f);
    ++k;
  }

  // Posters on free wall stretches (door and extinguisher colours among them), windows in the
  // outer walls.
  const int n_posters = integer(rng, 2, 6);
  for (int k = 0; k < n_posters; ++k) {
    Decal d;
    d.type = Decal::Type::poster;
    d.size = Eigen::Vector2d(cm(uniform(rng, 0.4, 1.0)), cm(uniform(rng, 0.5, 1.2)));
    d.material =
        rng.uniform() < 0.3 ? paint.get(pick(rng, kReds)) : paint.get(pick(rng, kLeafPaints));
    int fi = -1;
    double c = 0.0;
    if (!b.find_spot(d.size.x(), 0.1, false, fi, c, usable)) continue;
    const Face& f = faces[fi];
    const Eigen::Vector2d p = f.at(c);
    d.centre = Eigen::Vector3d(p.x(), p.y(), cm(uniform(rng, 1.2, std::min(1.7, storey - 0.7))));
    d.normal = f.normal;
    d.name = "poster-" + std::to_string(s.decals.size() + 1);
    b.take(fi, c - d.size.x() / 2 - 0.1, c + d.size.x() / 2 + 0.1, false);
    s.decals.push_back(d);
  }
  const int n_windows = integer(rng, 2, 6);
  for (int k = 0; k < n_windows; ++k) {
    Decal d;
    d.type = Decal::Type::window;
    d.size = Eigen::Vector2d(cm(uniform(rng, 1.0, 1.8)), cm(uniform(rng, 1.0, 1.4)));
    d.material = paint.get({"glass", {205, 222, 242}, 0.10});
    d.has_frame = true;
    d.frame = paint.get(pick(rng, kFramePaints));
    int fi = -1;
    double c = 0.0;
    if (!b.find_spot(d.size.x(), 0.1, false, fi, c, outer_faces)) continue;
    const Face& f = faces[fi];
    const Eigen::Vector2d p = f.at(c);
    d.centre = Eigen::Vector3d(p.x(), p.y(), cm(std::min(1.5, storey - 0.2 - d.size.y() / 2)));
    d.normal = f.normal;
    d.name = "window-" + std::to_string(s.decals.size() + 1);
    b.take(fi, c - d.size.x() / 2 - 0.1, c + d.size.x() / 2 + 0.1, false);
    s.decals.push_back(d);
  }
  return s;
}

}  // namespace comap::sim
