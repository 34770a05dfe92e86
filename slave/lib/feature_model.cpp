#include "feature_model.h"

#include <algorithm>
#include <set>

#include "config/yaml_fields.h"

namespace comap::slave {

float brightness_log_ratio(const RobustColour& a, const RobustColour& b) {
  return std::abs(std::log(std::max(a.brightness, 1.0f) / std::max(b.brightness, 1.0f)));
}

bool FeatureModel::colour_matches(const RobustColour& c) const {
  const RobustColour m = robust();
  return chroma_distance(c, m) <= chroma_tolerance &&
         brightness_log_ratio(c, m) <= brightness_tolerance;
}

namespace {

using config::Fields;

FeatureModel parse_model(const YAML::Node& node, const std::string& source) {
  const std::string what = node.IsMap() && node["name"] && node["name"].IsScalar()
                               ? "model " + node["name"].Scalar()
                               : std::string("model");
  Fields f(node, source, what);
  FeatureModel m;
  m.name = f.text("name");
  m.feature_class = f.text("class");

  m.size = f.vec2("size");
  if (!(m.size.x() > 0.0) || !(m.size.y() > 0.0))
    f.fail_key("size", "key 'size' must be two positive numbers (width, height)");
  if (f.has("size_tolerance")) {
    m.size_tolerance = f.vec2("size_tolerance");
    if (!(m.size_tolerance.x() > 0.0) || !(m.size_tolerance.y() > 0.0) ||
        m.size_tolerance.x() >= m.size.x() || m.size_tolerance.y() >= m.size.y())
      f.fail_key("size_tolerance",
                 "key 'size_tolerance' must be positive and below the size it applies to");
  }
  m.ratio_threshold = f.positive_or("ratio_threshold", m.ratio_threshold);

  const std::vector<double> rgb = f.numbers("colour", 3);
  for (int i = 0; i < 3; ++i) {
    if (rgb[i] < 0.0 || rgb[i] > 255.0)
      f.fail_key("colour", "key 'colour' must be three numbers in 0..255 (RGB)");
    m.colour[i] = static_cast<std::uint8_t>(std::lround(rgb[i]));
  }
  m.chroma_tolerance = f.positive_or("chroma_tolerance", m.chroma_tolerance);
  m.brightness_tolerance = f.positive_or("brightness_tolerance", m.brightness_tolerance);

  if (f.has("distance")) {
    const Eigen::Vector2d d = f.vec2("distance");
    if (!(d.x() >= 0.0) || !(d.y() > d.x()))
      f.fail_key("distance", "key 'distance' must be [min, max] with 0 <= min < max");
    m.min_distance = d.x();
    m.max_distance = d.y();
  }
  m.max_plane_rms = f.positive_or("max_plane_rms", m.max_plane_rms);

  m.upright = f.boolean("upright", m.upright);
  m.flush = f.boolean("flush", m.flush);
  f.finish();
  return m;
}

}  // namespace

std::vector<FeatureModel> parse_feature_models(const std::string& yaml_text,
                                               const std::string& source_name) {
  const YAML::Node root = config::parse_yaml(yaml_text, source_name);
  Fields top(root, source_name, "feature models");
  const YAML::Node list = top.node("models");
  top.finish();
  std::vector<FeatureModel> models;
  std::set<std::string> names;
  for (const YAML::Node& item : config::sequence(list, source_name, "models")) {
    models.push_back(parse_model(item, source_name));
    if (!names.insert(models.back().name).second)
      throw config::ConfigError(config::where(source_name, item["name"]) + ": model " +
                                models.back().name + ": duplicate model name '" +
                                models.back().name + "'");
  }
  if (models.empty())
    throw config::ConfigError(config::where(source_name, list) + ": models: the list is empty");
  return models;
}

std::vector<FeatureModel> load_feature_models(const std::string& path) {
  return parse_feature_models(config::read_text_file(path), path);
}

}  // namespace comap::slave
