#include "camera_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "random.h"

namespace comap::sim {

const char* to_string(Lighting lighting) {
  switch (lighting) {
    case Lighting::day:
      return "day";
    case Lighting::night:
      return "night";
  }
  return "unknown";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kTile = 16;           // screen tiles of 16 x 16 pixels bin the primitives
constexpr double kNear = 1e-3;      // near plane for the screen bounds, metres
constexpr double kSkirting = 0.08;  // height of the dark skirting board along walls

// ---------------------------------------------------------------------------------------
// Procedural, world-anchored noise (both cameras of a pair see the same texture).

inline std::uint32_t hash3(std::int32_t x, std::int32_t y, std::int32_t z) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343u ^
                    static_cast<std::uint32_t>(y) * 0xd8163841u ^
                    static_cast<std::uint32_t>(z) * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}
inline double signed_unit(std::uint32_t h) { return h * (2.0 / 4294967295.0) - 1.0; }
inline std::int32_t ifloor(double v) { return static_cast<std::int32_t>(std::floor(v)); }

// Nearest-cell noise in [-1, 1] of a 3D point on cells of 1 / inv_scale metres.
inline double speckle(const Eigen::Vector3d& p, double inv_scale) {
  return signed_unit(
      hash3(ifloor(p.x() * inv_scale), ifloor(p.y() * inv_scale), ifloor(p.z() * inv_scale)));
}

// Smooth value noise in [-1, 1] on 2D face coordinates, lattice 1 / inv_scale metres.
inline double value_noise(double a, double b, double inv_scale, std::int32_t salt) {
  const double x = a * inv_scale, y = b * inv_scale;
  const std::int32_t ix = ifloor(x), iy = ifloor(y);
  double fx = x - ix, fy = y - iy;
  fx = fx * fx * (3.0 - 2.0 * fx);
  fy = fy * fy * (3.0 - 2.0 * fy);
  const double v00 = signed_unit(hash3(ix, iy, salt)), v10 = signed_unit(hash3(ix + 1, iy, salt));
  const double v01 = signed_unit(hash3(ix, iy + 1, salt));
  const double v11 = signed_unit(hash3(ix + 1, iy + 1, salt));
  return (v00 + (v10 - v00) * fx) + ((v01 + (v11 - v01) * fx) - (v00 + (v10 - v00) * fx)) * fy;
}

// Face coordinates of a point on a surface with normal n: the two world axes most parallel
// to the face.
inline Eigen::Vector2d face_uv(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  if (std::abs(n.z()) > 0.7) return {p.x(), p.y()};
  if (std::abs(n.x()) > std::abs(n.y())) return {p.y(), p.z()};
  return {p.x(), p.z()};
}

// ---------------------------------------------------------------------------------------
// The primitives a view can see, binned into screen tiles and sorted near to far.

struct TileItem {
  double t_min;  // lower bound of any hit distance (distance to the bounding box)
  std::uint32_t prim;
};

struct TraceHit {
  double t = kInf;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  int prim = -1;  // -1: floor or ceiling (plane_kind)
  SurfaceKind plane_kind = SurfaceKind::floor;
};

class Scene {
 public:
  Scene(const World& world, const camera::PinholeCamera& camera,
        const Eigen::Isometry3d& T_world_camera, double max_range)
      : world_(world),
        spec_(world.spec()),
        prims_(world.primitives()),
        camera_(camera),
        origin_(T_world_camera.translation()),
        R_(T_world_camera.linear()),
        max_range_(max_range) {
    xs_.resize(camera.width);
    ys_.resize(camera.height);
    for (int c = 0; c < camera.width; ++c) xs_[c] = (c - camera.cx) / camera.fx;
    for (int r = 0; r < camera.height; ++r) ys_[r] = (r - camera.cy) / camera.fy;
    tiles_x_ = (camera.width + kTile - 1) / kTile;
    tiles_y_ = (camera.height + kTile - 1) / kTile;
    bin_primitives();
  }

