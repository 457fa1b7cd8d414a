// Restart of floe-pd: a PdModule driven directly (the orchestrator's call order) is checkpointed
// at step k and continued to N; a second module built from the same scene restores the
// checkpoint and runs k..N. Displacements, velocities, damage, every per-step scalar, the
// finalize() results and the field-file datasets must be bitwise identical. Scenes: the
// Section 4.2 cracked plate (explicit, fracture during the run), an ADR block with a body
// force (energy: false), and a floating 3D sheet hit by a moving box hull (water, contact,
// fracture). A checkpoint of another resolution is refused.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "floe/checkpoint.hpp"
#include "helpers.hpp"
#include "floe/params.hpp"
#include "pd_module.hpp"
#include "pd_test_util.hpp"

namespace fs = std::filesystem;
using floe::pd::PdModule;

namespace {

std::string plateYaml(double dx) {
  char buf[2048];
  const double h = 0.025, layers = 3 * dx;
  std::snprintf(buf, sizeof buf, R"(dimension: 2
dx: %.17g
thickness: 1.0e-3
threads: 1
material: {youngs_modulus: 192.0e9, density: 8000, critical_stretch: 0.04472}
regions: [{min: [%.17g, %.17g], max: [%.17g, %.17g]}]
precracks: [{from: [-0.005, 0.0], to: [0.005, 0.0]}]
boundary:
  - {min: [%.17g, 0.0250001], max: [%.17g, %.17g], type: velocity, value: [0.0, 20.0], components: y}
  - {min: [%.17g, %.17g], max: [%.17g, -0.0250001], type: velocity, value: [0.0, -20.0], components: y}
)", dx, -h, -h - layers, h, h + layers, -h, h, h + layers, -h, -h - layers, h);
  return buf;
}

const char* kAdrYaml = R"(dimension: 3
dx: 1.0e-3
threads: 1
material: {youngs_modulus: 1.0e9, density: 900}
regions: [{min: [0, 0, 0], max: [0.012, 0.004, 0.004]}]
boundary: [{min: [0, 0, 0], max: [0.001, 0.004, 0.004], type: fixed}]
body_force: [{min: [0.011, 0, 0], max: [0.012, 0.004, 0.004], value: [0, 0, -1.0e7]}]
solver: adr
energy: false
)";

const char* kShipYaml = R"(dimension: 3
dx: 0.5
threads: 1
origin: [0.0, 0.0, -0.8722]
material: {youngs_modulus: 6.83e9, density: 894, fracture_toughness: 115.0e3, compressive_factor: 4}
regions: [{min: [0.0, 0.0, -0.8722], max: [6.0, 4.0, 0.1278]}]
boundary: [{min: [5.0, 0.0, -0.8722], max: [6.0, 4.0, 0.1278], type: fixed}]
water: {density: 1025, gravity: 9.81}
contact: {csh_factor: 5, friction: 0.15, radius_factor: 0.5}
)";

// A box hull x in [-2, -0.1] + v t, y in [1, 3], z in [-2, 2]: 8 vertices, 12 outward triangles.
struct BoxHull {
  double speed = 40.0;  // m/s in +x
  floe::CouplingMesh mesh() const { return pdtest::boxHull(-2.0, -0.1, 1.0, 3.0, -2.0, 2.0); }
  std::vector<double> positions(double t) const {
    auto p = mesh().points;
    for (std::size_t i = 0; i < p.size(); i += 3) p[i] += speed * t;
    return p;
  }
};

struct Scene {
  std::string yaml;
  bool hull = false;
};

struct Result {
  std::vector<std::vector<double>> scalars;  // per step
  std::vector<std::string> names;
  std::array<std::vector<double>, 3> u, v;
  std::vector<double> damage;
  std::map<std::string, double> final;
  std::int64_t broken = 0;
};

void start(PdModule& m, const Scene& s, double& dt) {
  m.configure(floe::Params(floe::parseYaml(s.yaml, "test"), "modules.pd"));
  m.setup();
  if (s.hull) m.adoptMesh("hull", BoxHull().mesh());
  (void)m.couplingMesh("embedded");
  if (s.hull) (void)m.couplingMesh("hull");
  if (dt == 0) dt = 0.8 * m.stableTimeStep();
  m.initialize(dt);
}

