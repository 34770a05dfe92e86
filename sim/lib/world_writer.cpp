#include "world_writer.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace comap::sim {

namespace world_writer {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string vec(const Eigen::Vector2d& v) { return "[" + num(v.x()) + ", " + num(v.y()) + "]"; }
std::string vec(const Eigen::Vector3d& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

// Every material the spec uses, by name; a second material of the same name must be equal.
class Materials {
 public:
  const std::string& use(const Material& m) {
    const auto [it, added] = table_.emplace(m.name, m);
    if (!added && !(it->second.colour == m.colour && it->second.reflectivity == m.reflectivity))
      throw std::invalid_argument("world: two different materials are named '" + m.name + "'");
    return m.name;
  }
  std::string yaml() const {
    std::string out = "materials:\n";
    for (const auto& [name, m] : table_)
      out += "  " + name + ": {colour: [" + std::to_string(m.colour.r) + ", " +
             std::to_string(m.colour.g) + ", " + std::to_string(m.colour.b) +
             "], reflectivity: " + num(m.reflectivity) + "}\n";
    return out;
  }

 private:
  std::map<std::string, Material> table_;
};

}  // namespace world_writer

std::string world_yaml(const WorldSpec& s) {
  using namespace world_writer;
  Materials materials;
  std::ostringstream body;
  body << "floor: {height: " << num(s.floor.height)
       << ", material: " << materials.use(s.floor.material) << "}\n";
  body << "ceiling: {height: " << num(s.ceiling.height)
       << ", material: " << materials.use(s.ceiling.material) << "}\n\nwalls:\n";
  for (const Wall& w : s.walls) {
    body << "  - {name: " << w.name << ", from: " << vec(w.from) << ", to: " << vec(w.to)
         << ", thickness: " << num(w.thickness);
    if (w.height > 0.0) body << ", height: " << num(w.height);
    body << ", material: " << materials.use(w.material) << "}\n";
  }
  body << "\nfurniture:" << (s.furniture.empty() ? " []\n" : "\n");
  for (const Furniture& f : s.furniture) {
    body << "  - {name: " << f.name << ", centre: " << vec(f.centre);
    if (f.cylinder)
      body << ", shape: cylinder, radius: " << num(f.size.x() / 2)
           << ", height: " << num(f.size.z());
    else
      body << ", size: " << vec(f.size) << ", yaw_deg: " << num(f.yaw * 180.0 / M_PI);
    body << ", base: " << num(f.base) << ", material: " << materials.use(f.material) << "}\n";
  }
  body << "\ndoors:" << (s.doors.empty() ? " []\n" : "\n");
  for (const Door& d : s.doors) {
    body << "  - {name: " << d.name << ", centre: " << vec(d.centre)
         << ", normal: " << vec(d.normal) << ", width: " << num(d.width)
         << ", height: " << num(d.height) << ", wall_thickness: " << num(d.wall_thickness)
         << ", handle: " << (d.handle_right ? "right" : "left") << ", leaves: " << d.leaves
         << ", handle_shape: " << to_string(d.handle_shape)
         << ", handle_height: " << num(d.handle_height) << ", material: " << materials.use(d.leaf);
    if (d.has_frame) body << ", frame_material: " << materials.use(d.frame);
    body << ", handle_material: " << materials.use(d.handle);
    if (d.glazed) body << ", glass_material: " << materials.use(d.glass);
    body << "}\n";
  }
  body << "\nextinguishers:" << (s.extinguishers.empty() ? " []\n" : "\n");
  for (const Extinguisher& x : s.extinguishers)
    body << "  - {name: " << x.name << ", base: " << vec(x.base) << ", radius: " << num(x.radius)
         << ", height: " << num(x.height) << ", material: " << materials.use(x.material) << "}\n";
  body << "\ndecals:" << (s.decals.empty() ? " []\n" : "\n");
  for (const Decal& d : s.decals) {
    body << "  - {name: " << d.name << ", type: " << to_string(d.type)
         << ", centre: " << vec(d.centre) << ", normal: " << vec(d.normal)
         << ", size: " << vec(d.size) << ", material: " << materials.use(d.material);
    if (d.has_frame) body << ", frame_material: " << materials.use(d.frame);
    body << "}\n";
  }
  std::string out = "# comap world\nname: " + s.name +
                    "\nfootprint: {min: " + vec(s.footprint_min) +
                    ", max: " + vec(s.footprint_max) + "}\n\n";
  return out + materials.yaml() + "\n" + body.str();
}

void save_world(const WorldSpec& spec, const std::string& path) {
  // Written under a temporary name and renamed: an interrupted write leaves no half world.
  const std::string text = world_yaml(spec), partial = path + ".partial";
  {
    std::ofstream out(partial);
    out << text;
    if (!out) throw std::runtime_error("cannot write '" + partial + "'");
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename '" + partial + "' to '" + path + "'");
}

}  // namespace comap::sim