  int width() const { return camera_.width; }
  int height() const { return camera_.height; }
  const Eigen::Vector3d& origin() const { return origin_; }

  // Unit ray of a pixel in the camera and in the world frame.
  Eigen::Vector3d camera_ray(int col, int row) const {
    return Eigen::Vector3d(xs_[col], ys_[row], 1.0).normalized();
  }
  Eigen::Vector3d world_ray(const Eigen::Vector3d& d_camera) const { return R_ * d_camera; }

  // The first surface along the pixel's ray within max_range, as World::raycast finds it.
  bool trace(int col, int row, const Eigen::Vector3d& d, TraceHit& out) const {
    const Eigen::Vector3d inv_d = d.cwiseInverse();
    double best_t = kInf;
    // Floor or ceiling first, as World::raycast.
    if (const auto plane = world_.floor_or_ceiling_hit(origin_, d, inv_d, max_range_)) {
      best_t = plane->distance;
      out.normal = plane->normal;
      out.plane_kind = plane->kind;
    }
    int best_prim = -1;
    const std::size_t tile = static_cast<std::size_t>(row / kTile) * tiles_x_ + col / kTile;
    for (std::uint32_t k = tile_start_[tile]; k < tile_start_[tile + 1]; ++k) {
      const TileItem& item = items_[k];
      if (item.t_min >= best_t) break;
      double t;
      Eigen::Vector3d n;
      if (World::intersect(prims_[item.prim], origin_, d, inv_d, std::min(best_t, max_range_), t,
                           n)) {
        best_t = t;
        out.normal = n;
        best_prim = static_cast<int>(item.prim);
      }
    }
    if (best_t > max_range_) return false;
    out.t = best_t;
    out.prim = best_prim;
    return true;
  }

  // Decals facing the camera within range: the only ones a pixel may land on.
  struct ViewDecal {
    int index;
    SurfaceKind host_kind;  // the wall or furniture it lies on
    int host_element;
  };
  const std::vector<ViewDecal>& decals() const { return decals_; }

