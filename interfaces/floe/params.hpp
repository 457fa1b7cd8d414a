// Strict reader of a module's (or the orchestrator's) scene section.
//
// Every value is read through a Params; keys that were never read are reported by finish()
// as unknown, so a misspelt key is an error, never silently ignored. Errors are
// floe::ConfigError carrying the full key path ("modules.pd.dx"); the orchestrator turns the
// path into "scene.yaml:LINE: modules.pd.dx: message".
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace floe {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string key_path, const std::string& message)
      : std::runtime_error(key_path.empty() ? message : key_path + ": " + message),
        key_path_(std::move(key_path)), message_(message) {}
  const std::string& keyPath() const { return key_path_; }
  const std::string& message() const { return message_; }

 private:
  std::string key_path_;
  std::string message_;
};

// Allowed range of a number; an empty Range accepts any finite value.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range nonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range any() { return {}; }
};

class Params {
 public:
  Params() = default;
  Params(YAML::Node node, std::string path);

  const std::string& path() const { return path_; }
  std::string keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool has(const std::string& key) const;
  bool isMap() const { return node_.IsMap(); }
  bool isSequence() const { return node_.IsSequence(); }
  bool isScalar() const { return node_.IsScalar(); }
  const YAML::Node& node() const { return node_; }

  // Numbers: finite (NaN and Inf are refused), within range.
  double number(const std::string& key, Range range = Range::any()) const;
  double number(const std::string& key, double fallback, Range range = Range::any()) const;
  long long integer(const std::string& key, long long min, long long max) const;
  long long integer(const std::string& key, long long fallback, long long min, long long max) const;
  bool boolean(const std::string& key) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  // One of the allowed words.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed) const;
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed) const;
  // A list of exactly `count` numbers (count < 0: any length), each finite and within range.
  std::vector<double> numbers(const std::string& key, int count, Range range = Range::any()) const;
  std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback, int count,
                              Range range = Range::any()) const;

  // A nested map (must be a map); marks the key as known.
  Params child(const std::string& key) const;
  // A list of maps (or an empty list when absent and optional).
  std::vector<Params> list(const std::string& key, bool required = false) const;
  // The keys of a map section (e.g. the module names under `modules`), marked known.
  std::vector<std::string> keys() const;
  // Marks a key as known without reading it (for keys handled elsewhere).
  void accept(const std::string& key) const;

  // Throws ConfigError for the first key under this section that was never read.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  YAML::Node require(const std::string& key) const;
  std::optional<YAML::Node> optional(const std::string& key) const;
  void mark(const std::string& full_path) const;
  void finishNode(const YAML::Node& node, const std::string& path) const;
  double toNumber(const YAML::Node& value, const std::string& full_path, Range range) const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> read_;  // full paths read so far (shared by children)
};

// Parses YAML text into a node, turning syntax errors into ConfigError ("line L: ...").
YAML::Node parseYaml(const std::string& text, const std::string& what);

// The scene readers the modules share (floe-pd, the FEM modules): one spelling, one default, one
// error text per concept.
//
// `key: "xz"`: the components named, letters x, y (, z where dim = 3), at least one; absent: all
// `dim` of them.
std::array<bool, 3> readComponents(const Params& p, const std::string& key, int dim);
// An axis-aligned box `{min: [...], max: [...]}`, `dim` numbers each, max not below min; the axes
// from dim on span everything (-inf, inf).
struct AxisBox {
  std::array<double, 3> min{0, 0, 0}, max{0, 0, 0};
};
AxisBox readAxisBox(const Params& box, int dim);
// A vector of exactly `dim` numbers (the axes from dim on are 0).
std::array<double, 3> readVector(const Params& p, const std::string& key, int dim);

}  // namespace floe
