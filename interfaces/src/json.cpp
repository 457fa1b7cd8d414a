#include "floe/json.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

namespace floe::json {

std::string text(const Value& v, int indent) {
  return v.dump(indent > 0 ? indent : -1, ' ', false, Value::error_handler_t::replace);
}

Value real(double v) {
  if (!std::isfinite(v)) return nullptr;
  if (v == std::floor(v) && std::fabs(v) < 9007199254740992.0 && !(v == 0 && std::signbit(v)))
    return static_cast<std::int64_t>(v);
  return v;
}

Value results(const std::map<std::string, double>& r) {
  Value out = Value::object();
  for (const auto& [key, v] : r) {
    const std::size_t slash = key.find('/'), bracket = key.find('[');
    char kind = 0;  // 0 plain, '[' array, '/' object
    std::string name = key, member;
    std::size_t index = 0;
    if (slash != std::string::npos && (bracket == std::string::npos || slash < bracket)) {
      kind = '/', name = key.substr(0, slash), member = key.substr(slash + 1);
    } else if (bracket != std::string::npos && key.back() == ']') {
      char* end = nullptr;
      const std::string digits = key.substr(bracket + 1, key.size() - bracket - 2);
      const unsigned long i = std::strtoul(digits.c_str(), &end, 10);
      if (!digits.empty() && end && *end == '\0') kind = '[', name = key.substr(0, bracket), index = i;
    }
    const bool seen = out.contains(name);
    if (seen) {
      const Value& g = out[name];
      const char was = g.is_array() ? '[' : g.is_object() ? '/' : 0;
      if (was != kind)
        throw std::invalid_argument("result '" + name + "' is reported both as a number and as an array or object");
    }
    if (kind == 0) {
      out[name] = real(v);
    } else if (kind == '/') {
      if (!seen) out[name] = Value::object();
      out[name][member] = real(v);
    } else {
      if (!seen) out[name] = Value::array();
      Value& a = out[name];
      while (a.size() <= index) a.push_back(nullptr);  // a missing index stays null
      a[index] = real(v);
    }
  }
  return out;
}

}  // namespace floe::json