 private:
  void bin_primitives() {
    const Eigen::Matrix3d Rt = R_.transpose();
    std::vector<std::vector<TileItem>> tiles(static_cast<std::size_t>(tiles_x_) * tiles_y_);
    for (std::size_t i = 0; i < prims_.size(); ++i) {
      const World::Primitive& p = prims_[i];
      const Eigen::Vector3d lo(p.xy_min.x(), p.xy_min.y(), p.centre.z() - p.half.z());
      const Eigen::Vector3d hi(p.xy_max.x(), p.xy_max.y(), p.centre.z() + p.half.z());
      const double t_min = (lo - origin_).cwiseMax(origin_ - hi).cwiseMax(0.0).norm();
      if (t_min > max_range_) continue;
      // The solid's eight corners (a cylinder: of its bounding box), camera frame.
      std::array<Eigen::Vector3d, 8> corners;
      for (int k = 0; k < 8; ++k) {
        Eigen::Vector3d w;
        if (p.cylinder) {
          w = Eigen::Vector3d((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                              (k & 4) ? hi.z() : lo.z());
        } else {
          const double lx = (k & 1) ? p.half.x() : -p.half.x();
          const double ly = (k & 2) ? p.half.y() : -p.half.y();
          const double lz = (k & 4) ? p.half.z() : -p.half.z();
          w = p.centre +
              Eigen::Vector3d(p.cos_yaw * lx - p.sin_yaw * ly, p.sin_yaw * lx + p.cos_yaw * ly, lz);
        }
        corners[k] = Rt * (w - origin_);
      }
      // Screen bounds of the box clipped to the near plane: its front corners and the points
      // where its edges cross the plane.
      double u0 = kInf, u1 = -kInf, v0 = kInf, v1 = -kInf;
      const auto extend = [&](const Eigen::Vector3d& q) {
        const double u = camera_.fx * q.x() / q.z() + camera_.cx;
        const double v = camera_.fy * q.y() / q.z() + camera_.cy;
        u0 = std::min(u0, u);
        u1 = std::max(u1, u);
        v0 = std::min(v0, v);
        v1 = std::max(v1, v);
      };
      for (int k = 0; k < 8; ++k) {
        if (corners[k].z() > kNear) extend(corners[k]);
        for (int axis = 0; axis < 3; ++axis) {
          const int j = k ^ (1 << axis);
          if (j < k) continue;
          const double za = corners[k].z(), zb = corners[j].z();
          if ((za > kNear) == (zb > kNear)) continue;
          const double s = (kNear - za) / (zb - za);
          Eigen::Vector3d q = corners[k] + s * (corners[j] - corners[k]);
          q.z() = kNear;
          extend(q);
        }
      }
      if (!(u0 <= u1)) continue;  // entirely behind the camera
      const double w = camera_.width, h = camera_.height;
      if (u1 < -1.0 || v1 < -1.0 || u0 > w || v0 > h) continue;
      const int c0 =
          std::clamp(static_cast<int>(std::floor(std::max(u0, -1.0))) - 1, 0, camera_.width - 1);
      const int c1 =
          std::clamp(static_cast<int>(std::ceil(std::min(u1, w))) + 1, 0, camera_.width - 1);
      const int r0 =
          std::clamp(static_cast<int>(std::floor(std::max(v0, -1.0))) - 1, 0, camera_.height - 1);
      const int r1 =
          std::clamp(static_cast<int>(std::ceil(std::min(v1, h))) + 1, 0, camera_.height - 1);
      for (int ty = r0 / kTile; ty <= r1 / kTile; ++ty)
        for (int tx = c0 / kTile; tx <= c1 / kTile; ++tx)
          tiles[static_cast<std::size_t>(ty) * tiles_x_ + tx].push_back(
              {t_min, static_cast<std::uint32_t>(i)});
    }
    tile_start_.assign(tiles.size() + 1, 0);
    items_.clear();
    for (std::size_t t = 0; t < tiles.size(); ++t) {
      std::sort(tiles[t].begin(), tiles[t].end(), [](const TileItem& a, const TileItem& b) {
        return a.t_min < b.t_min || (a.t_min == b.t_min && a.prim < b.prim);
      });
      tile_start_[t] = static_cast<std::uint32_t>(items_.size());
      items_.insert(items_.end(), tiles[t].begin(), tiles[t].end());
    }
    tile_start_.back() = static_cast<std::uint32_t>(items_.size());

    for (std::size_t i = 0; i < spec_.decals.size(); ++i) {
      const Decal& d = spec_.decals[i];
      const Eigen::Vector3d rel = origin_ - d.centre;
      if (rel.x() * d.normal.x() + rel.y() * d.normal.y() <= 0.0) continue;  // seen from behind
      if (rel.norm() > max_range_ + d.size.norm()) continue;
      // The face it lies on (the world checked that there is one).
      const Eigen::Vector3d n(d.normal.x(), d.normal.y(), 0.0);
      const auto host = world_.raycast(d.centre + 0.05 * n, -n, 0.1);
      if (!host) continue;
      decals_.push_back({static_cast<int>(i), host->kind, host->element});
    }
  }

  const World& world_;
  const WorldSpec& spec_;
  const std::vector<World::Primitive>& prims_;
  camera::PinholeCamera camera_;
  Eigen::Vector3d origin_;
  Eigen::Matrix3d R_;
  double max_range_;
  std::vector<double> xs_, ys_;
  int tiles_x_ = 1, tiles_y_ = 1;
  std::vector<std::uint32_t> tile_start_;
  std::vector<TileItem> items_;
  std::vector<ViewDecal> decals_;
};

// ---------------------------------------------------------------------------------------
// Lighting: ceiling lamp panels on a regular grid over the footprint.

class Lights {
 public:
  static constexpr double kPanelHalf = 0.3;  // 0.6 m square panels
  static constexpr double kSpacing = 3.5;    // target lamp spacing, metres
  static constexpr double kCell = 0.1;       // night visibility grid

