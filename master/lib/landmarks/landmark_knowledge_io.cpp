#include "landmarks/landmark_knowledge_io.h"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "config/yaml_fields.h"

namespace comap::master::landmarks {

namespace {

cv::Vec3f rgb_to_hsv(const std::array<int, 3>& rgb) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(rgb[2], rgb[1], rgb[0]));
  cv::Mat hsv;
  cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
  const cv::Vec3b h = hsv.at<cv::Vec3b>(0, 0);
  return {h[0] * 2.0f, static_cast<float>(h[1]), static_cast<float>(h[2])};
}

Shape parse_shape(config::Fields& f, const char* key) {
  const YAML::Node n = f.node(key);
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  if (s == "rectangle") return Shape::rectangle;
  if (s == "cylinder") return Shape::cylinder;
  f.fail(n, std::string("key '") + key + "' must be 'rectangle' or 'cylinder'");
}

ColourPrototype parse_colour(const YAML::Node& c, const std::string& source) {
  config::Fields g(c, source, "colour");
  ColourPrototype p;
  const Eigen::Vector3d hsv = g.vec3("hsv");
  p.hsv = cv::Vec3f(static_cast<float>(hsv.x()), static_cast<float>(hsv.y()),
                    static_cast<float>(hsv.z()));
  p.achromatic = g.boolean("achromatic");
  p.hue_tolerance = static_cast<float>(g.positive("hue_tolerance"));
  const Eigen::Vector2d s = g.vec2("saturation"), v = g.vec2("value");
  p.s_min = static_cast<float>(s.x());
  p.s_max = static_cast<float>(s.y());
  p.v_min = static_cast<float>(v.x());
  p.v_max = static_cast<float>(v.y());
  p.count = g.integer("count", 0);
  g.finish();
  return p;
}

// One class of the knowledge file; `known` holds the classes read before it.
ClassModel parse_class(const YAML::Node& item, const std::string& source,
                       const LandmarkKnowledge& known) {
  config::Fields f(item, source, "class");
  ClassModel m;
  m.name = f.text("name");
  if (known.find(m.name)) f.fail(item["name"], "class '" + m.name + "' appears twice");
  m.shape = parse_shape(f, "shape");
  m.examples = f.integer("examples", 0);
  m.size_mean = f.vec2("size_mean");
  m.size_min = f.vec2("size_min");
  m.size_max = f.vec2("size_max");
  if (!(m.size_min.minCoeff() > 0) || (m.size_max - m.size_min).minCoeff() < 0)
    f.fail(item["size_max"], "sizes must be > 0 with size_min <= size_max");
  const Eigen::Vector2d b = f.vec2("bottom_height");
  m.bottom_min = b.x();
  m.bottom_max = b.y();
  m.min_fill = f.number("min_fill");
  if (!f.node("handle").IsNull()) {
    const Eigen::Vector2d hv = f.vec2("handle");
    m.handle = true;
    m.handle_height = hv.x();
    m.handle_inset = hv.y();
  }
  const YAML::Node colours = f.node("colours");
  f.finish();
  if (colours.IsScalar() && colours.Scalar() == "any") {
    m.any_colour = true;  // the class is not told by its paint
  } else {
    for (const YAML::Node& c : config::sequence(colours, source, "colours"))
      m.colours.push_back(parse_colour(c, source));
  }
  return m;
}

}  // namespace

std::vector<LabelledExample> parse_measured_objects(const std::string& yaml_text,
                                                    const std::string& source) {
  const YAML::Node root = config::parse_yaml(yaml_text, source);
  config::Fields top(root, source, "measured objects");
  const YAML::Node list = top.node("objects");
  top.finish();
  std::vector<LabelledExample> out;
  for (const YAML::Node& item : config::sequence(list, source, "objects")) {
    config::Fields f(item, source, "object");
    LabelledExample e;
    e.landmark_class = f.text("class");
    e.shape = parse_shape(f, "shape");
    e.size = {f.positive("width"), f.positive("height")};
    e.bottom_height = f.number("bottom");
    const auto rgb = f.numbers("colour_rgb", 3);
    std::array<int, 3> c{};
    for (int i = 0; i < 3; ++i) {
      if (rgb[i] < 0 || rgb[i] > 255) f.fail(f.self()["colour_rgb"], "colour_rgb must be 0..255");
      c[i] = static_cast<int>(std::lround(rgb[i]));
    }
    e.observed_hsv = rgb_to_hsv(c);
    if (f.has("handle")) {
      const auto h = f.numbers("handle", 2);
      e.handle = Eigen::Vector2d(h[0], h[1]);
    }
    f.finish();
    out.push_back(e);
  }
  return out;
}