// Steps [from, to) in the orchestrator's order; outputs every `every` steps into dir.
void drive(PdModule& m, const Scene& s, double dt, std::uint64_t from, std::uint64_t to, std::uint64_t total,
           std::uint64_t every, const std::string& dir, Result& r) {
  std::vector<double> hforce(s.hull ? 24 : 0);
  for (std::uint64_t n = from; n < to; ++n) {
    if (s.hull) m.readData("hull", "position", BoxHull().positions(static_cast<double>(n) * dt));
    floe::StepInfo info;
    info.step = n;
    info.time = static_cast<double>(n) * dt;
    info.dt = dt;
    m.advance(info);
    std::vector<double> f;
    m.writeData("embedded", "force", f);
    if (s.hull) m.writeData("hull", "force", hforce);
    floe::Scalars sc;
    m.scalars(sc);
    r.names = sc.names();
    r.scalars.push_back(sc.values());
    if (s.hull) r.scalars.back().insert(r.scalars.back().end(), hforce.begin(), hforce.end());
    if ((n + 1) % every == 0) {
      floe::OutputRequest q;
      q.dir = dir;
      q.name = "pd";
      q.step = n + 1;
      q.time = static_cast<double>(n + 1) * dt;
      q.index = static_cast<int>((n + 1) / every - 1);
      q.last = n + 1 == total;
      m.writeOutput(q);
    }
  }
}

void collect(PdModule& m, Result& r) {
  for (int d = 0; d < 3; ++d) {
    r.u[d] = m.model().displacement()[d];
    r.v[d] = m.model().velocity()[d];
  }
  r.damage = m.model().damageField();
  r.broken = m.model().brokenBonds();
  r.final = pdtest::withoutWallTimes(m.finalize());
}

bool same(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Uninterrupted 0..N with a checkpoint at k, then a fresh module restored at k and run to N.
void checkRestart(const std::string& tag, const Scene& s, std::uint64_t N, std::uint64_t k, std::uint64_t every,
                  std::int64_t* broken_at_k = nullptr, std::int64_t* broken_at_n = nullptr,
                  std::map<std::string, double>* final_out = nullptr) {
  const fs::path root = floe::test::tempDir("pd-checkpoint-" + tag);
  fs::create_directories(root / "a");
  const std::string ckpt = (root / "pd_step.ckpt.h5").string();
  double dt = 0;
  Result a, b;
  {
    PdModule m;
    start(m, s, dt);
    drive(m, s, dt, 0, k, N, every, (root / "a").string(), a);
    m.saveCheckpoint(ckpt);
    if (broken_at_k) *broken_at_k = m.model().brokenBonds();
    drive(m, s, dt, k, N, N, every, (root / "a").string(), a);
    collect(m, a);
  }
  if (broken_at_n) *broken_at_n = a.broken;
  if (final_out) *final_out = a.final;
  // The restarted run finds the output directory as the first run left it (outputs past k
  // included: resume drops them and writes them again).
  fs::copy(root / "a", root / "b", fs::copy_options::recursive);
  {
    PdModule m;
    start(m, s, dt);
    m.restoreCheckpoint(ckpt);
    b.scalars.assign(a.scalars.begin(), a.scalars.begin() + static_cast<std::ptrdiff_t>(k));
    drive(m, s, dt, k, N, N, every, (root / "b").string(), b);
    collect(m, b);
  }
  REQUIRE(a.scalars.size() == N);
  REQUIRE(b.scalars.size() == N);
  REQUIRE(a.names == b.names);
  std::size_t bad = 0;
  for (std::uint64_t n = k; n < N; ++n)
    if (!same(a.scalars[n], b.scalars[n])) ++bad;
  INFO(tag << ": steps with different scalars after the restart: " << bad);
  CHECK(bad == 0);
  for (int d = 0; d < 3; ++d) {
    CHECK(same(a.u[d], b.u[d]));
    CHECK(same(a.v[d], b.v[d]));
  }
  CHECK(same(a.damage, b.damage));
  CHECK(a.broken == b.broken);
  REQUIRE(a.final.size() == b.final.size());
  for (const auto& [key, value] : a.final) {
    INFO(key);
    REQUIRE(b.final.count(key));
    CHECK(std::memcmp(&value, &b.final.at(key), sizeof(double)) == 0);
  }
  // Field files: the same XDMF and the same datasets of every output.
  CHECK(readText((root / "a" / "pd.xdmf").string()) == readText((root / "b" / "pd.xdmf").string()));
  for (std::uint64_t i = 0; i < N / every; ++i)
    for (const char* f : {"displacement", "damage"}) {
      const std::string name = "/step_" + std::to_string(i) + "/" + f;
      INFO(name);
      CHECK(same(floe::test::readDataset((root / "a" / "pd_fields.h5").string(), name),
                 floe::test::readDataset((root / "b" / "pd_fields.h5").string(), name)));
    }
}

}  // namespace

