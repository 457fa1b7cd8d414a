// Each module alone (issue 5): a coupled PD-FEM beam run recorded with `floe run --record` is
// replayed one module at a time with `floe replay`. Our modules are deterministic, so the FEM
// and the PD module reproduce every recorded output bitwise. The implicit FEM, replayed on the
// recording of the explicit FEM's converged run, ends at the same interface displacement.
#include <catch2/catch.hpp>

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <vector>

#include "floe/h5.hpp"
#include "helpers.hpp"

using namespace floe::test;

namespace {

std::string beam(const std::string& out, const std::string& extra) {
  return bin("floe") + " run " + source("configs/beam_pdfem.yaml") + " --out " + out + " --quiet --record " + extra;
}

// The HDF5 element class of dataset `path` in `file` (H5T_INTEGER, H5T_FLOAT), and its values.
H5T_class_t datasetClass(const std::string& file, const std::string& path) {
  const floe::h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const floe::h5::Id d(H5Dopen2(f, path.c_str(), H5P_DEFAULT));
  return H5Tget_class(floe::h5::Id(H5Dget_type(d)));
}

// Rewrites dataset `path` as doubles, as a recording made before protocol version 2 stored it.
void rewriteAsDoubles(const std::string& file, const std::string& path) {
  const floe::h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  std::vector<std::int64_t> v;
  REQUIRE(floe::h5::readArray(f, path, v) == floe::h5::Read::Ok);
  H5Ldelete(f, path.c_str(), H5P_DEFAULT);
  REQUIRE(floe::h5::writeArray(f, path, std::span<const double>(std::vector<double>(v.begin(), v.end()))));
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

// PD adopts the hull's triangles (SET_MESH): the recording keeps the cells as integers
// (protocol version 2); a recording made before, with the cells as doubles, replays all the same.
TEST_CASE("a module fed an adopted mesh replays bitwise, also from a recording with the cells as doubles") {
  std::string dir = tempDir("replay-adopted");
  Result rec = sh(bin("floe") + " run " + source("configs/ship_ice_small.yaml") + " --out " + dir +
                  "/rec --quiet --record --set time.steps=40");
  INFO(rec.output);
  REQUIRE(rec.status == 0);
  const std::string traffic = dir + "/rec/traffic.h5", cells = "/pd/mesh/hull/cells";
  CHECK(datasetClass(traffic, cells) == H5T_INTEGER);
  const std::vector<double> before = readDataset(traffic, cells);
  REQUIRE(before.size() % 3 == 0);
  REQUIRE(!before.empty());
  for (const char* form : {"int64", "float64"}) {
    INFO("cells recorded as " << form);
    if (std::string(form) == "float64") {
      rewriteAsDoubles(traffic, cells);
      REQUIRE(datasetClass(traffic, cells) == H5T_FLOAT);
      CHECK(readDataset(traffic, cells) == before);
    }
    Result r = sh(bin("floe") + " replay " + dir + "/rec --module pd --quiet");
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find("\"passed\": true") != std::string::npos);
    CHECK(r.output.find("\"steps\": 40") != std::string::npos);
    CHECK(r.output.find("(bitwise)") != std::string::npos);
  }
}