  Lights(const World& world, Lighting lighting)
      : spec_(world.spec()), night_(lighting == Lighting::night) {
    const Eigen::Vector2d size = spec_.footprint_max - spec_.footprint_min;
    nx_ = std::max(1, static_cast<int>(std::lround(size.x() / kSpacing)));
    ny_ = std::max(1, static_cast<int>(std::lround(size.y() / kSpacing)));
    step_ = Eigen::Vector2d(size.x() / nx_, size.y() / ny_);
    z_ = spec_.ceiling.height - 1e-3;
    state_.assign(static_cast<std::size_t>(nx_) * ny_, 0);
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const Eigen::Vector2d c = centre(i, j);
        // A panel over a wall or a tall cabinet does not exist.
        if (world.inside_solid({c.x(), c.y(), z_ - 0.01})) continue;
        // At night every other panel is lit (at most 64, the width of a visibility mask).
        const bool lit_at_night = (i + j) % 2 == 0 && night_lamps_.size() < 64;
        state_[static_cast<std::size_t>(j) * nx_ + i] = lit_at_night ? 2 : 1;
        if (lit_at_night) night_lamps_.push_back(Eigen::Vector3d(c.x(), c.y(), z_ - 0.02));
      }
    if (night_) {
      // Full-height walls stop lamp light (2D: a lamp lights the room it hangs in).
      const double storey = spec_.ceiling.height - spec_.floor.height;
      for (const Wall& w : spec_.walls) {
        if (w.height > 0.0 && w.height < storey - 1e-6) continue;
        const Eigen::Vector2d along = (w.to - w.from).normalized() * (w.thickness / 2);
        walls_.push_back({w.from - along, w.to + along});
      }
      gx_ = std::max(1, static_cast<int>(std::ceil(size.x() / kCell)));
      gy_ = std::max(1, static_cast<int>(std::ceil(size.y() / kCell)));
      masks_.assign(static_cast<std::size_t>(gx_) * gy_, 0);
      known_.assign(masks_.size(), 0);
    }
  }

  bool night() const { return night_; }

  // 0: no panel at this ceiling point; 1: a panel, off; 2: a panel, on.
  int panel_at(double x, double y) const {
    const int i = static_cast<int>(std::floor((x - spec_.footprint_min.x()) / step_.x()));
    const int j = static_cast<int>(std::floor((y - spec_.footprint_min.y()) / step_.y()));
    if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return 0;
    const Eigen::Vector2d c = centre(i, j);
    if (std::abs(x - c.x()) > kPanelHalf || std::abs(y - c.y()) > kPanelHalf) return 0;
    const int s = state_[static_cast<std::size_t>(j) * nx_ + i];
    if (s == 0) return 0;
    return night_ ? s : 2;  // by day every panel is on
  }

  // Night: light from the lamps of the point's room (RGB weight, before the warm tint).
  double lamp_light(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const {
    const Eigen::Vector2d q(p.x() + 0.08 * n.x(), p.y() + 0.08 * n.y());
    std::uint64_t mask = visible_lamps(q);
    double sum = 0.0;
    while (mask) {
      const int k = __builtin_ctzll(mask);
      mask &= mask - 1;
      const Eigen::Vector3d l = night_lamps_[k] - p;
      const double d2 = l.squaredNorm();
      const double ndl = n.dot(l);
      if (ndl <= 0.0) continue;
      const double d = std::sqrt(d2);
      const double emission = 0.2 + 0.8 * std::max(0.0, l.z() / d);  // panel faces down
      sum += kLampPower * (ndl / d) * emission / (1.0 + d2 / (kFalloff * kFalloff));
    }
    return sum;
  }

 private:
  static constexpr double kLampPower = 2.0;
  static constexpr double kFalloff = 2.5;  // metres: half power at this distance

  struct Segment {
    Eigen::Vector2d a, b;
  };

  Eigen::Vector2d centre(int i, int j) const {
    return spec_.footprint_min + Eigen::Vector2d((i + 0.5) * step_.x(), (j + 0.5) * step_.y());
  }

  static double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  }
  static bool crosses(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Segment& s) {
    const Eigen::Vector2d r = q - p, w = s.b - s.a;
    const double den = cross(r, w);
    if (std::abs(den) < 1e-12) return false;
    const Eigen::Vector2d ap = s.a - p;
    const double t = cross(ap, w) / den, u = cross(ap, r) / den;
    return t > 0.0 && t < 1.0 && u >= 0.0 && u <= 1.0;
  }

