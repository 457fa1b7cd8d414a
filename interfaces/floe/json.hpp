// JSON for floe's outputs (summary.json, --describe, floe replay / lindqvist / floes, the
// benchmark figures): nlohmann::json (Debian's nlohmann-json3-dev), ordered so that the keys
// stay in the order they are written.
#pragma once

#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace floe::json {

using Value = nlohmann::ordered_json;

// The text of a value: members on their own lines at `indent` > 0, one line at 0. Numbers in
// their shortest round-trip form; NaN and Inf are null; invalid UTF-8 in a string (a path) is
// replaced, never thrown.
std::string text(const Value& v, int indent = 2);
// One value's text (for messages): text(Value(x), 0).
inline std::string number(double v) { return text(Value(v), 0); }
// A module's number as a value: null when NaN or Inf; an integer when it is one (|v| < 2^53,
// not -0), so that counts read as integers (particles: 19780, not 19780.0).
Value real(double v);
inline std::string quote(const std::string& s) { return text(Value(s), 0); }

// A module's named results (finalize()) as an object of summary.json members, in the order of
// the names: a plain name is a number; names "a[0]", "a[1]", ... form the array "a" (indices
// 0..n-1, a missing one is null) and names "a/b", "a/c", ... the object "a" ({"b": .., "c": ..}),
// at the place of the group's first name. NaN and Inf are null. A name used both plainly and as
// a group is an error (std::invalid_argument).
Value results(const std::map<std::string, double>& r);

}  // namespace floe::json
