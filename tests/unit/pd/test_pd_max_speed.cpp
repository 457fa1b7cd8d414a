// The recorded scalar max_speed_m_per_s (PdModule::maxParticleSpeed): the largest |v| over the
// real particles on each recorded step, a local check beside the energy balance (docs/robustness.md).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "floe/params.hpp"
#include "pd_module.hpp"

namespace {

// A 10 x 6 x 4 block at dx = 0.1 m, Table 3 ice, ready to step at dt; `velocity` sets the
// initial velocity of the boxes given (YAML list).
std::unique_ptr<floe::pd::PdModule> block(const std::string& velocity, double dt) {
  const std::string yaml = "dimension: 3\ndx: 0.1\nhorizon_factor: 3\norigin: [0, 0, 0]\nthreads: 1\n"
                           "material: {youngs_modulus: 6.83e9, poissons_ratio: 0.25, density: 894}\n"
                           "regions: [{min: [0, 0, 0], max: [1.0, 0.6, 0.4]}]\ninitial_velocity: " +
                           velocity + "\n";
  auto m = std::make_unique<floe::pd::PdModule>();
  m->configure(floe::Params(floe::parseYaml(yaml, "test_pd_max_speed"), "modules.pd"));
  m->setup();
  (void)m->couplingMesh("embedded");
  m->initialize(dt);
  return m;
}

// Step n, then the scalars it reports.
floe::Scalars advance(floe::pd::PdModule& m, int n, double dt, bool recorded) {
  floe::StepInfo info;
  info.step = static_cast<std::uint64_t>(n);
  info.time = n * dt;
  info.dt = dt;
  info.scalars_recorded = recorded;
  m.advance(info);
  floe::Scalars s;
  m.scalars(s);
  return s;
}

double scalar(const floe::Scalars& s, const std::string& name) {
  const auto& n = s.names();
  const auto it = std::find(n.begin(), n.end(), name);
  REQUIRE(it != n.end());
  return s.values()[static_cast<std::size_t>(it - n.begin())];
}

// |v| of the fastest real particle, written out.
double fastest(const floe::pd::Model& model) {
  double vmax = 0;
  const auto& v = model.velocity();
  for (const auto g : model.particleSites())
    vmax = std::max(vmax, std::sqrt(v[0][g] * v[0][g] + v[1][g] * v[1][g] + v[2][g] * v[2][g]));
  return vmax;
}

}  // namespace

TEST_CASE("max_speed_m_per_s: a rigid translation at (3, 4, 0) m/s reads 5 m/s exactly", "[pd][guard]") {
  const double dt = 1e-6;
  const auto m = block("[{min: [0, 0, 0], max: [1.0, 0.6, 0.4], value: [3, 4, 0]}]", dt);
  for (int n = 0; n < 20; ++n)  // no bond is stretched: v stays (3, 4, 0)
    CHECK(scalar(advance(*m, n, dt, true), "max_speed_m_per_s") == 5.0);
}

TEST_CASE("max_speed_m_per_s: the fastest particle of a struck block, on recorded steps only", "[pd][guard]") {
  // The first two planes struck at 2 m/s along x: the bonds slow them and set the rest moving.
  const double dt = 5e-6;
  const auto m = block("[{min: [0, 0, 0], max: [0.2, 0.6, 0.4], value: [2, 0, 0]}]", dt);
  double last = -1;
  for (int n = 0; n < 60; ++n) {
    const bool recorded = n % 10 == 0;
    const double v = scalar(advance(*m, n, dt, recorded), "max_speed_m_per_s");
    INFO("step " << n);
    if (recorded) {
      CHECK(v == fastest(m->model()));
      CHECK(v > 0);
      CHECK(v <= 2.0 * (1 + 1e-12));  // no particle outruns the strike
      last = v;
    } else {
      CHECK(v == last);  // left at the last recorded step's value
    }
  }
  CHECK(last < 2.0);  // the struck planes have slowed
}
