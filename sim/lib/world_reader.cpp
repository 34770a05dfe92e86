#include "world_reader.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "config/yaml_fields.h"

namespace comap::sim {

using config::ConfigError;
using config::Fields;
using config::parse_yaml;
using config::read_text_file;
using config::sequence;
using config::where;

namespace {

Rgb parse_colour(Fields& f, const char* key) {
  const YAML::Node node = f.node(key);
  const auto v = f.numbers(key, 3);
  Rgb c;
  std::uint8_t* out[3] = {&c.r, &c.g, &c.b};
  for (int i = 0; i < 3; ++i) {
    if (v[i] < 0.0 || v[i] > 255.0 || v[i] != std::floor(v[i]))
      f.fail(node, std::string("key '") + key + "' must be three integers 0..255");
    *out[i] = static_cast<std::uint8_t>(v[i]);
  }
  return c;
}

class MaterialTable {
 public:
  MaterialTable(const YAML::Node& node, const std::string& source) {
    if (!node.IsMap()) throw ConfigError(where(source, node) + ": materials: expected a mapping");
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string name = it->first.Scalar();
      Fields f(it->second, source, "material '" + name + "'");
      Material m;
      m.name = name;
      m.colour = parse_colour(f, "colour");
      m.reflectivity = f.number("reflectivity");
      if (m.reflectivity < 0.0 || m.reflectivity > 1.0)
        f.fail_key("reflectivity", "key 'reflectivity' must be within 0..1");
      f.finish();
      if (!table_.emplace(name, m).second)
        throw ConfigError(where(source, it->first) + ": materials: duplicate material '" + name +
                          "'");
    }
  }

  Material get(Fields& f, const char* key) const {
    const std::string name = f.text(key);
    const auto it = table_.find(name);
    if (it == table_.end()) f.fail_key(key, "unknown material '" + name + "'");
    return it->second;
  }

 private:
  std::map<std::string, Material> table_;
};

Plane parse_plane(Fields& parent, const char* key, const MaterialTable& materials) {
  Fields f(parent.node(key), parent.source(), key);
  Plane p;
  p.height = f.number("height");
  p.material = materials.get(f, "material");
  f.finish();
  return p;
}

std::string item_name(const YAML::Node& item, const char* kind, std::size_t i) {
  if (item.IsMap() && item["name"] && item["name"].IsScalar())
    return std::string(kind) + " '" + item["name"].Scalar() + "'";
  return std::string(kind) + " #" + std::to_string(i + 1);
}

std::vector<YAML::Node> optional_list(Fields& f, const char* key) {
  const YAML::Node node = f.optional_node(key);
  if (!node || node.IsNull()) return {};
  return sequence(node, f.source(), key);
}

// One element of each list; the item's Fields names it in every error.
Wall parse_wall(Fields& f, std::size_t i, double storey, const MaterialTable& materials) {
  Wall w;
  w.name = f.text("name", "wall-" + std::to_string(i + 1));
  w.from = f.vec2("from");
  w.to = f.vec2("to");
  if ((w.to - w.from).norm() <= 0.0) f.fail_key("to", "'from' and 'to' must differ");
  w.thickness = f.positive("thickness");
  w.height = f.positive_or("height", 0.0);
  if (w.height > storey + 1e-9) f.fail_key("height", "wall is taller than the storey");
  w.material = materials.get(f, "material");
  f.finish();
  return w;
}

Furniture parse_furniture(Fields& f, double floor_height, const MaterialTable& materials) {
  Furniture b;
  b.name = f.text("name");
  b.centre = f.vec2("centre");
  const std::string shape = f.text("shape", "box");
  if (shape == "cylinder") {
    for (const char* key : {"size", "yaw_deg"})
      if (f.has(key))
        f.fail_key(key, std::string("a cylinder takes 'radius' and 'height', not '") + key + "'");
    const double radius = f.positive("radius");
    b.size = Eigen::Vector3d(2 * radius, 2 * radius, f.positive("height"));
    b.cylinder = true;
  } else if (shape == "box") {
    for (const char* key : {"radius", "height"})
      if (f.has(key)) f.fail_key(key, std::string("a box takes 'size', not '") + key + "'");
    b.size = f.vec3("size");
    if (b.size.minCoeff() <= 0.0) f.fail_key("size", "key 'size' must be positive");
    b.yaw = f.number("yaw_deg", 0.0) * M_PI / 180.0;
  } else {
    f.fail_key("shape", "key 'shape' must be 'box' or 'cylinder'");
  }
  b.base = f.number("base", floor_height);
  b.material = materials.get(f, "material");
  f.finish();
  return b;
}

Door parse_door(Fields& f, double storey, const MaterialTable& materials) {
  Door d;
  d.name = f.text("name");
  d.centre = f.vec2("centre");
  const Eigen::Vector2d n = f.vec2("normal");
  if (n.norm() < 1e-9) f.fail_key("normal", "key 'normal' must not be zero");
  d.normal = n.normalized();
  d.width = f.positive("width");
  d.height = f.positive("height");
  if (d.height + Door::kFrameWidth > storey)
    f.fail_key("height", "door and frame do not fit under the ceiling");
  d.wall_thickness = f.positive_or("wall_thickness", d.wall_thickness);
  const std::string handle = f.text("handle", "right");
  if (handle != "left" && handle != "right")
    f.fail_key("handle", "key 'handle' must be 'left' or 'right'");
  d.handle_right = handle == "right";
  d.leaves = static_cast<int>(f.number("leaves", 1));
  if (d.leaves != 1 && d.leaves != 2) f.fail_key("leaves", "key 'leaves' must be 1 or 2");
  const std::string shape = f.text("handle_shape", "lever");
  if (shape == "lever") {
    d.handle_shape = Door::HandleShape::lever;
  } else if (shape == "knob") {
    d.handle_shape = Door::HandleShape::knob;
  } else if (shape == "bar") {
    d.handle_shape = Door::HandleShape::bar;
  } else {
    f.fail_key("handle_shape", "key 'handle_shape' must be 'lever', 'knob' or 'bar'");
  }
  d.handle_height = f.number("handle_height", std::min(Door::kHandleHeight, 0.6 * d.height));
  if (d.handle_height <= 0.3 || d.handle_height >= d.height - 0.3)
    f.fail_key("handle_height",
               "key 'handle_height' must leave 0.3 m to the door's bottom and top");
  d.leaf = materials.get(f, "material");
  d.has_frame = f.has("frame_material");
  if (d.has_frame) d.frame = materials.get(f, "frame_material");
  d.handle = materials.get(f, "handle_material");
  d.glazed = f.has("glass_material");
  if (d.glazed) d.glass = materials.get(f, "glass_material");
  f.finish();
  return d;
}

Extinguisher parse_extinguisher(Fields& f, double floor_height, const MaterialTable& materials) {
  Extinguisher x;
  x.name = f.text("name");
  const auto base = f.numbers("base", 3, 2);
  x.base = Eigen::Vector3d(base[0], base[1], base.size() == 3 ? base[2] : floor_height);
  x.radius = f.positive("radius");
  x.height = f.positive("height");
  x.material = materials.get(f, "material");
  f.finish();
  return x;
}

Decal parse_decal(Fields& f, const MaterialTable& materials) {
  Decal d;
  d.name = f.text("name");
  const std::string type = f.text("type");
  if (type == "poster") {
    d.type = Decal::Type::poster;
  } else if (type == "window") {
    d.type = Decal::Type::window;
  } else {
    f.fail_key("type", "key 'type' must be 'poster' or 'window'");
  }
  d.centre = f.vec3("centre");
  const Eigen::Vector2d n = f.vec2("normal");
  if (n.norm() < 1e-9) f.fail_key("normal", "key 'normal' must not be zero");
  d.normal = n.normalized();
  d.size = f.vec2("size");
  if (d.size.minCoeff() <= 0.0) f.fail_key("size", "key 'size' must be positive");
  d.material = materials.get(f, "material");
  if (f.has("frame_material")) {
    d.has_frame = true;
    d.frame = materials.get(f, "frame_material");
    if (d.size.minCoeff() <= 3 * Decal::kFrameWidth)
      f.fail_key("size", "a framed decal must be wider and taller than three frame widths");
  }
  f.finish();
  return d;
}

}  // namespace

