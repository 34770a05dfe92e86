#include "config/yaml_fields.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace comap::config {

namespace {

std::string mark_text(const std::string& source, const YAML::Mark& mark) {
  std::ostringstream out;
  out << source;
  if (mark.line >= 0) out << ':' << mark.line + 1 << ':' << mark.column + 1;
  return out.str();
}

}  // namespace

YAML::Node parse_yaml(const std::string& text, const std::string& source_name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(mark_text(source_name, e.mark) + ": YAML syntax error: " + e.msg);
  }
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path + ": cannot read file");
  return text.str();
}

std::string where(const std::string& source, const YAML::Node& node) {
  return mark_text(source, node.Mark());
}

Fields::Fields(const YAML::Node& node, std::string source, std::string what)
    : node_(node), source_(std::move(source)), what_(std::move(what)) {
  if (!node_.IsMap()) fail(node_, "expected a mapping");
  std::set<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (!seen.insert(key).second) fail(it->first, "duplicate key '" + key + "'");
  }
}

bool Fields::has(const char* key) const {
  const YAML::Node& n = node_;
  return static_cast<bool>(n[key]);
}

namespace {

// Levenshtein distance, for spotting a misspelt key.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

bool looks_like(const std::string& given, const std::string& wanted) {
  const bool prefix =
      given.size() >= 2 && (wanted.rfind(given, 0) == 0 || given.rfind(wanted, 0) == 0);
  return prefix || edit_distance(given, wanted) <= std::max<std::size_t>(1, wanted.size() / 4);
}

}  // namespace

YAML::Node Fields::required(const char* key) {
  const YAML::Node& n = node_;
  YAML::Node value = n[key];
  if (!value) {
    // A misspelt key is the likely cause: point at it, at its own line.
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string given = it->first.Scalar();
      if (!used_.count(given) && looks_like(given, key))
        fail(it->first, std::string("missing required key '") + key + "'; is key '" + given +
                            "' a misspelling?");
    }
    fail(node_, std::string("missing required key '") + key + "'");
  }
  used_.insert(key);
  return value;
}

YAML::Node Fields::node(const char* key) { return required(key); }

YAML::Node Fields::optional_node(const char* key) {
  const YAML::Node& n = node_;
  YAML::Node value = n[key];
  if (value) used_.insert(key);
  return value;
}

namespace {

double as_number(const Fields& f, const YAML::Node& value, const char* key) {
  if (!value.IsScalar()) f.fail(value, std::string("key '") + key + "' must be a number");
  double x = 0.0;
  try {
    x = value.as<double>();
  } catch (const YAML::Exception&) {
    f.fail(value, std::string("key '") + key + "' must be a number, got '" + value.Scalar() + "'");
  }
  if (!std::isfinite(x)) f.fail(value, std::string("key '") + key + "' must be finite");
  // Many options are floats: a double beyond float's range would become Inf there.
  if (std::abs(x) > std::numeric_limits<float>::max())
    f.fail(value, std::string("key '") + key + "' is out of range");
  return x;
}

}  // namespace

double Fields::number(const char* key) { return as_number(*this, required(key), key); }

double Fields::number(const char* key, double fallback) {
  const YAML::Node value = optional_node(key);
  return value ? as_number(*this, value, key) : fallback;
}

double Fields::positive(const char* key, bool allow_zero) {
  const YAML::Node value = required(key);
  const double x = as_number(*this, value, key);
  if (x < 0.0 || (!allow_zero && x == 0.0))
    fail(value, std::string("key '") + key + "' must be " + (allow_zero ? ">= 0" : "> 0"));
  return x;
}

double Fields::positive_or(const char* key, double fallback, bool allow_zero) {
  if (!has(key)) return fallback;
  return positive(key, allow_zero);
}

std::uint64_t Fields::unsigned_integer(const char* key, std::uint64_t fallback) {
  const YAML::Node value = optional_node(key);
  if (!value) return fallback;
  try {
    if (value.IsScalar() && !value.Scalar().empty() && value.Scalar()[0] != '-')
      return value.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
  }
  fail(value, std::string("key '") + key + "' must be a non-negative integer");
}

int Fields::integer(const char* key, int fallback) {
  const YAML::Node value = optional_node(key);
  if (!value) return fallback;
  try {
    if (value.IsScalar()) return value.as<int>();
  } catch (const YAML::Exception&) {
  }
  fail(value, std::string("key '") + key + "' must be an integer");
}

namespace {

bool as_boolean(const Fields& f, const YAML::Node& value, const char* key) {
  try {
    if (value.IsScalar()) return value.as<bool>();
  } catch (const YAML::Exception&) {
  }
  f.fail(value, std::string("key '") + key + "' must be true or false");
}

}  // namespace

bool Fields::boolean(const char* key) { return as_boolean(*this, required(key), key); }

bool Fields::boolean(const char* key, bool fallback) {
  const YAML::Node value = optional_node(key);
  return value ? as_boolean(*this, value, key) : fallback;
}

std::string Fields::text(const char* key) {
  const YAML::Node value = required(key);
  if (!value.IsScalar() || value.Scalar().empty())
    fail(value, std::string("key '") + key + "' must be a non-empty string");
  return value.Scalar();
}

std::string Fields::text(const char* key, const std::string& fallback) {
  if (!has(key)) return fallback;
  return text(key);
}

std::vector<double> Fields::numbers(const char* key, std::size_t n, std::size_t min_n) {
  const YAML::Node value = required(key);
  if (min_n == 0) min_n = n;
  if (!value.IsSequence() || value.size() < min_n || value.size() > n) {
    const std::string count =
        min_n == n ? std::to_string(n) : std::to_string(min_n) + " to " + std::to_string(n);
    fail(value, std::string("key '") + key + "' must be a list of " + count + " numbers");
  }
  std::vector<double> out;
  for (const YAML::Node& item : value) out.push_back(as_number(*this, item, key));
  return out;
}

Eigen::Vector2d Fields::vec2(const char* key) {
  const auto v = numbers(key, 2);
  return {v[0], v[1]};
}

Eigen::Vector3d Fields::vec3(const char* key) {
  const auto v = numbers(key, 3);
  return {v[0], v[1], v[2]};
}

void Fields::finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (!used_.count(key)) fail(it->first, "unknown key '" + key + "'");
  }
}

void Fields::fail(const YAML::Node& at, const std::string& message) const {
  throw ConfigError(where(source_, at) + ": " + what_ + ": " + message);
}

void Fields::fail_key(const char* key, const std::string& message) {
  const YAML::Node& n = node_;
  const YAML::Node value = n[key];
  fail(value ? value : node_, message);
}

std::vector<YAML::Node> sequence(const YAML::Node& node, const std::string& source,
                                 const std::string& what) {
  if (!node.IsSequence())
    throw ConfigError(where(source, node) + ": " + what + ": expected a list");
  std::vector<YAML::Node> out;
  for (const YAML::Node& item : node) out.push_back(item);
  return out;
}

}  // namespace comap::config
