// Each module alone (issue 5): a coupled PD-FEM beam run recorded with `floe run --record` is
// replayed one module at a time with `floe replay`. Our modules are deterministic, so the FEM
// and the PD module reproduce every recorded output bitwise. The implicit FEM, replayed on the
// recording of the explicit FEM's converged run, ends at the same interface displacement.
#include <catch2/catch.hpp>

#include <filesystem>

#include "helpers.hpp"

using namespace floe::test;

namespace {

std::string beam(const std::string& out, const std::string& extra) {
  return bin("floe") + " run " + source("configs/beam_pdfem.yaml") + " --out " + out + " --quiet --record " + extra;
}

}  // namespace

TEST_CASE("replaying the FEM and the PD module of a recorded coupled beam reproduces them bitwise") {
  std::string dir = tempDir("replay-beam");
  // 200 steps of the relaxation (before convergence: every step still changes every field).
  Result rec = sh(beam(dir + "/rec", "--set time.steps=200 --set time.stop_when.min_steps=1000000"));
  INFO(rec.output);
  REQUIRE(rec.status == 0);
  for (const char* m : {"fem", "pd"}) {
    Result r = sh(bin("floe") + " replay " + dir + "/rec --module " + m + " --quiet");
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find("\"passed\": true") != std::string::npos);
    CHECK(r.output.find("\"steps\": 200") != std::string::npos);
    CHECK(r.output.find("(bitwise)") != std::string::npos);
  }
  // Another solver on the same inputs differs step by step (Newmark, not central difference):
  // a bitwise replay says where.
  Result other = sh(bin("floe") + " replay " + dir + "/rec --module fem --exec floe-fem-implicit --quiet");
  INFO(other.output);
  CHECK(other.status == 1);
  CHECK(other.output.find("fem/interface.displacement first differs bitwise at step") != std::string::npos);
}

TEST_CASE("the implicit FEM replayed on a recording of the explicit FEM ends at the same interface state") {
  std::string dir = tempDir("replay-implicit");
  Result rec = sh(beam(dir + "/rec", ""));  // to convergence (stop_when), about 3000 steps
  INFO(rec.output);
  REQUIRE(rec.status == 0);
  Result r = sh(bin("floe") + " replay " + dir + "/rec --module fem --exec floe-fem-implicit --tolerance 1e-4 "
                "--compare last --quiet");
  INFO(r.output);
  CHECK(r.status == 0);
  CHECK(r.output.find("\"passed\": true") != std::string::npos);
  CHECK(r.output.find("\"exec\": \"floe-fem-implicit\"") != std::string::npos);
}
