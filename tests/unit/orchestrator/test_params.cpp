// The strict parameter reader: unknown keys, wrong types, ranges and NaN are errors naming the key.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "floe/energy_guard.hpp"
#include "floe/params.hpp"

using floe::ConfigError;
using floe::Params;
using floe::Range;

namespace {
Params load(const std::string& yaml) { return Params(YAML::Load(yaml), "modules.pd"); }

std::string keyOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.keyPath();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("values are read with defaults and ranges", "[params]") {
  Params p = load("dx: 0.25\nsteps: 10\nname: ice\nflag: true\nbox: [1, 2, 3]\nmat: {E: 6.83e9}\n");
  CHECK(p.number("dx", Range::positive()) == 0.25);
  CHECK(p.integer("steps", 0, 100) == 10);
  CHECK(p.string("name") == "ice");
  CHECK(p.boolean("flag"));
  CHECK(p.numbers("box", 3) == std::vector<double>{1, 2, 3});
  CHECK(p.child("mat").number("E") == 6.83e9);
  CHECK(p.number("missing", 7.0) == 7.0);
  CHECK_NOTHROW(p.finish());
}

TEST_CASE("an unknown key is reported with its full path", "[params]") {
  Params p = load("dx: 0.25\nmat: {E: 1, nuu: 0.3}\n");
  p.number("dx");
  Params m = p.child("mat");
  m.number("E");
  m.number("nu", 0.25);
  CHECK(keyOf([&] { p.finish(); }) == "modules.pd.mat.nuu");
  Params q = load("dxx: 1\n");
  CHECK(keyOf([&] { q.number("dx", 1.0); q.finish(); }) == "modules.pd.dxx");
}

TEST_CASE("wrong types, out-of-range values, NaN and Inf are refused", "[params]") {
  Params p = load("a: abc\nb: -1\nc: .nan\nd: .inf\ne: [1, 2]\nf: {x: 1}\ng: 2.5\nh: maybe\n");
  CHECK(keyOf([&] { p.number("a"); }) == "modules.pd.a");
  CHECK(keyOf([&] { p.number("b", Range::positive()); }) == "modules.pd.b");
  CHECK(keyOf([&] { p.number("c"); }) == "modules.pd.c");
  CHECK(keyOf([&] { p.number("d"); }) == "modules.pd.d");
  CHECK(keyOf([&] { p.numbers("e", 3); }) == "modules.pd.e");
  CHECK(keyOf([&] { p.number("f"); }) == "modules.pd.f");
  CHECK(keyOf([&] { p.integer("g", 0, 10); }) == "modules.pd.g");
  CHECK(keyOf([&] { p.boolean("h"); }) == "modules.pd.h");
  CHECK(keyOf([&] { p.number("zzz"); }) == "modules.pd.zzz");
  CHECK(keyOf([&] { p.choice("a", {"x", "y"}); }) == "modules.pd.a");
  try {
    p.number("b", Range::positive());
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()) == "modules.pd.b: must be > 0, got -1");
  }
}

TEST_CASE("lists of maps are checked element by element", "[params]") {
  Params p = load("boxes:\n  - {min: [0,0,0], max: [1,1,1]}\n  - {min: [0,0,0], maxx: [1,1,1]}\n");
  auto boxes = p.list("boxes");
  REQUIRE(boxes.size() == 2);
  for (auto& b : boxes) {
    b.numbers("min", 3);
    b.numbers("max", {1, 1, 1}, 3);
  }
  CHECK(keyOf([&] { p.finish(); }) == "modules.pd.boxes.1.maxx");
}

TEST_CASE("YAML syntax errors name the line", "[params]") {
  CHECK_THROWS_WITH(floe::parseYaml("a: 1\nb: [1, 2\n", "scene.yaml"), Catch::Contains("scene.yaml:"));
}

