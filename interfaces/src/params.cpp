#include "floe/params.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace floe {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string describeRange(const Range& r) {
  bool lo = std::isfinite(r.min), hi = std::isfinite(r.max);
  if (lo && hi) return std::string(r.min_exclusive ? "(" : "[") + fmt(r.min) + ", " + fmt(r.max) + (r.max_exclusive ? ")" : "]");
  if (lo) return std::string(r.min_exclusive ? "> " : ">= ") + fmt(r.min);
  if (hi) return std::string(r.max_exclusive ? "< " : "<= ") + fmt(r.max);
  return "finite";
}

const char* typeOf(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Null: return "empty";
    case YAML::NodeType::Scalar: return "a scalar";
    default: return "undefined";
  }
}

}  // namespace

Params::Params(YAML::Node node, std::string path)
    : node_(std::move(node)), path_(std::move(path)), read_(std::make_shared<std::set<std::string>>()) {}

void Params::mark(const std::string& full_path) const {
  if (read_) read_->insert(full_path);
}

void Params::fail(const std::string& key, const std::string& message) const {
  throw ConfigError(key.empty() ? path_ : keyPath(key), message);
}

bool Params::has(const std::string& key) const {
  return node_.IsMap() && node_[key] && !node_[key].IsNull();
}

std::optional<YAML::Node> Params::optional(const std::string& key) const {
  if (!node_.IsMap()) {
    if (node_.IsNull() || !node_.IsDefined()) return std::nullopt;
    throw ConfigError(path_, std::string("must be a map of keys, got ") + typeOf(node_));
  }
  mark(keyPath(key));
  YAML::Node v = node_[key];
  if (!v.IsDefined() || v.IsNull()) return std::nullopt;
  return v;
}

namespace {
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

YAML::Node Params::require(const std::string& key) const {
  std::optional<YAML::Node> v = optional(key);
  if (!v) {
    // A misspelt required key: point at the unknown key that looks like it.
    if (node_.IsMap())
      for (auto it = node_.begin(); it != node_.end(); ++it) {
        std::string k = it->first.Scalar();
        if (k != key && editDistance(k, key) <= 2 && !read_->count(keyPath(k)))
          throw ConfigError(keyPath(k), "unknown key (did you mean '" + key + "'? it is required)");
      }
    fail(key, "required key is missing");
  }
  return *v;
}

double Params::toNumber(const YAML::Node& v, const std::string& full_path, Range range) const {
  if (!v.IsScalar()) throw ConfigError(full_path, std::string("must be a number, got ") + typeOf(v));
  const std::string& s = v.Scalar();
  double x;
  try {
    x = v.as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(full_path, "must be a number, got '" + s + "'");
  }
  if (!std::isfinite(x)) throw ConfigError(full_path, "must be a finite number, got '" + s + "'");
  bool bad = x < range.min || x > range.max || (range.min_exclusive && x == range.min) ||
             (range.max_exclusive && x == range.max);
  if (bad) throw ConfigError(full_path, "must be " + describeRange(range) + ", got " + s);
  return x;
}

double Params::number(const std::string& key, Range range) const {
  return toNumber(require(key), keyPath(key), range);
}

double Params::number(const std::string& key, double fallback, Range range) const {
  std::optional<YAML::Node> v = optional(key);
  return v ? toNumber(*v, keyPath(key), range) : fallback;
}

long long Params::integer(const std::string& key, long long min, long long max) const {
  YAML::Node v = require(key);
  std::string p = keyPath(key);
  if (!v.IsScalar()) throw ConfigError(p, std::string("must be an integer, got ") + typeOf(v));
  long long x;
  try {
    x = v.as<long long>();
  } catch (const YAML::Exception&) {
    throw ConfigError(p, "must be an integer, got '" + v.Scalar() + "'");
  }
  if (x < min || x > max)
    throw ConfigError(p, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + v.Scalar());
  return x;
}

long long Params::integer(const std::string& key, long long fallback, long long min, long long max) const {
  return optional(key) ? integer(key, min, max) : fallback;
}

bool Params::boolean(const std::string& key) const {
  YAML::Node v = require(key);
  try {
    if (v.IsScalar()) return v.as<bool>();
  } catch (const YAML::Exception&) {
  }
  throw ConfigError(keyPath(key), "must be true or false, got '" + (v.IsScalar() ? v.Scalar() : typeOf(v)) + "'");
}

bool Params::boolean(const std::string& key, bool fallback) const {
  return optional(key) ? boolean(key) : fallback;
}

std::string Params::string(const std::string& key) const {
  YAML::Node v = require(key);
  if (!v.IsScalar()) throw ConfigError(keyPath(key), std::string("must be a string, got ") + typeOf(v));
  return v.Scalar();
}

std::string Params::string(const std::string& key, const std::string& fallback) const {
  return optional(key) ? string(key) : fallback;
}

std::string Params::choice(const std::string& key, const std::vector<std::string>& allowed) const {
  std::string s = string(key);
  for (const auto& a : allowed) if (a == s) return s;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  throw ConfigError(keyPath(key), "must be one of " + list + "; got '" + s + "'");
}

std::string Params::choice(const std::string& key, const std::string& fallback,
                           const std::vector<std::string>& allowed) const {
  return optional(key) ? choice(key, allowed) : fallback;
}

std::vector<double> Params::numbers(const std::string& key, int count, Range range) const {
  YAML::Node v = require(key);
  std::string p = keyPath(key);
  if (!v.IsSequence()) throw ConfigError(p, std::string("must be a list of numbers, got ") + typeOf(v));
  if (count >= 0 && static_cast<int>(v.size()) != count)
    throw ConfigError(p, "must be a list of " + std::to_string(count) + " numbers, got " + std::to_string(v.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(toNumber(v[i], p + "." + std::to_string(i), range));
  return out;
}

std::vector<double> Params::numbers(const std::string& key, const std::vector<double>& fallback, int count,
                                    Range range) const {
  return optional(key) ? numbers(key, count, range) : fallback;
}

Params Params::child(const std::string& key) const {
  std::optional<YAML::Node> v = optional(key);
  std::string p = keyPath(key);
  if (v && !v->IsMap()) throw ConfigError(p, std::string("must be a map of keys, got ") + typeOf(*v));
  Params c;
  c.node_ = v ? *v : YAML::Node(YAML::NodeType::Map);
  c.path_ = p;
  c.read_ = read_;
  return c;
}

std::vector<Params> Params::list(const std::string& key, bool required) const {
  std::optional<YAML::Node> ov = required ? std::optional<YAML::Node>(require(key)) : optional(key);
  std::vector<Params> out;
  if (!ov) return out;
  YAML::Node v = *ov;
  std::string p = keyPath(key);
  if (!v.IsSequence()) throw ConfigError(p, std::string("must be a list, got ") + typeOf(v));
  for (std::size_t i = 0; i < v.size(); ++i) {
    Params c;
    c.node_ = v[i];
    c.path_ = p + "." + std::to_string(i);
    c.read_ = read_;
    mark(c.path_);
    out.push_back(c);
  }
  return out;
}

namespace {
// A map key as a name. YAML allows any node as a key ("? [a, b]: 1"); as<std::string>() would
// throw a yaml-cpp exception past every catch (found by tests/fuzz/fuzz_scene).
std::string keyName(const YAML::Node& key, const std::string& path) {
  if (key.IsScalar()) return key.Scalar();
  throw ConfigError(path, std::string("a key must be a plain name, got ") + (key.IsNull() ? "an empty key" : typeOf(key)));
}
}  // namespace

std::vector<std::string> Params::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (auto it = node_.begin(); it != node_.end(); ++it) out.push_back(keyName(it->first, path_));
  return out;
}

void Params::accept(const std::string& key) const {
  mark(keyPath(key));
  mark(keyPath(key).insert(0, 1, '!'));  // the whole subtree is handled elsewhere
}

void Params::finishNode(const YAML::Node& node, const std::string& path) const {
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      std::string key = keyName(it->first, path);
      std::string p = path.empty() ? key : path + "." + key;
      if (!read_->count(p)) throw ConfigError(p, "unknown key");
      if (!read_->count(std::string(p).insert(0, 1, '!'))) finishNode(it->second, p);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      std::string p = path + "." + std::to_string(i);
      // Elements of a list of numbers are read as a whole; lists of maps are read per element.
      if (node[i].IsMap() && read_->count(p)) finishNode(node[i], p);
    }
  }
}