TEST_CASE("PD checkpoint: a restarted cracking plate continues bitwise", "[pd][checkpoint]") {
  std::int64_t at_k = 0, at_n = 0;
  checkRestart("plate", {plateYaml(0.5e-3), false}, 400, 200, 50, &at_k, &at_n);
  std::printf("plate restart: broken bonds %lld at the checkpoint (step 200), %lld at step 400\n",
              static_cast<long long>(at_k), static_cast<long long>(at_n));
  CHECK(at_k > 0);        // the checkpoint holds broken bonds
  CHECK(at_n > at_k + 100);  // and the crack grows after it
}

TEST_CASE("PD checkpoint: ADR state (damping, previous forces) restarts bitwise", "[pd][checkpoint]") {
  checkRestart("adr", {kAdrYaml, false}, 300, 117, 30);
}

TEST_CASE("PD checkpoint: floating sheet hit by a hull (water, contact, fracture) restarts bitwise", "[pd][checkpoint]") {
  std::int64_t at_k = 0, at_n = 0;
  checkRestart("ship", {kShipYaml, true}, 500, 250, 50, &at_k, &at_n);
  std::printf("ship restart: broken bonds %lld at the checkpoint (step 250), %lld at step 500\n",
              static_cast<long long>(at_k), static_cast<long long>(at_n));
  CHECK(at_n > 0);
}

TEST_CASE("PD checkpoint: crushing at the contact (crushing_failure: contact) restarts bitwise", "[pd][checkpoint]") {
  // The particles at the crushing limit at the checkpoint keep their bonds after the restart, and
  // those overrun after it are crushed as in the uninterrupted run.
  std::string yaml = kShipYaml;
  const std::string from = "contact: {csh_factor: 5, friction: 0.15, radius_factor: 0.5}";
  REQUIRE(yaml.find(from) != std::string::npos);
  yaml.replace(yaml.find(from), from.size(),
               "contact: {csh_factor: 5, friction: 0.15, radius_factor: 0.5, crushing_pressure: 1.0e6, "
               "crushing_failure: contact}");
  std::map<std::string, double> final;
  checkRestart("crushing", {yaml, true}, 500, 250, 50, nullptr, nullptr, &final);
  REQUIRE(final.count("contact_crushed_particles") == 1);
  std::printf("crushing restart: %.0f particles crushed by step 500\n", final["contact_crushed_particles"]);
  CHECK(final["contact_crushed_particles"] > 0);
}

TEST_CASE("PD checkpoint of another resolution is refused with a clear message", "[pd][checkpoint]") {
  const fs::path root = floe::test::tempDir("pd-checkpoint-refused");
  const std::string ckpt = (root / "coarse.h5").string();
  double dt = 0;
  {
    PdModule m;
    start(m, {plateYaml(1.0e-3), false}, dt);
    Result r;
    drive(m, {plateYaml(1.0e-3), false}, dt, 0, 5, 5, 1000, root.string(), r);
    m.saveCheckpoint(ckpt);
  }
  PdModule fine;
  double dt2 = dt;  // the same dt: only the lattice differs
  start(fine, {plateYaml(0.5e-3), false}, dt2);
  CHECK_THROWS_WITH(fine.restoreCheckpoint(ckpt), Catch::Contains("does not fit this model") &&
                                                      Catch::Contains("another resolution") &&
                                                      Catch::Contains("dx = 0.001 m") && Catch::Contains("dx = 0.0005 m"));
  // Not a PD checkpoint at all.
  const std::string other = (root / "other.h5").string();
  {
    floe::CheckpointWriter w(other, "floe-oscillator");
    w.commit();
  }
  CHECK_THROWS_WITH(fine.restoreCheckpoint(other), Catch::Contains("not 'floe-pd'"));
}

TEST_CASE("PD checkpoint: short-range forces between broken particles restart bitwise (the list is rebuilt)",
          "[pd][checkpoint][short_range]") {
  const std::string yaml = std::string(kShipYaml) + "short_range: {coefficient: 15}\n";
  checkRestart("ship_short_range", {yaml, true}, 500, 250, 50);
  // The run must exercise the force: broken particles came within the contact distance.
  PdModule m;
  double dt = 0;
  Result r;
  start(m, {yaml, true}, dt);
  const fs::path dir = floe::test::tempDir("pd-checkpoint-sr-pairs");
  drive(m, {yaml, true}, dt, 0, 500, 500, 500, dir.string(), r);
  collect(m, r);
  INFO("short_range_max_pairs " << r.final["short_range_max_pairs"]);
  CHECK(r.final["short_range_max_pairs"] > 0);
}