WorldSpec parse_world_spec(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = parse_yaml(yaml_text, source);
  Fields top(root, source, "world");
  WorldSpec spec;
  spec.name = top.text("name", "world");
  {
    Fields f(top.node("footprint"), source, "footprint");
    spec.footprint_min = f.vec2("min");
    spec.footprint_max = f.vec2("max");
    if ((spec.footprint_max - spec.footprint_min).minCoeff() <= 0.0)
      f.fail(f.self(), "'max' must exceed 'min' in x and y");
    f.finish();
  }
  const MaterialTable materials(top.node("materials"), source);
  spec.floor = parse_plane(top, "floor", materials);
  spec.ceiling = parse_plane(top, "ceiling", materials);
  if (spec.ceiling.height <= spec.floor.height)
    top.fail_key("ceiling", "ceiling height must be above the floor height");
  const double storey = spec.ceiling.height - spec.floor.height;
  const double floor_height = spec.floor.height;

  const auto walls = sequence(top.node("walls"), source, "walls");
  for (std::size_t i = 0; i < walls.size(); ++i) {
    Fields f(walls[i], source, item_name(walls[i], "wall", i));
    spec.walls.push_back(parse_wall(f, i, storey, materials));
  }
  for (const YAML::Node& item : optional_list(top, "furniture")) {
    Fields f(item, source, item_name(item, "furniture", spec.furniture.size()));
    spec.furniture.push_back(parse_furniture(f, floor_height, materials));
  }
  for (const YAML::Node& item : optional_list(top, "doors")) {
    Fields f(item, source, item_name(item, "door", spec.doors.size()));
    spec.doors.push_back(parse_door(f, storey, materials));
  }
  for (const YAML::Node& item : optional_list(top, "extinguishers")) {
    Fields f(item, source, item_name(item, "extinguisher", spec.extinguishers.size()));
    spec.extinguishers.push_back(parse_extinguisher(f, floor_height, materials));
  }
  for (const YAML::Node& item : optional_list(top, "decals")) {
    Fields f(item, source, item_name(item, "decal", spec.decals.size()));
    spec.decals.push_back(parse_decal(f, materials));
  }
  top.finish();
  return spec;
}

World parse_world(const std::string& yaml_text, const std::string& source_name) {
  WorldSpec spec = parse_world_spec(yaml_text, source_name);
  try {
    return World(std::move(spec));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source_name + ": " + e.what());
  }
}

World load_world(const std::string& path) { return parse_world(read_text_file(path), path); }

}  // namespace comap::sim