void Params::finish() const {
  if (!read_) return;
  finishNode(node_, path_);
}

YAML::Node parseYaml(const std::string& text, const std::string& what) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError("", what + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
}

std::array<bool, 3> readComponents(const Params& p, const std::string& key, int dim) {
  const std::string letters = dim == 3 ? "x, y, z" : "x, y";
  const std::string s = p.string(key, dim == 3 ? "xyz" : "xy");
  if (s.empty()) p.fail(key, "empty: name components, e.g. " + std::string(dim == 3 ? "xyz or z" : "xy or y"));
  std::array<bool, 3> c{false, false, false};
  for (char ch : s) {
    const int d = ch - 'x';
    if (d < 0 || d >= dim) p.fail(key, "letters " + letters + " only (got '" + s + "')");
    c[static_cast<std::size_t>(d)] = true;
  }
  return c;
}

AxisBox readAxisBox(const Params& box, int dim) {
  const auto lo = box.numbers("min", -1);
  const auto hi = box.numbers("max", -1);
  if (static_cast<int>(lo.size()) != dim) box.fail("min", "needs " + std::to_string(dim) + " numbers");
  if (static_cast<int>(hi.size()) != dim) box.fail("max", "needs " + std::to_string(dim) + " numbers");
  AxisBox b;
  const double inf = std::numeric_limits<double>::infinity();
  for (int d = 0; d < 3; ++d) {
    const auto i = static_cast<std::size_t>(d);
    b.min[i] = d < dim ? lo[i] : -inf;
    b.max[i] = d < dim ? hi[i] : inf;
    if (d < dim && !(b.max[i] >= b.min[i])) box.fail("max", "must not be below min");
  }
  return b;
}

std::array<double, 3> readVector(const Params& p, const std::string& key, int dim) {
  const auto v = p.numbers(key, -1);
  if (static_cast<int>(v.size()) != dim) p.fail(key, "needs " + std::to_string(dim) + " numbers");
  std::array<double, 3> out{0, 0, 0};
  for (int d = 0; d < dim; ++d) out[static_cast<std::size_t>(d)] = v[static_cast<std::size_t>(d)];
  return out;
}

}  // namespace floe
