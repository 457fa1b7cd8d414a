// The plate scene through the orchestrator (`floe run`), coarsened with --set.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "helpers.hpp"

using namespace floe::test;

TEST_CASE("plate_crack_pd scene runs through floe and the crack grows", "[pd][scene]") {
  for (const char* e : {"floe", "floe-pd"}) {
    INFO(bin(e) << " must be built (it is a dependency of this test)");
    REQUIRE(std::filesystem::exists(bin(e)));
  }
  const std::string out = tempDir("pd-scene");
  const std::string cmd = bin("floe") + " run " + source("configs/plate_crack_pd.yaml") + " --out " + out +
                          " --quiet --set modules.pd.dx=5.0e-4 --set time.steps=700";
  const Result r = sh(cmd);
  INFO(cmd << "\n" << r.output);
  REQUIRE(r.status == 0);
  const std::string s = readFile(out + "/summary.json");
  INFO(s);
  for (const char* key : {"crack_tip_left_m", "crack_tip_right_m", "crack_length_m", "broken_bonds", "max_damage"})
    REQUIRE(jsonHas(s, key));
  CHECK(jsonNumber(s, "crack_tip_left_m") < -0.007);  // grown beyond the initial tips (+-5 mm)
  CHECK(jsonNumber(s, "crack_tip_right_m") > 0.007);
  CHECK(jsonNumber(s, "broken_bonds") > 100);
  CHECK(std::filesystem::exists(out + "/pd.xdmf"));
}

// The strain energy is computed only on the steps whose scalars are recorded (STEP's
// kStepScalarsUnrecorded bit; docs/pd.md, "Stability guards"); elsewhere the grouped bond loop
// runs. A run recorded every 7 steps must hold, at those steps, bitwise the energies of a run
// recorded every step (where the energy is computed every step): the same forces on every step,
// and a fresh strain energy on every recorded one.
TEST_CASE("plate_crack_pd: strain energy on the recorded steps only, bitwise that of every step", "[pd][scene]") {
  for (const char* e : {"floe", "floe-pd"}) {
    INFO(bin(e) << " must be built (it is a dependency of this test)");
    REQUIRE(std::filesystem::exists(bin(e)));
  }
  auto run = [](int interval) {
    const std::string out = tempDir("pd-energy-" + std::to_string(interval));
    const std::string cmd = bin("floe") + " run " + source("configs/plate_crack_pd.yaml") + " --out " + out +
                            " --quiet --set modules.pd.dx=5.0e-4 --set time.steps=400 --set output.fields=0"
                            " --set output.interval=" + std::to_string(interval);
    const Result r = sh(cmd);
    INFO(cmd << "\n" << r.output);
    REQUIRE(r.status == 0);
    return out;
  };
  const std::string every = run(1), seventh = run(7);
  const auto step_all = readDataset(every + "/results.h5", "/step");
  const auto step_7 = readDataset(seventh + "/results.h5", "/step");
  REQUIRE(step_all.size() == 401);   // steps 0..400
  REQUIRE(step_7.size() == 59);      // 0, 7, ..., 399 and the last step, 400
  for (const char* name : {"strain_energy", "kinetic_energy", "total_energy", "bonds_broken_in_step"}) {
    INFO(name);
    const auto all = readDataset(every + "/results.h5", std::string("/pd/") + name);
    const auto sub = readDataset(seventh + "/results.h5", std::string("/pd/") + name);
    REQUIRE(sub.size() == step_7.size());
    for (std::size_t i = 0; i < sub.size(); ++i) {
      const auto s = static_cast<std::size_t>(step_7[i]);
      INFO("step " << s);
      REQUIRE(step_all[s] == step_7[i]);
      CHECK(sub[i] == all[s]);  // bitwise
    }
  }
  // The crack ran (bonds broke in the compared window), and the energy is not trivially zero.
  const auto broken = readDataset(every + "/results.h5", "/pd/bonds_broken_in_step");
  double total = 0;
  for (double b : broken) total += b;
  CHECK(total > 100);
  CHECK(readDataset(seventh + "/results.h5", "/pd/strain_energy").back() > 0);
}
