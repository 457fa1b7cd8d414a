// Short-range forces between PD particles (modules/pd/src/short_range.hpp): zero in intact
// material, two unbonded blocks thrown at each other bounce instead of passing through (they do
// pass through without the force), momentum is conserved exactly, the result does not depend on
// the thread count, and the module's stable dt includes the contact springs.
#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "floe/params.hpp"
#include "pd_module.hpp"
#include "pd_test_util.hpp"
#include "short_range.hpp"

using namespace floe::pd;

namespace {

// Two 4 x 4 x 4 blocks (dx = 1 m, delta = 3 m) 4.6 m apart along x (more than delta: no bonds
// between them), moving towards each other at `speed` each.
Config twoBlocks(double speed) {
  Config c = pdtest::block(3, 4, 4, 4, 1.0);
  c.youngs_modulus = 1e9;
  c.density = 900;
  Box b;
  b.lo = {7.6, 0, 0};
  b.hi = {11.6, 4, 4};
  c.regions.push_back(b);
  c.origin = {0, 0, 0};
  VectorRegion va, vb;
  va.box = c.regions[0];
  va.value = {speed, 0, 0};
  vb.box = b;
  vb.value = {-speed, 0, 0};
  c.initial_velocity = {va, vb};
  return c;
}

struct Run {
  double gap_min = 1e300;        // smallest x gap between the blocks' facing particles [m]
  double momentum_max = 0;       // largest |total x momentum| over the run [kg m/s]
  double vA = 0, vB = 0;         // final mean x velocity of each block
  double centreA = 0, centreB = 0;
  std::int64_t max_pairs = 0, max_contacts = 0;
  std::vector<double> u;         // final ux of every particle
};

Run collide(bool short_range, int threads, int steps = 800) {
  omp_set_num_threads(threads);
  Model m;
  const double speed = 20.0;
  m.build(twoBlocks(speed));
  ShortRange sr;
  sr.options.on = short_range;
  sr.setup(m);
  if (short_range) {
    CHECK(sr.listedPairs() == 0);  // not built before the first step
    m.external_forces = [&](std::array<std::vector<double>, 3>& f) { sr.apply(m, f); };
  }
  const double dt = 0.5 * m.stableTimeStep();
  m.initialize(dt);
  const auto& sites = m.particleSites();
  const double mass = m.config().density * m.particleVolume();
  Run r;
  for (int n = 0; n < steps; ++n) {
    m.step(static_cast<std::uint64_t>(n), dt);
    double maxA = -1e300, minB = 1e300, p = 0;
    for (std::uint32_t g : sites) {
      const double x = m.position(g)[0] + m.displacement()[0][g];
      if (m.position(g)[0] < 6) maxA = std::max(maxA, x);
      else minB = std::min(minB, x);
      p += mass * m.velocity()[0][g];
    }
    r.gap_min = std::min(r.gap_min, minB - maxA);
    r.momentum_max = std::max(r.momentum_max, std::abs(p));
    r.max_pairs = std::max(r.max_pairs, sr.pairs());
  }
  r.max_contacts = sr.maxContacts();
  int nA = 0, nB = 0;
  for (std::uint32_t g : sites) {
    const bool a = m.position(g)[0] < 6;
    const double x = m.position(g)[0] + m.displacement()[0][g];
    (a ? r.vA : r.vB) += m.velocity()[0][g];
    (a ? r.centreA : r.centreB) += x;
    (a ? nA : nB)++;
    r.u.push_back(m.displacement()[0][g]);
  }
  r.vA /= nA;
  r.vB /= nB;
  r.centreA /= nA;
  r.centreB /= nB;
  return r;
}

}  // namespace

