#pragma once
// The simulated office floor: floor and ceiling planes over a rectangular footprint, walls
// and furniture as boxes (furniture may also be an upright cylinder: a bin), closed doors set
// into walls, fire extinguishers as upright cylinders, and flat decals (posters, windows) on
// wall faces. Every surface carries a material (colour for cameras, reflectivity for laser
// intensity). The world answers rays (the simulated RoSi, visibility), point-to-surface
// distances and surface samples (map evaluation). World files are read by world_reader.h.
//
// World frame: z up, floor at `floor.height` (0 in the shipped worlds). Angles in the YAML
// are degrees and named `*_deg`; everything else is SI.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace comap::sim {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

struct Material {
  std::string name;
  Rgb colour;
  double reflectivity = 0.5;  // 0..1, diffuse laser remission
};

// A horizontal plane (floor or ceiling) over the world footprint.
struct Plane {
  double height = 0.0;
  Material material;
};

// A wall segment of full height (floor to ceiling unless `height` is given), centred on the
// line from -> to; both ends are extended by thickness / 2 so that walls meeting at a
// corner close.
struct Wall {
  std::string name;
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  double thickness = 0.12;
  double height = 0.0;  // 0: floor to ceiling
  Material material;
};

// A box of furniture (desk, cabinet): footprint centre, size, yaw about z, standing at base.
// Or an upright cylinder (a bin): size = (2 radius, 2 radius, height), yaw unused.
struct Furniture {
  std::string name;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  // along its own x, y, z
  double yaw = 0.0;                                // rad
  double base = 0.0;                               // z of the bottom face
  Material material;
  bool cylinder = false;
};

// A closed door set into a wall: one leaf, or two leaves meeting in the middle (a 4 mm
// gap between them), spanning the wall (1 cm proud of both faces), optionally a frame of two
// jambs and a head (2 cm proud, 6 cm wide), optionally a glazed panel in the upper leaf, and
// a handle on both sides (a lever, a round knob or a vertical pull bar) at `handle_height`.
// The door stands on the floor; `centre` is the middle of its bottom edge on the wall's
// mid-plane; `normal` is the horizontal direction the front (the side meant to be seen,
// usually the corridor) faces.
struct Door {
  enum class HandleShape : std::uint8_t { lever, knob, bar };
  std::string name;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();  // unit
  double width = 0.9;
  double height = 2.0;
  double wall_thickness = 0.12;
  bool handle_right = true;  // handle on the right as seen from the front (single leaf)
  int leaves = 1;            // 1 or 2 (double: handles either side of the meeting edge)
  bool has_frame = true;
  bool glazed = false;  // a glass panel in the upper part of each leaf
  HandleShape handle_shape = HandleShape::lever;
  double handle_height = 1.05;  // above the floor, centre of the handle
  Material leaf;
  Material frame;  // unused without a frame
  Material handle;
  Material glass;  // unused unless glazed

  static constexpr double kLeafProud = 0.01;
  static constexpr double kFrameProud = 0.02;
  static constexpr double kFrameWidth = 0.06;
  static constexpr double kHandleHeight = 1.05;  // the default handle height
  static constexpr double kLeafGap = 0.004;      // between the leaves of a double door

  // The handle's distance from the latch edge of its leaf (metres).
  double handle_inset() const;
  // The glazed panel of leaf `leaf` (0: left as seen from the front) in face coordinates
  // (right of the door's centre, above the floor): min and max corners.
  std::pair<Eigen::Vector2d, Eigen::Vector2d> glazing(int leaf) const;

  // Leaf front face corners in the world frame (floor height added by the caller's world):
  // bottom-left, bottom-right, top-right, top-left as seen from the front.
  std::array<Eigen::Vector3d, 4> corners(double floor_height) const;
  // Middle of the leaf's front face.
  Eigen::Vector3d face_centre(double floor_height) const;
};

// An upright cylinder (a fire extinguisher).
struct Extinguisher {
  std::string name;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // centre of the bottom disc
  double radius = 0.08;
  double height = 0.5;
  Material material;
};

// A flat rectangle on a wall (or furniture) face: a poster or a window. It changes only how
// the face looks (colour, laser reflectivity), not its geometry: rays still stop at the face,
// and Hit::decal names the decal. A window with a frame material has a frame of
// kFrameWidth around it and a cross of glazing bars in the frame's material.
struct Decal {
  enum class Type : std::uint8_t { poster, window };
  std::string name;
  Type type = Type::poster;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();   // on the face
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();  // horizontal, unit, out of the face
  Eigen::Vector2d size = Eigen::Vector2d::Ones();     // width (horizontal), height
  Material material;
  bool has_frame = false;
  Material frame;

