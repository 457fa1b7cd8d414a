// Scene validation by `floe check` and `floe run`: one error naming file, line and key, exit 1,
// and no output directory for a scene that is refused.
#include <catch2/catch.hpp>

#include <filesystem>
#include <regex>

#include "helpers.hpp"

using namespace floe::test;

namespace {

std::string oscillators() { return readFile(source("configs/oscillators.yaml")); }

std::string withReplaced(std::string s, const std::string& from, const std::string& to) {
  auto pos = s.find(from);
  REQUIRE(pos != std::string::npos);
  return s.replace(pos, from.size(), to);
}

int lineOf(const std::string& text, const std::string& needle) {
  auto pos = text.find(needle);
  REQUIRE(pos != std::string::npos);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

}  // namespace

TEST_CASE("every shipped scene in configs/ passes floe check (setup, stable dt, mappings)", "[scene][configs]") {
  // The ready-to-run scenes are a contract: each must configure, set up, pass its time-step
  // check and build its mappings with the modules as they are now.
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(source("configs"))) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    Result r = sh(bin("floe") + " check " + e.path().string());
    INFO(e.path().filename().string() << ": " << r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find(": valid (") != std::string::npos);
  }
  CHECK(n >= 11);
}

TEST_CASE("floe check accepts the shipped oscillators scene", "[scene]") {
  Result r = sh(bin("floe") + " check " + source("configs/oscillators.yaml"));
  INFO(r.output);
  CHECK(r.status == 0);
  CHECK(r.output.find("valid") != std::string::npos);
}

TEST_CASE("floe check refuses a time step above the stable limit; --quick checks the configuration only", "[scene]") {
  Result r = sh(bin("floe") + " check " + source("configs/oscillators.yaml") + " --set time.dt=1");
  INFO(r.output);
  CHECK(r.status == 1);
  CHECK(r.output.find("time.dt: 1 s is above the stable limit 0.0894427 s of module 'right'") != std::string::npos);
  Result quick = sh(bin("floe") + " check " + source("configs/oscillators.yaml") + " --set time.dt=1 --quick");
  INFO(quick.output);
  CHECK(quick.status == 0);
  CHECK(quick.output.find("configuration only (--quick)") != std::string::npos);
  const std::string never = tempDir("quick-run") + "/never";
  Result bad = sh(bin("floe") + " run " + source("configs/oscillators.yaml") + " --out " + never + " --quick");
  CHECK(bad.status == 2);
  CHECK(!std::filesystem::exists(never));
}

TEST_CASE("a misspelled key is named with its line, in orchestrator and module sections", "[scene]") {
  std::string dir = tempDir("scene");
  SECTION("module key (validated by the module)") {
    std::string text = withReplaced(oscillators(), "    stiffness: 100.0    # N/m", "    stifness: 100.0");
    writeFile(dir + "/s.yaml", text);
    Result r = sh(bin("floe") + " check " + dir + "/s.yaml");
    INFO(r.output);
    CHECK(r.status == 1);
    int line = lineOf(text, "stifness");
    CHECK(r.output.find("s.yaml:" + std::to_string(line) +
                        ": modules.left.stifness: unknown key (did you mean 'stiffness'? it is required)") !=
          std::string::npos);
    // An optional key misspelt.
    text = withReplaced(oscillators(), "    spacing: 1.0\n    wall", "    spacng: 1.0\n    wall");
    writeFile(dir + "/s.yaml", text);
    r = sh(bin("floe") + " check " + dir + "/s.yaml");
    CHECK(r.status == 1);
    CHECK(r.output.find("s.yaml:" + std::to_string(lineOf(text, "spacng")) + ": modules.left.spacng: unknown key") !=
          std::string::npos);
  }
  SECTION("orchestrator key") {
    std::string text = withReplaced(oscillators(), "  safety: 0.5", "  safty: 0.5");
    writeFile(dir + "/s.yaml", text);
    Result r = sh(bin("floe") + " check " + dir + "/s.yaml");
    INFO(r.output);
    CHECK(r.status == 1);
    CHECK(r.output.find("s.yaml:" + std::to_string(lineOf(text, "safty")) + ": time.safty: unknown key") !=
          std::string::npos);
  }
  SECTION("a required module key is missing") {
    std::string text = withReplaced(oscillators(), "    mass: 1.0           # kg\n", "");
    writeFile(dir + "/s.yaml", text);
    Result r = sh(bin("floe") + " check " + dir + "/s.yaml");
    INFO(r.output);
    CHECK(r.status == 1);
    CHECK(r.output.find("modules.left.mass: required key is missing") != std::string::npos);
  }
}