  // Lamps whose light reaches the grid cell of q (lazily computed, memoized).
  std::uint64_t visible_lamps(const Eigen::Vector2d& q) const {
    const int i =
        std::clamp(static_cast<int>((q.x() - spec_.footprint_min.x()) / kCell), 0, gx_ - 1);
    const int j =
        std::clamp(static_cast<int>((q.y() - spec_.footprint_min.y()) / kCell), 0, gy_ - 1);
    const std::size_t c = static_cast<std::size_t>(j) * gx_ + i;
    if (known_[c]) return masks_[c];
    const Eigen::Vector2d centre =
        spec_.footprint_min + Eigen::Vector2d((i + 0.5) * kCell, (j + 0.5) * kCell);
    std::uint64_t mask = 0;
    for (std::size_t k = 0; k < night_lamps_.size(); ++k) {
      const Eigen::Vector2d lamp = night_lamps_[k].head<2>();
      if ((lamp - centre).squaredNorm() > kMaxReach * kMaxReach) continue;
      bool blocked = false;
      for (const Segment& s : walls_)
        if (crosses(lamp, centre, s)) {
          blocked = true;
          break;
        }
      if (!blocked) mask |= std::uint64_t{1} << k;
    }
    known_[c] = 1;
    masks_[c] = mask;
    return mask;
  }

  static constexpr double kMaxReach = 12.0;

  const WorldSpec& spec_;
  bool night_;
  int nx_ = 1, ny_ = 1;
  Eigen::Vector2d step_ = Eigen::Vector2d::Ones();
  double z_ = 0.0;
  std::vector<std::uint8_t> state_;
  std::vector<Eigen::Vector3d> night_lamps_;
  std::vector<Segment> walls_;
  int gx_ = 1, gy_ = 1;
  mutable std::vector<std::uint64_t> masks_;
  mutable std::vector<std::uint8_t> known_;
};

// ---------------------------------------------------------------------------------------
// Shading.

struct Rgbf {
  double r = 0, g = 0, b = 0;
};

class Shader {
 public:
  Shader(const World& world, const Scene& scene, const Lights& lights, const RenderOptions& o)
      : world_(world), spec_(world.spec()), scene_(scene), lights_(lights), options_(o) {}

