// Checkpoint/restart of the physics modules through `floe` (issue 7): a PD run with cracks, PD
// with the hull in contact, and the coupled PD-FEM beam (both FEM solvers), checkpointed and resumed from their last checkpoint, give a
// results.h5 bitwise identical to an uninterrupted run. (The orchestrator's own test kills
// floe with SIGKILL: tests/unit/orchestrator/test_restart.cpp.)
#include <catch2/catch.hpp>

#include <filesystem>

#include "helpers.hpp"

using namespace floe::test;

namespace {

void checkRestart(const std::string& tag, const std::string& scene, const std::string& sets, int every) {
  std::string dir = tempDir(tag);
  auto run = [&](const std::string& out, const std::string& extra) {
    return sh(bin("floe") + " run " + source(scene) + " --out " + dir + "/" + out + " --quiet " + sets + " " + extra);
  };
  Result ref = run("ref", "");
  INFO(ref.output);
  REQUIRE(ref.status == 0);
  Result ck = run("ck", "--checkpoint-every " + std::to_string(every));
  INFO(ck.output);
  REQUIRE(ck.status == 0);
  // Resumed from the last checkpoint, the run ends as the uninterrupted one, byte for byte.
  Result again = sh(bin("floe") + " run --restart " + dir + "/ck --quiet");
  INFO(again.output);
  REQUIRE(again.status == 0);
  CHECK(again.output.find("restarted from") != std::string::npos);
  CHECK(readFile(dir + "/ck/results.h5") == readFile(dir + "/ref/results.h5"));
}

}  // namespace

TEST_CASE("PD plate with a growing crack: restart is bitwise") {
  checkRestart("restart-plate", "configs/plate_crack_pd.yaml", "--set time.steps=600", 250);
}

TEST_CASE("PD ice and the hull in contact: restart is bitwise") {
  checkRestart("restart-ship", "configs/ship_ice_small.yaml",
               "--set modules.hull.start_position=[0.3,0.0,0.0] --set time.steps=900 --set output.fields=300", 400);
}

TEST_CASE("coupled PD-FEM beam (explicit and implicit FEM): restart is bitwise") {
  const std::string steps = "--set time.steps=500 --set time.stop_when.min_steps=1000000";
  checkRestart("restart-beam", "configs/beam_pdfem.yaml", steps, 200);
  checkRestart("restart-beam-implicit", "configs/beam_pdfem.yaml", steps + " --set modules.fem.exec=floe-fem-implicit", 200);
}
