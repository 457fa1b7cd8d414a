// Scene regression (issue 14): every configs/*.yaml runs briefly through `floe run`, with the
// `--set` overrides of its sidecar tests/scenes/<name>.yaml, and must produce the summary.json
// keys the sidecar lists, within the tolerance of the reference where one exists. A scene
// without a sidecar (or a sidecar without a scene) fails the test. Format: tests/scenes/README.md.
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "helpers.hpp"

namespace fs = std::filesystem;
using namespace floe::test;

namespace {

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The names of the *.yaml files of a source folder, without the extension, sorted.
std::vector<std::string> yamlStems(const std::string& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(source(folder)))
    if (e.is_regular_file() && e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}
std::vector<std::string> sceneNames() { return yamlStems("configs"); }

// One key of a sidecar's `keys:` map.
void checkKey(const std::string& sidecar, const std::string& summary, const std::string& key, const YAML::Node& spec) {
  INFO(sidecar << ": keys." << key);
  REQUIRE((spec.IsMap() || spec.IsNull()));
  for (const auto& kv : spec) {
    const std::string k = kv.first.as<std::string>();
    INFO("unknown entry '" << k << "' (value, rel, abs, reference, min, max)");
    REQUIRE((k == "value" || k == "rel" || k == "abs" || k == "reference" || k == "min" || k == "max"));
  }
  REQUIRE(jsonHas(summary, key));
  const double v = jsonNumber(summary, key);
  INFO("summary.json: " << key << " = " << v);
  CHECK(std::isfinite(v));
  if (spec["value"]) {
    // A tolerance needs an independent reference (analytic, paper, a formula written out),
    // never a number copied from our own output.
    INFO("a value needs a reference (and rel or abs)");
    REQUIRE(spec["reference"]);
    REQUIRE(!spec["reference"].as<std::string>().empty());
    REQUIRE((spec["rel"] || spec["abs"]));
    const double ref = spec["value"].as<double>();
    const double tol = (spec["abs"] ? spec["abs"].as<double>() : 0.0) +
                       (spec["rel"] ? spec["rel"].as<double>() : 0.0) * std::abs(ref);
    INFO("reference " << ref << " +- " << tol << " (" << spec["reference"].as<std::string>() << ")");
    CHECK(std::abs(v - ref) <= tol);
  } else {
    INFO("rel/abs/reference belong to a value");
    REQUIRE(!(spec["rel"] || spec["abs"] || spec["reference"]));
  }
  if (spec["min"]) CHECK(v >= spec["min"].as<double>());
  if (spec["max"]) CHECK(v <= spec["max"].as<double>());
}

// The result names a module executable declares (`--describe`: Description::results).
std::set<std::string> declaredResults(const std::string& exec) {
  const Result r = sh(bin(exec) + " --describe 2>/dev/null");
  INFO(exec << " --describe:\n" << r.output);
  REQUIRE(r.status == 0);
  const YAML::Node d = YAML::Load(r.output);
  REQUIRE(d["results"]);
  std::set<std::string> names;
  for (const auto& n : d["results"]) names.insert(n.as<std::string>());
  return names;
}

// The summary.json members the orchestrator writes itself (orchestrator/src: the run's summary),
// beside the modules' results.
const std::set<std::string> kOrchestratorKeys = {"scene",  "steps",     "dt",         "simulated_s",
                                                  "wall_s", "stable_dt", "stopped_by", "retries"};

// Declared results that no shipped scene's short run produces, each with where it is tested.
const std::set<std::string> kNotInAnyScene = {
    // water.flow is in no shipped scene: tests/unit/pd/test_pd_water.cpp runs it and reads them
    "water_flow_max_iterations", "water_flow_max_pressure_Pa", "water_flow_grid_cells",
    // contact.crushing_pressure is off in every shipped scene: tests/unit/pd/test_pd_crushing.cpp
    // runs it and reads the key
    "contact_max_crushing_area_m2",
    "contact_crushed_particles",
};

// The top-level member names of a summary.json (flat object; nested values are skipped).
std::set<std::string> summaryKeys(const std::string& summary) {
  const YAML::Node s = YAML::Load(summary);
  std::set<std::string> keys;
  for (const auto& kv : s) keys.insert(kv.first.as<std::string>());
  return keys;
}

}  // namespace