  // Colour of a hit seen along d (linear 0..255 RGB, before vignetting and noise).
  Rgbf shade(const TraceHit& hit, const Eigen::Vector3d& d, std::int32_t& label) const {
    const Eigen::Vector3d p = scene_.origin() + hit.t * d;
    const Eigen::Vector3d& n = hit.normal;
    const bool tex = options_.textures;
    Rgb colour;
    double t = 1.0;  // texture factor
    if (hit.prim < 0) {
      label = surface_label(hit.plane_kind, -1);
      if (hit.plane_kind == SurfaceKind::ceiling) {
        const int panel = lights_.panel_at(p.x(), p.y());
        if (panel == 2)
          return lights_.night() ? Rgbf{255.0, 238.0, 210.0} : Rgbf{252.0, 252.0, 250.0};
        colour = spec_.ceiling.material.colour;
        if (panel == 1) {
          colour = Rgb{205, 205, 210};
        } else if (tex) {
          // 0.6 m tiles with darker seams.
          const double fx = p.x() / 0.6 - std::floor(p.x() / 0.6);
          const double fy = p.y() / 0.6 - std::floor(p.y() / 0.6);
          const double seam = 0.015 / 0.6;
          if (fx < seam || fy < seam) t *= 0.82;
          t *= 1.0 + 0.03 * speckle(p, 1.0 / 0.012);
        }
      } else {
        colour = spec_.floor.material.colour;
        if (tex) {
          // 0.5 m carpet tiles of slightly different shade, seams, fibre speckle, wear.
          const double sx = p.x() / 0.5, sy = p.y() / 0.5;
          const std::int32_t ix = ifloor(sx), iy = ifloor(sy);
          t *= 1.0 + 0.07 * signed_unit(hash3(ix, iy, 11));
          if (sx - ix < 0.02 || sy - iy < 0.02) t *= 0.8;
          t *= 1.0 + 0.10 * speckle(p, 1.0 / 0.008);
          t *= 1.0 + 0.05 * value_noise(p.x(), p.y(), 1.0 / 1.5, 12);
        }
      }
    } else {
      const World::Primitive& prim = world_.primitives()[hit.prim];
      label = surface_label(prim.kind, prim.element);
      colour = prim.colour;
      if (prim.kind == SurfaceKind::door_leaf && world_.on_glazing(prim.element, p, n))
        colour = spec_.doors[prim.element].glass.colour;
      const bool flat = !prim.cylinder;
      if (flat && (prim.kind == SurfaceKind::wall || prim.kind == SurfaceKind::furniture)) {
        for (const Scene::ViewDecal& v : scene_.decals()) {
          if (v.host_kind != prim.kind || v.host_element != prim.element) continue;
          const int i = v.index;
          const Decal& decal = spec_.decals[i];
          if (!decal.covers(p, n)) continue;
          label = decal_label(i);
          const Eigen::Vector2d uv = decal.face_coordinates(p);
          if (decal.on_frame(uv)) {
            colour = decal.frame.colour;
            break;
          }
          colour = decal.material.colour;
          if (decal.type == Decal::Type::window) {
            // Glass: daylight seen through it (brighter towards the top) or the dark night.
            const double k = lights_.night() ? 0.10 : 1.0 + 0.08 * (uv.y() / decal.size.y());
            const double s = tex ? 1.0 + 0.02 * speckle(p, 1.0 / 0.01) : 1.0;
            return {colour.r * k * s, colour.g * k * s, colour.b * k * s};
          }
          if (tex) t *= 1.0 + 0.05 * value_noise(uv.x(), uv.y(), 1.0 / 0.25, 31 + i);
          break;
        }
      }
      if (tex && label == surface_label(prim.kind, prim.element)) {
        const Eigen::Vector2d uv = face_uv(p, n);
        switch (prim.kind) {
          case SurfaceKind::wall:
            if (p.z() - spec_.floor.height < kSkirting) {
              colour = Rgb{95, 92, 88};
              t *= 1.0 + 0.02 * speckle(p, 1.0 / 0.01);
            } else {
              t *= 1.0 + 0.04 * value_noise(uv.x(), uv.y(), 1.0 / 0.6, 1) +
                   0.025 * value_noise(uv.x(), uv.y(), 1.0 / 0.08, 2) +
                   0.025 * speckle(p, 1.0 / 0.01);
            }
            break;
          case SurfaceKind::furniture:
            t *= 1.0 + 0.03 * value_noise(uv.x(), uv.y(), 1.0 / 0.05, 3) +
                 0.02 * speckle(p, 1.0 / 0.008);
            break;
          case SurfaceKind::door_leaf:
            t *= 1.0 + 0.02 * value_noise(uv.x(), uv.y(), 1.0 / 0.3, 4) +
                 0.015 * speckle(p, 1.0 / 0.01);
            break;
          default:
            t *= 1.0 + 0.015 * speckle(p, 1.0 / 0.01);
            break;
        }
      }
    }
    // Lambert with ambient.
    double lr, lg, lb;
    if (lights_.night()) {
      const double lamp = lights_.lamp_light(p, n);
      lr = 0.07 + lamp * 1.0;
      lg = 0.075 + lamp * 0.84;
      lb = 0.085 + lamp * 0.62;
    } else {
      // Hemispherical ambient and a soft key light from above, direction (0.3, 0.2, 1).
      constexpr double kx = 0.28222, ky = 0.18814, kz = 0.94072;
      const double key = std::max(0.0, kx * n.x() + ky * n.y() + kz * n.z());
      const double l = 0.6 + 0.1 * n.z() + 0.4 * key;
      lr = l;
      lg = l;
      lb = l * 1.02;
    }
    return {colour.r * t * lr, colour.g * t * lg, colour.b * t * lb};
  }