TEST_CASE("short-range: no force and no listed pair in intact (even strained) material", "[pd][short_range]") {
  Model m;
  Config c = pdtest::block(3, 8, 6, 4, 0.5);
  m.build(c);
  // A uniform 0.3 % compression along x: beyond the PD compressive limit of ice, far from the
  // 10 % a bonded pair needs to come within d_ij = 0.9 |xi|.
  for (std::uint32_t g : m.particleSites()) m.ux()[g] = -0.003 * m.position(g)[0];
  ShortRange sr;
  sr.options.on = true;
  sr.setup(m);
  std::array<std::vector<double>, 3> f;
  for (auto& v : f) v.assign(m.siteCount(), 0.0);
  sr.apply(m, f);
  CHECK(sr.listedPairs() == 0);
  CHECK(sr.pairs() == 0);
  for (auto& v : f)
    for (double x : v) CHECK(x == 0.0);
}

TEST_CASE("short-range: unbonded blocks bounce instead of passing through; momentum is conserved", "[pd][short_range]") {
  const Run free = collide(false, 1);
  INFO("without short-range: centres " << free.centreA << " / " << free.centreB);
  CHECK(free.centreA > free.centreB);  // the blocks passed through each other
  const Run hit = collide(true, 1);
  INFO("with short-range: gap min " << hit.gap_min << " m, v " << hit.vA << " / " << hit.vB << " m/s, pairs "
                                    << hit.max_pairs);
  CHECK(hit.max_pairs >= 16);            // the 4 x 4 facing particles touched
  CHECK(hit.max_contacts >= 1);          // each has a few partners, fewer than the dt assumes
  CHECK(hit.max_contacts <= 12);
  CHECK(hit.gap_min > 0.5);              // never closer than half a spacing (d_ij = 1.35 m)
  CHECK(hit.gap_min < 1.35);             // but they did come within the contact distance
  CHECK(hit.centreA < hit.centreB);
  CHECK(hit.vA < -10.0);                 // bounced back: 20 m/s in, mostly elastic
  CHECK(hit.vB > 10.0);
  CHECK(hit.vA == Approx(-hit.vB).epsilon(1e-9));
  // Pair forces are exactly antisymmetric: total momentum (initially 0) stays at round-off.
  const double p0 = 64 * 900.0 * 20.0;
  CHECK(hit.momentum_max < 1e-9 * p0);
}

TEST_CASE("short-range: results do not depend on the thread count", "[pd][short_range]") {
  const Run one = collide(true, 1, 400);
  const Run two = collide(true, 2, 400);
  CHECK(one.max_pairs > 0);
  REQUIRE(one.u.size() == two.u.size());
  CHECK(std::memcmp(one.u.data(), two.u.data(), one.u.size() * sizeof(double)) == 0);
}

TEST_CASE("short-range: the module's stable dt includes max_contacts contact springs (eq. 14)", "[pd][short_range]") {
  const char* base = R"(dimension: 3
dx: 0.5
threads: 1
origin: [0.0, 0.0, -0.8722]
material: {youngs_modulus: 6.83e9, density: 894, critical_stretch: 4.334e-4, compressive_factor: 4}
regions: [{min: [0.0, 0.0, -0.8722], max: [6.0, 4.0, 0.1278]}]
)";
  auto stable = [&](const std::string& extra) {
    PdModule m;
    m.configure(floe::Params(floe::parseYaml(std::string(base) + extra, "test"), "modules.pd"));
    m.setup();
    return m.stableTimeStep();
  };
  const double dt0 = stable(""), dt1 = stable("short_range: {coefficient: 15}\n");
  const double dt2 = stable("short_range: {coefficient: 15, max_contacts: 6}\n");
  PdModule m;
  m.configure(floe::Params(floe::parseYaml(base, "test"), "modules.pd"));
  m.setup();
  const double ksr = 12 * 15 * m.model().micromodulus() * m.model().particleVolume() / m.model().horizon();
  CHECK(dt1 == Approx(1.0 / std::sqrt(1.0 / (dt0 * dt0) + ksr / (2 * 894.0))).epsilon(1e-12));
  CHECK(dt1 < dt2);
  CHECK(dt2 < dt0);
  // a bad key is named
  CHECK_THROWS_WITH(stable("short_range: {coefficent: 15}\n"), Catch::Contains("coefficent"));
  CHECK_THROWS_WITH(stable("short_range: {coefficient: -1}\n"), Catch::Contains("coefficient"));
}