TEST_CASE("bad values are refused before anything runs, and leave no output directory", "[scene]") {
  std::string dir = tempDir("values");
  struct Case { std::string from, to, expect; };
  std::vector<Case> cases = {
      {"    mass: 1.0           # kg", "    mass: -1.0", "modules.left.mass: must be > 0, got -1.0"},
      {"    mass: 1.0           # kg", "    mass: .nan", "modules.left.mass: must be a finite number"},
      {"    masses: 5\n    mass: 1.0           # kg", "    masses: five\n    mass: 1.0", "modules.left.masses: must be an integer"},
      {"  steps: 2000", "  steps: -3", "time.steps: must be in"},
      {"    mapping: identity\n  - from: right", "    mapping: bilinear\n  - from: right", "exchanges.0.mapping: must be one of"},
      {"  - from: left/end.displacement", "  - from: left/ends.displacement", "module 'left' (oscillator) has no mesh 'ends'"},
      {"  - from: left/end.displacement", "  - from: left/end.velocity", "mesh left/end has no field 'velocity'"},
      {"  - from: left/end.displacement", "  - from: nobody/end.displacement", "no module instance named 'nobody'"},
      {"    exec: floe-oscillator\n    masses: 5\n    mass: 1.0           # kg\n    stiffness: 100.0    # N/m\n    origin: 0.0",
       "    exec: floe-oscilator\n    masses: 5\n    mass: 1.0\n    stiffness: 100.0\n    origin: 0.0",
       "modules.left.exec: executable 'floe-oscilator' not found"},
      {"  dt: auto", "  dt: 1.0", "time.dt: 1 s is above the stable limit 0.0894427 s of module 'right'"},
      {"time:\n  dt: auto\n  safety: 0.5\n  steps: 2000", "time: [1, 2]", "time: must be a map"},
      {"  steps: 2000", "  steps: [1]", "time.steps: must be an integer"},
  };
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.expect) {
      std::string text = withReplaced(oscillators(), c.from, c.to);
      writeFile(dir + "/bad.yaml", text);
      std::string out = dir + "/out";
      Result r = sh(bin("floe") + " run " + dir + "/bad.yaml --out " + out);
      INFO(r.output);
      CHECK(r.status == 1);
      CHECK(r.output.find(c.expect) != std::string::npos);
      CHECK(r.output.find("bad.yaml") != std::string::npos);
      CHECK(!std::filesystem::exists(out));
    }
  }
}

TEST_CASE("a duplicate key is an error naming both lines", "[scene]") {
  std::string dir = tempDir("dup");
  writeFile(dir + "/s.yaml", "modules:\n  a: {exec: floe-oscillator, masses: 2, mass: 1, stiffness: 1}\ntime:\n  steps: 1\n  steps: 2\n");
  Result r = sh(bin("floe") + " check " + dir + "/s.yaml");
  INFO(r.output);
  CHECK(r.status == 1);
  CHECK(r.output.find("s.yaml:5: time.steps: duplicate key (first on line 4)") != std::string::npos);
}

TEST_CASE("a module's configuration error is reported once, by floe", "[scene]") {
  Result r = sh(bin("floe") + " check " + source("configs/oscillators.yaml") + " --set modules.left.mass=-1");
  CHECK(r.status == 1);
  CHECK(r.output.find("must be > 0") == r.output.rfind("must be > 0"));
}

TEST_CASE("YAML syntax errors name the line", "[scene]") {
  std::string dir = tempDir("syntax");
  writeFile(dir + "/s.yaml", "modules:\n  a: {exec: floe-oscillator\ntime: {steps: 1}\n");
  Result r = sh(bin("floe") + " check " + dir + "/s.yaml");
  CHECK(r.status == 1);
  CHECK(std::regex_search(r.output, std::regex("s\\.yaml:[0-9]+: YAML syntax error")));
}