  static constexpr double kFrameWidth = 0.05;

  // Horizontal unit vector along the face, to the right as seen from the front.
  Eigen::Vector3d right() const { return {normal.y(), -normal.x(), 0.0}; }
  // Corners: bottom-left, bottom-right, top-right, top-left as seen from the front.
  std::array<Eigen::Vector3d, 4> corners() const;
  // Face coordinates of a point (right of the centre, above the centre), metres.
  Eigen::Vector2d face_coordinates(const Eigen::Vector3d& p) const;
  // True when face coordinates (right, up) fall on the frame or a glazing bar.
  bool on_frame(const Eigen::Vector2d& face_uv) const;
  // True when a surface point with its outward normal lies on the decal (within 2 mm of its
  // plane, facing its way).
  bool covers(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const;
  // The material seen at a covered point (the frame's on the frame, else the decal's).
  const Material& material_at(const Eigen::Vector3d& point) const;
};
const char* to_string(Decal::Type type);
const char* to_string(Door::HandleShape shape);

// Everything a world file says, as plain data; World builds its ray index from it.
struct WorldSpec {
  std::string name;
  Eigen::Vector2d footprint_min = Eigen::Vector2d::Zero();  // floor/ceiling rectangle
  Eigen::Vector2d footprint_max = Eigen::Vector2d::Zero();
  Plane floor;
  Plane ceiling;
  std::vector<Wall> walls;
  std::vector<Furniture> furniture;
  std::vector<Door> doors;
  std::vector<Extinguisher> extinguishers;
  std::vector<Decal> decals;
};

enum class SurfaceKind : std::uint8_t {
  floor,
  ceiling,
  wall,
  furniture,
  door_leaf,
  door_frame,
  door_handle,
  extinguisher,
};
const char* to_string(SurfaceKind kind);

// The first surface a ray meets. `element` indexes the spec's list for the kind (walls,
// furniture, doors for all door parts, extinguishers); -1 for floor and ceiling.
struct Hit {
  double distance = 0.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, outward of the surface hit
  double reflectivity = 0.0;
  Rgb colour;
  SurfaceKind kind = SurfaceKind::floor;
  int element = -1;
  int decal = -1;  // index into spec().decals when the point lies on one (colour is its own)
};

// A point on a visible (not buried) surface, for evaluation.
struct SurfacePoint {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  SurfaceKind kind = SurfaceKind::floor;
  int element = -1;
};

class World {
 public:
  // Throws std::invalid_argument on impossible geometry (non-positive sizes, ceiling not
  // above floor, empty footprint, anything beyond kMaxExtent, a decal not lying flat on a
  // wall or furniture face, solids covering more than kMaxGridEntries cells of the ray grid).
  explicit World(WorldSpec spec);

  // Metres from the origin that every coordinate of a world stays within (World throws
  // otherwise, naming what reaches beyond).
  static constexpr double kMaxExtent = 100'000.0;
  // At most this many (cell, solid) entries in the ray grid (64 MB): beyond, a world is refused.
  static constexpr std::uint64_t kMaxGridEntries = std::uint64_t{1} << 24;

  const WorldSpec& spec() const { return spec_; }

  // The first surface along origin + t * unit_dir with 0 < t <= max_range. Rays starting
  // inside a solid ignore that solid. Costs a 2D grid walk with slab tests per cell.
  std::optional<Hit> raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir,
                             double max_range) const;

  // Exact Euclidean distance from p to the nearest surface of any element (box faces,
  // cylinder, floor and ceiling rectangles), whether p is inside a solid or in free space.
  double distance_to_surface(const Eigen::Vector3d& p) const;

  // True when p lies strictly inside a solid element, below the floor or above the ceiling.
  bool inside_solid(const Eigen::Vector3d& p) const;

  // Samples on a square lattice of about `spacing` metres over every surface inside the
  // footprint, dropping buried parts (faces against another solid, the floor under a wall).
  std::vector<SurfacePoint> sample_surfaces(double spacing) const;
  // The same samples, streamed (a 2 cm sampling of the office is ~2M points).
  void for_each_surface_sample(double spacing,
                               const std::function<void(const SurfacePoint&)>& visit) const;