std::string knowledge_to_yaml(const LandmarkKnowledge& k) {
  YAML::Emitter y;
  y.SetDoublePrecision(5);
  y << YAML::Comment("comap landmark knowledge: per-class size and colour models from learning");
  y << YAML::BeginMap;
  y << YAML::Key << "min_visibility" << YAML::Value << k.min_visibility;
  y << YAML::Key << "classes" << YAML::Value << YAML::BeginSeq;
  auto pair = [&](double a, double b) {
    y << YAML::Flow << YAML::BeginSeq << a << b << YAML::EndSeq;
  };
  for (const ClassModel& m : k.classes) {
    y << YAML::BeginMap;
    y << YAML::Key << "name" << YAML::Value << m.name;
    y << YAML::Key << "shape" << YAML::Value << to_string(m.shape);
    y << YAML::Key << "examples" << YAML::Value << m.examples;
    y << YAML::Key << "size_mean" << YAML::Value;
    pair(m.size_mean.x(), m.size_mean.y());
    y << YAML::Key << "size_min" << YAML::Value;
    pair(m.size_min.x(), m.size_min.y());
    y << YAML::Key << "size_max" << YAML::Value;
    pair(m.size_max.x(), m.size_max.y());
    y << YAML::Key << "bottom_height" << YAML::Value;
    pair(m.bottom_min, m.bottom_max);
    y << YAML::Key << "min_fill" << YAML::Value << m.min_fill;
    y << YAML::Key << "handle" << YAML::Value;
    if (m.handle)
      pair(m.handle_height, m.handle_inset);
    else
      y << YAML::Null;
    y << YAML::Key << "colours" << YAML::Value;
    if (m.any_colour) {
      y << "any" << YAML::EndMap;
      continue;
    }
    y << YAML::BeginSeq;
    for (const ColourPrototype& p : m.colours) {
      y << YAML::Flow << YAML::BeginMap;
      y << YAML::Key << "hsv" << YAML::Value << YAML::Flow << YAML::BeginSeq << p.hsv[0] << p.hsv[1]
        << p.hsv[2] << YAML::EndSeq;
      y << YAML::Key << "achromatic" << YAML::Value << p.achromatic;
      y << YAML::Key << "hue_tolerance" << YAML::Value << p.hue_tolerance;
      y << YAML::Key << "saturation" << YAML::Value;
      pair(p.s_min, p.s_max);
      y << YAML::Key << "value" << YAML::Value;
      pair(p.v_min, p.v_max);
      y << YAML::Key << "count" << YAML::Value << p.count;
      y << YAML::EndMap;
    }
    y << YAML::EndSeq;
    y << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

LandmarkKnowledge parse_knowledge(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = config::parse_yaml(yaml_text, source);
  config::Fields top(root, source, "landmark knowledge");
  LandmarkKnowledge k;
  k.min_visibility = top.number("min_visibility");
  if (k.min_visibility < 0 || k.min_visibility > 1)
    top.fail(root["min_visibility"], "min_visibility must be in 0..1");
  const YAML::Node classes = top.node("classes");
  top.finish();
  for (const YAML::Node& item : config::sequence(classes, source, "classes"))
    k.classes.push_back(parse_class(item, source, k));
  return k;
}

LandmarkKnowledge load_knowledge(const std::string& path) {
  return parse_knowledge(config::read_text_file(path), path);
}

void save_knowledge(const LandmarkKnowledge& knowledge, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot write the knowledge file");
  out << knowledge_to_yaml(knowledge);
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace comap::master::landmarks