TEST_CASE("--set overrides any key and is validated like the file", "[scene]") {
  std::string dir = tempDir("set");
  Result ok = sh(bin("floe") + " run " + source("configs/oscillators.yaml") + " --out " + dir +
                 "/o --set time.steps=10 --set modules.left.mass=2.0 --quiet");
  INFO(ok.output);
  REQUIRE(ok.status == 0);
  CHECK(readFile(dir + "/o/summary.json").find("\"steps\": 10") != std::string::npos);
  CHECK(readFile(dir + "/o/scene.yaml").find("mass: 2.0") != std::string::npos);
  Result bad = sh(bin("floe") + " check " + source("configs/oscillators.yaml") + " --set modules.left.mass=-2");
  CHECK(bad.status == 1);
  CHECK(bad.output.find("(--set modules.left.mass): modules.left.mass: must be > 0") != std::string::npos);
  Result unknown = sh(bin("floe") + " check " + source("configs/oscillators.yaml") + " --set modules.left.colour=red");
  CHECK(unknown.status == 1);
  CHECK(unknown.output.find("modules.left.colour: unknown key") != std::string::npos);
  Result index = sh(bin("floe") + " check " + source("configs/oscillators.yaml") + " --set exchanges.7.mapping=nearest");
  CHECK(index.status == 1);
  CHECK(index.output.find("not an index") != std::string::npos);
}

TEST_CASE("a launcher starts the module (taskset, srun, numactl): the run equals the plain one", "[scene]") {
  std::string dir = tempDir("launcher");
  // A launcher as a cluster's would be: it records its command line, takes its own two words
  // (--tag 1) and execs the module.
  writeFile(dir + "/launch.sh", "#!/bin/sh\necho \"$@\" > " + dir + "/launched.txt\nshift 2\nexec \"$@\"\n");
  REQUIRE(sh("chmod +x " + dir + "/launch.sh").status == 0);
  std::string run = bin("floe") + " run " + source("configs/oscillators.yaml") + " --quiet --set time.steps=100 --out ";
  Result launched = sh(run + dir + "/l --set 'modules.right.launcher=[" + dir + "/launch.sh, --tag, 1]'");
  INFO(launched.output);
  REQUIRE(launched.status == 0);
  const std::string line = readFile(dir + "/launched.txt");
  CHECK(line.rfind("--tag 1 " + bin("floe-oscillator") + " --connect ipc://", 0) == 0);
  CHECK(line.find("--name right --scene oscillators --supervised") != std::string::npos);
  Result plain = sh(run + dir + "/p");
  REQUIRE(plain.status == 0);
  for (const char* path : {"/right/u4", "/left/u4"})
    CHECK(readDataset(dir + "/l/results.h5", path) == readDataset(dir + "/p/results.h5", path));
  // A real one from util-linux: pinned to CPU 0.
  CHECK(sh(run + dir + "/t --set 'modules.right.launcher=[taskset, -c, 0]'").status == 0);

  Result missing = sh(run + dir + "/m --set 'modules.right.launcher=[no-such-launcher, -n, 1]'");
  CHECK(missing.status == 1);
  CHECK(missing.output.find("modules.right.launcher: executable 'no-such-launcher' not found") != std::string::npos);
  CHECK(!std::filesystem::exists(dir + "/m"));
  for (const std::string& bad : {std::string("modules.right.launcher=[]"), std::string("modules.right.launcher=srun")}) {
    Result r = sh(run + dir + "/b --set '" + bad + "'");
    INFO(bad << "\n" << r.output);
    CHECK(r.status == 1);
    CHECK(r.output.find("modules.right.launcher: must be a non-empty list of words") != std::string::npos);
  }
  // A module's --check takes its scene section as written, floe's keys (exec, launcher, ...)
  // included: they are floe's, never the module's.
  writeFile(dir + "/right.yaml", "exec: floe-oscillator\nlauncher: [taskset, -c, 0]\nmasses: 5\nmass: 1.0\n"
                                 "stiffness: 100.0\norigin: 5.0\nspacing: 1.0\ncouple: start\ncoupling_stiffness: 50.0\n");
  Result check = sh(bin("floe-oscillator") + " --check " + dir + "/right.yaml");
  INFO(check.output);
  CHECK(check.status == 0);
  Result by_hand = sh(run + dir + "/h --set modules.right.connect=tcp://127.0.0.1:5599 --set 'modules.right.launcher=[taskset, -c, 0]'");
  CHECK(by_hand.status == 1);
  CHECK(by_hand.output.find("modules.right.launcher: applies to a module floe starts") != std::string::npos);
}
