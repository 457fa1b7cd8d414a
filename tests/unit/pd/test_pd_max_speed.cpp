// The recorded scalar max_speed_m_per_s (PdModule::maxParticleSpeed): the largest |v| over the
// real particles on each recorded step, a local check beside the energy balance (docs/robustness.md).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "floe/params.hpp"
#include "pd_module.hpp"

namespace {

// A 10 x 6 x 4 block at dx = 0.1 m, Table 3 ice; `velocity` sets the initial velocity of the
// boxes given (YAML list).
std::string block(const std::string& velocity) {
  return "dimension: 3\ndx: 0.1\nhorizon_factor: 3\norigin: [0, 0, 0]\nthreads: 1\n"
         "material: {youngs_modulus: 6.83e9, poissons_ratio: 0.25, density: 894}\n"
         "regions: [{min: [0, 0, 0], max: [1.0, 0.6, 0.4]}]\ninitial_velocity: " +
         velocity + "\n";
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
  floe::pd::PdModule m;
  m.configure(floe::Params(floe::parseYaml(block("[{min: [0, 0, 0], max: [1.0, 0.6, 0.4], value: [3, 4, 0]}]"), "t"),
                           "modules.pd"));
  m.setup();
  (void)m.couplingMesh("embedded");
  const double dt = 1e-6;
  m.initialize(dt);
  for (int n = 0; n < 20; ++n) {
    floe::StepInfo info;
    info.step = static_cast<std::uint64_t>(n);
    info.time = n * dt;
    info.dt = dt;
    m.advance(info);
    floe::Scalars s;
    m.scalars(s);
    CHECK(scalar(s, "max_speed_m_per_s") == 5.0);  // no bond is stretched: v stays (3, 4, 0)
  }
}

TEST_CASE("max_speed_m_per_s: the fastest particle of a struck block, on recorded steps only", "[pd][guard]") {
  floe::pd::PdModule m;
  // The first two planes struck at 2 m/s along x: the bonds slow them and set the rest moving.
  m.configure(floe::Params(floe::parseYaml(block("[{min: [0, 0, 0], max: [0.2, 0.6, 0.4], value: [2, 0, 0]}]"), "t"),
                           "modules.pd"));
  m.setup();
  (void)m.couplingMesh("embedded");
  const double dt = 5e-6;
  m.initialize(dt);
  double last = -1;
  for (int n = 0; n < 60; ++n) {
    floe::StepInfo info;
    info.step = static_cast<std::uint64_t>(n);
    info.time = n * dt;
    info.dt = dt;
    info.scalars_recorded = n % 10 == 0;
    m.advance(info);
    floe::Scalars s;
    m.scalars(s);
    const double v = scalar(s, "max_speed_m_per_s");
    INFO("step " << n);
    if (info.scalars_recorded) {
      CHECK(v == fastest(m.model()));
      CHECK(v > 0);
      CHECK(v <= 2.0 * (1 + 1e-12));  // no particle outruns the strike
      last = v;
    } else {
      CHECK(v == last);  // left at the last recorded step's value
    }
  }
  CHECK(last < 2.0);  // the struck planes have slowed
}