 private:
  const World& world_;
  const WorldSpec& spec_;
  const Scene& scene_;
  const Lights& lights_;
  const RenderOptions& options_;
};

// Approximately standard normal from one 64-bit draw: four 16-bit uniforms (Irwin-Hall).
inline double fast_normal(Rng& rng) {
  const std::uint64_t x = rng.next();
  const double s = static_cast<double>(x & 0xffff) + static_cast<double>((x >> 16) & 0xffff) +
                   static_cast<double>((x >> 32) & 0xffff) + static_cast<double>(x >> 48);
  return (s * (1.0 / 65536.0) - 2.0) * 1.7320508075688772;
}

}  // namespace

RenderedView render_view(const World& world, const camera::PinholeCamera& camera,
                         const Eigen::Isometry3d& T_world_camera, const RenderOptions& options,
                         std::uint64_t seed, double max_range, ViewParts parts) {
  const Scene scene(world, camera, T_world_camera, max_range);
  const Lights lights(world, options.lighting);
  const Shader shader(world, scene, lights, options);
  const int w = camera.width, h = camera.height;
  RenderedView view;
  if (parts.depth) view.depth = cv::Mat::zeros(h, w, CV_32F);
  if (parts.labels) view.labels = cv::Mat::zeros(h, w, CV_32S);
  view.image.create(h, w, CV_8UC3);
  const double r2_corner = camera.cx * camera.cx + camera.cy * camera.cy;
  const auto to_byte = [](double v) {
    return static_cast<std::uint8_t>(std::clamp(v + 0.5, 0.0, 255.0));
  };
  // Pass 1: one ray through every pixel's centre. Depth and labels are those of the centre.
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<Rgbf> colour(n);
  std::vector<std::int32_t> prim(n, -2), label_of(n, 0);  // -2: nothing hit
  TraceHit hit;
  for (int row = 0; row < h; ++row) {
    float* depth = parts.depth ? view.depth.ptr<float>(row) : nullptr;
    std::int32_t* labels = parts.labels ? view.labels.ptr<std::int32_t>(row) : nullptr;
    for (int col = 0; col < w; ++col) {
      const Eigen::Vector3d dc = scene.camera_ray(col, row);
      const Eigen::Vector3d d = scene.world_ray(dc);
      if (!scene.trace(col, row, d, hit)) continue;
      const std::size_t i = static_cast<std::size_t>(row) * w + col;
      if (depth) depth[col] = static_cast<float>(hit.t * dc.z());
      std::int32_t label = 0;
      colour[i] = shader.shade(hit, d, label);
      prim[i] = hit.prim;
      label_of[i] = label;
      if (labels) labels[col] = label;
    }
  }
  // Pass 2: a camera integrates light over the pixel's area, so an outline falls between
  // pixel centres with a mixed pixel. Pixels beside a change of surface (another solid,
  // decal or nothing) are averaged over n x n sub-pixel rays; elsewhere the surface, its
  // texture and shading vary slowly and one ray stands for the pixel.
  const int ss = std::max(1, options.edge_samples);
  if (ss > 1) {
    std::vector<std::uint8_t> mixed(n, 0);
    for (int row = 0; row < h; ++row)
      for (int col = 0; col < w; ++col) {
        const std::size_t i = static_cast<std::size_t>(row) * w + col;
        const auto differs = [&](std::size_t j) {
          return prim[j] != prim[i] || label_of[j] != label_of[i];
        };
        if ((col + 1 < w && differs(i + 1)) || (row + 1 < h && differs(i + w))) {
          mixed[i] = 1;
          mixed[col + 1 < w ? i + 1 : i] = 1;
          mixed[row + 1 < h ? i + w : i] = 1;
        }
      }
    for (int row = 0; row < h; ++row)
      for (int col = 0; col < w; ++col) {
        const std::size_t i = static_cast<std::size_t>(row) * w + col;
        if (!mixed[i]) continue;
        Rgbf sum;
        for (int sy = 0; sy < ss; ++sy)
          for (int sx = 0; sx < ss; ++sx) {
            const double u = col - 0.5 + (sx + 0.5) / ss, v = row - 0.5 + (sy + 0.5) / ss;
            const Eigen::Vector3d d = scene.world_ray(camera.ray(u, v));
            if (!scene.trace(col, row, d, hit)) continue;  // black
            std::int32_t label = 0;
            const Rgbf c = shader.shade(hit, d, label);
            sum.r += c.r;
            sum.g += c.g;
            sum.b += c.b;
          }
        const double k = 1.0 / (ss * ss);
        colour[i] = Rgbf{sum.r * k, sum.g * k, sum.b * k};
      }
  }
  for (int row = 0; row < h; ++row) {
    cv::Vec3b* out = view.image.ptr<cv::Vec3b>(row);
    for (int col = 0; col < w; ++col) {
      const Rgbf& c = colour[static_cast<std::size_t>(row) * w + col];
      // Mild vignetting (a quarter darker in the corners).
      const double du = col - camera.cx, dv = row - camera.cy;
      const double v = 1.0 - 0.25 * (du * du + dv * dv) / r2_corner;
      out[col] = cv::Vec3b(to_byte(c.b * v), to_byte(c.g * v), to_byte(c.r * v));
    }
  }
  // Optics: a slight blur (the lens is not perfect, and it softens the point sampling).
  cv::GaussianBlur(view.image, view.image, cv::Size(3, 3), 0.55, 0.55, cv::BORDER_REPLICATE);
  // Sensor noise, gaussian per channel, twice as strong at night (higher gain).
  const double sigma = options.noise_sigma * (options.lighting == Lighting::night ? 2.0 : 1.0);
  if (sigma > 0.0) {
    for (int row = 0; row < h; ++row) {
      std::uint8_t* px = view.image.ptr<std::uint8_t>(row);
      Rng rng(derive_seed(seed, static_cast<std::uint64_t>(row)));
      for (int i = 0; i < 3 * w; ++i) px[i] = to_byte(px[i] + sigma * fast_normal(rng));
    }
  }
  return view;
}

cv::Mat render_image(const World& world, const camera::PinholeCamera& camera,
                     const Eigen::Isometry3d& T_world_camera, const RenderOptions& options,
                     std::uint64_t seed) {
  return render_view(world, camera, T_world_camera, options, seed, 20.0, ViewParts{false, false})
      .image;
}

cv::Mat render_depth(const World& world, const camera::PinholeCamera& camera,
                     const Eigen::Isometry3d& T_world_camera, double max_range) {
  const Scene scene(world, camera, T_world_camera, max_range);
  cv::Mat depth = cv::Mat::zeros(camera.height, camera.width, CV_32F);
  TraceHit hit;
  for (int row = 0; row < camera.height; ++row) {
    float* out = depth.ptr<float>(row);
    for (int col = 0; col < camera.width; ++col) {
      const Eigen::Vector3d dc = scene.camera_ray(col, row);
      if (scene.trace(col, row, scene.world_ray(dc), hit))
        out[col] = static_cast<float>(hit.t * dc.z());
    }
  }
  return depth;
}

}  // namespace comap::sim
