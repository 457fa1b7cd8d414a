// Checkpoint/restart and record/replay through `floe`, as a user runs them:
//  - a run killed (SIGKILL of floe) after a checkpoint and resumed with --restart gives a
//    results.h5 bitwise identical to that of an uninterrupted run, and the same field files;
//  - `floe replay DIR --module NAME` reproduces each module of a recorded run bitwise, and
//    names the block and step where a module differs from its recording.
#include <catch2/catch.hpp>

#include <hdf5.h>

#include <filesystem>

#include "floe/h5.hpp"
#include "helpers.hpp"

using namespace floe::test;

namespace {

std::string oscillators(const std::string& out, const std::string& extra) {
  return bin("floe") + " run " + source("configs/oscillators.yaml") + " --out " + out + " --quiet " + extra;
}

// Changes one recorded value of /<path> (row, column) in traffic.h5.
void tamper(const std::string& file, const std::string& path, hsize_t row) {
  const floe::h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  REQUIRE(f.valid());
  const floe::h5::Id d(H5Dopen2(f, path.c_str(), H5P_DEFAULT));
  REQUIRE(d.valid());
  const floe::h5::Id fs(H5Dget_space(d));
  hsize_t start[2] = {row, 0}, count[2] = {1, 1};
  H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const floe::h5::Id ms(H5Screate_simple(2, count, nullptr));
  double v = 0;
  REQUIRE(H5Dread(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, &v) >= 0);
  v = v * (1 + 1e-12) + 1e-300;
  REQUIRE(H5Dwrite(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, &v) >= 0);
}

}  // namespace

TEST_CASE("a run killed after a checkpoint resumes with --restart to a bitwise identical results.h5") {
  std::string dir = tempDir("restart");
  const std::string steps = "--set time.steps=6000 --set output.fields=1000";
  Result ref = sh(oscillators(dir + "/ref", steps));
  REQUIRE(ref.status == 0);

  // Killed (SIGKILL, no chance to clean up) once a checkpoint exists.
  Result killed = sh(std::string("(").append(oscillators(dir + "/run", steps + " --checkpoint-every 700") +
                     " & FP=$!; while [ ! -f " + dir + "/run/checkpoints/latest ]; do sleep 0.02; done; "
                     "sleep 0.3; kill -9 $FP; wait $FP; echo rc=$?)"));
  INFO(killed.output);
  REQUIRE(std::filesystem::exists(dir + "/run/checkpoints/latest"));
  REQUIRE_FALSE(std::filesystem::exists(dir + "/run/summary.json"));

  Result resumed = sh(bin("floe") + " run --restart " + dir + "/run --quiet");
  INFO(resumed.output);
  REQUIRE(resumed.status == 0);
  CHECK(resumed.output.find("restarted from") != std::string::npos);
  CHECK(readFile(dir + "/run/results.h5") == readFile(dir + "/ref/results.h5"));
  for (const char* m : {"left", "right"}) {
    std::string f = std::string("/step_6/displacement");
    CHECK(readDataset(dir + "/run/" + m + "_fields.h5", f) == readDataset(dir + "/ref/" + m + "_fields.h5", f));
    CHECK(readFile(dir + "/run/" + m + ".xdmf") == readFile(dir + "/ref/" + m + ".xdmf"));
  }
  // A completed run restarted again from its last checkpoint ends the same.
  Result again = sh(bin("floe") + " run --restart " + dir + "/run --quiet");
  REQUIRE(again.status == 0);
  CHECK(readFile(dir + "/run/results.h5") == readFile(dir + "/ref/results.h5"));
}

TEST_CASE("--restart refuses a directory without checkpoints and options that would change the run") {
  std::string dir = tempDir("restart-bad");
  REQUIRE(sh(oscillators(dir + "/plain", "--set time.steps=50")).status == 0);
  Result none = sh(bin("floe") + " run --restart " + dir + "/plain --quiet");
  CHECK(none.status == 1);
  CHECK(none.output.find("has no checkpoint") != std::string::npos);
  Result missing = sh(bin("floe") + " run --restart " + dir + "/nothing-here");
  CHECK(missing.status == 2);
  CHECK(missing.output.find("scene.yaml does not exist") != std::string::npos);
  Result with_set = sh(bin("floe") + " run --restart " + dir + "/plain --set time.steps=10");
  CHECK(with_set.status == 2);
  CHECK(with_set.output.find("--restart DIR takes the scene") != std::string::npos);
  Result bad_n = sh(oscillators(dir + "/x", "--checkpoint-every 0"));
  CHECK(bad_n.status == 2);
  CHECK(bad_n.output.find("--checkpoint-every must be a positive number") != std::string::npos);
}

TEST_CASE("floe replay reproduces each module of a recorded run bitwise and names a difference") {
  std::string dir = tempDir("replay");
  REQUIRE(sh(oscillators(dir + "/rec", "--record --set time.steps=400")).status == 0);
  REQUIRE(std::filesystem::exists(dir + "/rec/traffic.h5"));
  for (const char* m : {"left", "right"}) {
    Result r = sh(bin("floe") + " replay " + dir + "/rec --module " + m + " --quiet");
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find("\"passed\": true") != std::string::npos);
    CHECK(r.output.find("(bitwise)") != std::string::npos);
  }
  // One recorded output changed by one part in 1e12 at step 123: found, named, exit 1.
  tamper(dir + "/rec/traffic.h5", "/right/out/partner.force", 124);
  Result r = sh(bin("floe") + " replay " + dir + "/rec --module right --quiet");
  INFO(r.output);
  CHECK(r.status == 1);
  CHECK(r.output.find("right/partner.force first differs bitwise at step 123") != std::string::npos);
  // ... and accepted within a relative tolerance.
  Result tol = sh(bin("floe") + " replay " + dir + "/rec --module right --quiet --tolerance 1e-9");
  CHECK(tol.status == 0);

  Result unknown = sh(bin("floe") + " replay " + dir + "/rec --module middle");
  CHECK(unknown.status == 2);
  CHECK(unknown.output.find("no module 'middle' (it has left, right)") != std::string::npos);
  REQUIRE(sh(oscillators(dir + "/plain", "--set time.steps=10")).status == 0);
  Result unrecorded = sh(bin("floe") + " replay " + dir + "/plain --module left");
  CHECK(unrecorded.status == 1);
  CHECK(unrecorded.output.find("was the run made with --record?") != std::string::npos);
}