// The readers floe-pd and the FEM modules share (floe/params.hpp).
TEST_CASE("components, boxes and vectors: one reader for every module", "[params]") {
  auto what = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  Params p = load("c: xz\nempty: ''\nbad: xw\nbox: {min: [0, 1], max: [2, 3]}\nflat: {min: [0, 1, 2], max: [1, 1, 2]}\n"
                  "inv: {min: [0, 1], max: [2, 0]}\nv: [1, 2]\n");
  CHECK(floe::readComponents(p, "c", 3) == std::array<bool, 3>{true, false, true});
  CHECK(floe::readComponents(p, "absent", 3) == std::array<bool, 3>{true, true, true});  // all of dim
  CHECK(floe::readComponents(p, "absent", 2) == std::array<bool, 3>{true, true, false});
  CHECK(what([&] { floe::readComponents(p, "c", 2); }).find("letters x, y only (got 'xz')") != std::string::npos);
  CHECK(what([&] { floe::readComponents(p, "bad", 3); }).find("letters x, y, z only") != std::string::npos);
  CHECK(what([&] { floe::readComponents(p, "empty", 3); }).find("empty") != std::string::npos);
  CHECK(keyOf([&] { floe::readComponents(p, "bad", 3); }) == "modules.pd.bad");

  const floe::AxisBox b = floe::readAxisBox(p.child("box"), 2);
  CHECK(b.min[0] == 0);
  CHECK(b.max[1] == 3);
  CHECK(b.min[2] == -std::numeric_limits<double>::infinity());  // beyond dim: everything
  CHECK(b.max[2] == std::numeric_limits<double>::infinity());
  const floe::AxisBox f = floe::readAxisBox(p.child("flat"), 3);  // max == min is a plane: allowed
  CHECK(f.max[2] == 2);
  CHECK(keyOf([&] { floe::readAxisBox(p.child("inv"), 2); }) == "modules.pd.inv.max");
  CHECK(what([&] { floe::readAxisBox(p.child("inv"), 2); }).find("must not be below min") != std::string::npos);
  CHECK(keyOf([&] { floe::readAxisBox(p.child("box"), 3); }) == "modules.pd.box.min");  // needs 3 numbers
  CHECK(floe::readVector(p, "v", 2) == std::array<double, 3>{1, 2, 0});
  CHECK(keyOf([&] { floe::readVector(p, "v", 3); }) == "modules.pd.v");
}

// The energy-balance guard every time-integrating module uses (floe/energy_guard.hpp).
TEST_CASE("EnergyGuard: keys, work account and bound", "[params][guard]") {
  floe::EnergyGuard pd(2.0);
  pd.read(load("dx: 1\n"));  // no guard section: the module's defaults
  CHECK(pd.energyGrowth() == 2.0);
  CHECK(pd.window() == 1);
  floe::EnergyGuard g(10.0);
  Params p = load("guard: {energy_growth: 1, window: 5}\n");
  g.read(p);
  CHECK(g.energyGrowth() == 1.0);  // >= 1: 1 itself is allowed
  CHECK(g.window() == 5);
  CHECK(keyOf([&] { floe::EnergyGuard(2.0).read(load("guard: {energy_growth: 0.5}\n")); }) ==
        "modules.pd.guard.energy_growth");
  CHECK(keyOf([&] { floe::EnergyGuard(2.0).read(load("guard: {window: 0}\n")); }) == "modules.pd.guard.window");
  CHECK(keyOf([&] { floe::EnergyGuard(2.0).read(load("guard: {windows: 3}\n")); }) == "modules.pd.guard.windows");
  // Due after steps 4, 9, ... (0-based: every 5th step).
  CHECK_FALSE(g.due(0));
  CHECK(g.due(4));
  CHECK(g.due(9));
  // W = 3 - 5 + 4 = 2, sum |dW| = 12, largest W so far 3.
  floe::EnergyGuard w(2.0);
  w.start(10.0);
  for (double dw : {3.0, -5.0, 4.0}) w.addWork(dw);
  CHECK(w.work() == 2.0);
  CHECK(w.workAbs() == 12.0);
  CHECK(w.workMax() == 3.0);
  CHECK(w.bound(w.work(), 0.5) == 2.0 * (10.0 + 2.0) + 0.5);
  CHECK(w.bound(-7.0, 0.0) == 2.0 * 10.0);  // negative work supplies nothing
  w.start(1.0);  // a new E0 clears the account
  CHECK(w.work() == 0.0);
  CHECK(w.workMax() == 0.0);
}
