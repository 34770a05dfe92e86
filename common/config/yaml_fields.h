#pragma once
// Strict reading of one YAML mapping: every key must be known, every required key present,
// and every error names the file, the key and the line (`file:line:col: message`).
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace comap::config {

// A configuration file (world, scenario) that cannot be used; what() is `file:line:col: ...`.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses YAML text; a syntax error becomes a ConfigError naming source_name and the line.
YAML::Node parse_yaml(const std::string& text, const std::string& source_name);
// Reads a whole file; a missing or unreadable file is a ConfigError naming the path.
std::string read_text_file(const std::string& path);

// Where a node is, as `source:line:col` (1-based), for error messages.
std::string where(const std::string& source, const YAML::Node& node);

// The keys of one mapping, read once each. Call finish() after reading: any key not read
// is reported as unknown. `what` names the mapping in messages ("door", "robot rosi-1").
class Fields {
 public:
  Fields(const YAML::Node& node, std::string source, std::string what);

  bool has(const char* key) const;
  YAML::Node node(const char* key);           // required
  YAML::Node optional_node(const char* key);  // null node when absent

  double number(const char* key);
  double number(const char* key, double fallback);
  // A number > 0 (or >= 0 when allow_zero), else an error at the value.
  double positive(const char* key, bool allow_zero = false);
  double positive_or(const char* key, double fallback, bool allow_zero = false);
  std::uint64_t unsigned_integer(const char* key, std::uint64_t fallback);
  int integer(const char* key, int fallback);
  bool boolean(const char* key);  // true or false
  bool boolean(const char* key, bool fallback);
  std::string text(const char* key);
  std::string text(const char* key, const std::string& fallback);
  // A sequence of exactly n numbers, or of min_n..n numbers when min_n is given.
  std::vector<double> numbers(const char* key, std::size_t n, std::size_t min_n = 0);
  Eigen::Vector2d vec2(const char* key);
  Eigen::Vector3d vec3(const char* key);

  // Throws at the first key that was never read.
  void finish() const;
  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const;
  [[noreturn]] void fail_key(const char* key, const std::string& message);

  const std::string& source() const { return source_; }
  const YAML::Node& self() const { return node_; }

 private:
  YAML::Node required(const char* key);

  YAML::Node node_;
  std::string source_;
  std::string what_;
  std::set<std::string> used_;
};

// Elements of a sequence node (an error at `node` when it is not a sequence).
std::vector<YAML::Node> sequence(const YAML::Node& node, const std::string& source,
                                 const std::string& what);

}  // namespace comap::config