  // One solid of the ray index: a box (local frame rotated by yaw about z) or an upright
  // cylinder. Built from the spec; exposed only so that World stays a value type.
  struct Primitive {
    bool cylinder = false;
    bool axis_aligned = true;  // box with yaw a multiple of 90 deg (halves swapped)
    SurfaceKind kind = SurfaceKind::wall;
    int element = -1;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // box centre, cylinder mid-axis
    Eigen::Vector3d half = Eigen::Vector3d::Zero();    // box half sizes; cylinder (r, r, h/2)
    double cos_yaw = 1.0, sin_yaw = 0.0;               // local = R(yaw)^T (p - centre)
    Eigen::Vector2d xy_min = Eigen::Vector2d::Zero(), xy_max = Eigen::Vector2d::Zero();
    double reflectivity = 0.5;
    Rgb colour;
  };
  std::size_t num_primitives() const { return primitives_.size(); }
  const std::vector<Primitive>& primitives() const { return primitives_; }

  // The ray's entering hit of one primitive at kMinT < t < t_max, with the outward normal;
  // the test raycast makes per primitive (inv_d = d.cwiseInverse()).
  static bool intersect(const Primitive& primitive, const Eigen::Vector3d& origin,
                        const Eigen::Vector3d& unit_dir, const Eigen::Vector3d& inv_d, double t_max,
                        double& t, Eigen::Vector3d& normal);
  // The decal under a surface point with its outward normal (wall and furniture faces), or -1.
  int decal_at(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const;
  // True when a point of door `door`'s leaf with its outward normal lies on a glazed panel
  // of a leaf face (its colour is then the door's glass).
  bool on_glazing(int door, const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const;

  // The floor (a ray going down) or the ceiling (going up) where the ray meets it over the
  // footprint at kMinT < t <= max_range, with the normal facing the room; the first test
  // raycast makes (inv_d = d.cwiseInverse()).
  struct PlaneHit {
    double distance = 0.0;
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    SurfaceKind kind = SurfaceKind::floor;
  };
  std::optional<PlaneHit> floor_or_ceiling_hit(const Eigen::Vector3d& origin,
                                               const Eigen::Vector3d& unit_dir,
                                               const Eigen::Vector3d& inv_d,
                                               double max_range) const;

 private:
  void add_box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double yaw,
               const Material& material, SurfaceKind kind, int element);
  void add_cylinder(const Eigen::Vector3d& base, double radius, double height,
                    const Material& material, SurfaceKind kind, int element);
  // The solids of each list of the spec, in the spec's order (walls, furniture, doors,
  // extinguishers): primitive ids follow it.
  void add_walls();
  void add_furniture();
  void add_door(std::size_t index);  // leaf, two jambs, head, two handles
  void add_extinguishers();
  // Every solid, the footprint, floor and ceiling lie within kMaxExtent of the origin.
  void check_extent() const;
  void build_grid();
  // Each decal lies flat on a wall or furniture face: rays from 5 cm in front of its centre
  // and of its (1 mm inset) corners meet that face square on, with nothing in between.
  void check_decals_lie_flat() const;
  // The ray's span [t_enter, t_exit] (narrowed in place) inside the grid rectangle; false
  // when it misses the grid.
  bool clip_to_grid(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir,
                    const Eigen::Vector3d& inv_d, double& t_enter, double& t_exit) const;
  // The grid walk (Amanatides-Woo over the cells the ray crosses): the nearest primitive hit
  // before min(best_t, max_range), which then replaces best_t and best_n; its index, or -1.
  int nearest_primitive_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir,
                            const Eigen::Vector3d& inv_d, double max_range, double& best_t,
                            Eigen::Vector3d& best_n) const;
  // The primitive's material, or the decal's where the hit point lies on one.
  void shade_primitive_hit(const Primitive& primitive, Hit& hit) const;
  bool inside_any(const Eigen::Vector3d& p) const;

  WorldSpec spec_;
  std::vector<Primitive> primitives_;
  // Uniform 2D grid over the footprint and every primitive, cells list primitive ids (CSR).
  Eigen::Vector2d grid_min_ = Eigen::Vector2d::Zero();
  double cell_ = 0.5;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> cell_start_;  // nx*ny + 1
  std::vector<std::uint32_t> cell_items_;
};

}  // namespace comap::sim