TEST_CASE("every configs/*.yaml has a sidecar tests/scenes/<name>.yaml, and every sidecar a scene",
          "[scenes]") {
  const auto scenes = sceneNames(), sidecars = yamlStems("tests/scenes");
  REQUIRE(!scenes.empty());
  for (const auto& s : scenes) {
    INFO("configs/" << s << ".yaml has no sidecar tests/scenes/" << s
                    << ".yaml: add one with the --set overrides of a short run and its summary keys");
    CHECK(std::find(sidecars.begin(), sidecars.end(), s) != sidecars.end());
  }
  for (const auto& s : sidecars) {
    INFO("tests/scenes/" << s << ".yaml has no scene configs/" << s << ".yaml");
    CHECK(std::find(scenes.begin(), scenes.end(), s) != scenes.end());
  }
}

TEST_CASE("every scene's short run produces its summary keys, within tolerance of its references", "[scenes]") {
  for (const char* e : {"floe", "floe-pd", "floe-fem", "floe-fem-implicit", "floe-hull", "floe-oscillator"}) {
    INFO(bin(e) << " must be built (it is a dependency of this test)");
    REQUIRE(fs::exists(bin(e)));
  }
  const std::string dir = tempDir("scenes");
  // Catch runs this case once per scene section: what the sections found is kept across the
  // runs (static), and the last one checks that every declared result was produced.
  static std::map<std::string, std::set<std::string>> declared;  // exec -> Description::results
  static std::set<std::string> produced;
  static std::set<std::string> done;
  std::size_t scenes = 0;
  for (const std::string& name : sceneNames()) {
    const std::string sidecar = source("tests/scenes/" + name + ".yaml");
    if (!fs::exists(sidecar)) continue;  // the case above fails for it
    ++scenes;
    DYNAMIC_SECTION(name) {
      done.insert(name);
      const YAML::Node y = YAML::LoadFile(sidecar);
      INFO(sidecar);
      for (const auto& kv : y) {
        const std::string k = kv.first.as<std::string>();
        INFO("unknown top-level key '" << k << "' (set, keys)");
        REQUIRE((k == "set" || k == "keys"));
      }
      REQUIRE(y["keys"]);
      REQUIRE(y["keys"].IsMap());
      REQUIRE(y["keys"].size() > 0);
      std::string cmd = bin("floe") + " run " + source("configs/" + name + ".yaml") + " --out " + dir + "/" + name +
                        " --quiet";
      if (y["set"])
        for (const auto& s : y["set"]) cmd += " --set " + shellQuote(s.as<std::string>());
      const Result r = sh(cmd);
      std::printf("scene %-20s %6.1f s\n", name.c_str(), r.seconds);
      INFO(cmd << "\n" << r.output);
      REQUIRE(r.status == 0);
      const std::string summary = readFile(dir + "/" + name + "/summary.json");
      INFO(summary);
      for (const auto& kv : y["keys"]) checkKey(sidecar, summary, kv.first.as<std::string>(), kv.second);
      // Every summary member is the orchestrator's or a result one of the scene's modules declares
      // (Description::results, issue 14: the declared names must be the names returned).
      // A name two modules report is prefixed "<module>." (coupler.cpp); an exchange's `report:`
      // names the total it received.
      std::set<std::string> allowed = kOrchestratorKeys;
      std::map<std::string, std::set<std::string>> by_module;
      const YAML::Node scene = YAML::LoadFile(source("configs/" + name + ".yaml"));
      for (const auto& m : scene["modules"]) {
        const std::string exec = m.second["exec"].as<std::string>();
        if (!declared.count(exec)) declared[exec] = declaredResults(exec);
        allowed.insert(declared[exec].begin(), declared[exec].end());
        by_module[m.first.as<std::string>()] = declared[exec];
      }
      for (const auto& ex : scene["exchanges"])
        if (ex["report"]) allowed.insert(ex["report"]["name"].as<std::string>());
      for (const auto& k : summaryKeys(summary)) {
        std::string key = k;
        const auto dot = k.find('.');
        if (!allowed.count(k) && dot != std::string::npos && by_module.count(k.substr(0, dot)) &&
            by_module[k.substr(0, dot)].count(k.substr(dot + 1)))
          key = k.substr(dot + 1);
        INFO("summary.json member '" << k << "' is declared by none of the scene's modules (describe(): d.results)");
        CHECK((allowed.count(key) == 1 || key != k));
        produced.insert(key);
      }
    }
  }
  // And every declared result is produced by some scene (or is listed above with its test).
  if (done.size() < scenes) return;
  for (const auto& [exec, names] : declared)
    for (const auto& k : names) {
      INFO(exec << " declares '" << k << "', which no scene's short run writes to summary.json");
      CHECK((produced.count(k) == 1 || kNotInAnyScene.count(k) == 1));
    }
}
