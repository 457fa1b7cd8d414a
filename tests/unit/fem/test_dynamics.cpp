// Eigen 3.4 AVX-512 kernels trip a false -Wmaybe-uninitialized in GCC 12.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Free vibration after a suddenly removed load, energy conservation, stable time step, and
// ADR through the orchestrator's global sums.
#include <catch2/catch.hpp>

#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "fem_test_util.hpp"

using namespace femtest;

namespace {

// Start from the static deflection under the tip load and remove the load at t = 0.
const std::string kRelease =
    "initial_state: static\ntractions: [{face: xmax, total: [0, 0, -0.64], until: 0}]\n";

// Period from the zero crossings of a signal (linear interpolation), over whole half periods.
double period(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> zc;
  for (std::size_t i = 1; i < y.size(); ++i)
    if ((y[i - 1] < 0) != (y[i] < 0)) zc.push_back(t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i]));
  if (zc.size() < 3) return 0;
  const std::size_t k = (zc.size() - 1) / 2 * 2;  // even number of half periods
  return 2 * (zc[k] - zc[0]) / double(k);
}

// First bending frequency of Euler-Bernoulli for the estimate of the run length.
double ebPeriod() {
  const double w = 1.8751 * 1.8751 * std::sqrt(kE * inertia() / (kRho * kB * kH * kL * kL * kL * kL));
  return 2 * M_PI / w;
}

}  // namespace

TEST_CASE("free vibration: explicit period within 2 % of Newmark; energy conserved to 0.5 %", "[fem][dynamics]") {
  const double T0 = ebPeriod();
  // Explicit, undamped, 10 periods.
  floe::fem::ExplicitFem ex;
  build(ex, beamYaml(16, 4, 4, "dynamic", kRelease));
  const double dte = 0.9 * ex.stableTimeStep();
  const auto ne = std::uint64_t(10.5 * T0 / dte);
  std::vector<double> te, ye;
  const double e0 = ex.strainEnergy();
  double emax = 0;
  auto t0 = std::chrono::steady_clock::now();
  run(ex, dte, ne, [&](std::uint64_t n) {
    te.push_back(double(n) * dte);  // explicit scalars refer to t_n
    ye.push_back(ex.scalarTipAt());
    const double e = ex.kineticEnergy() + ex.strainEnergy() - ex.externalWork();
    emax = std::max(emax, std::abs(e - e0) / e0);
    return true;
  });
  const double wall_ex = seconds(t0);
  // Implicit Newmark (average acceleration), about 200 steps per period.
  floe::fem::ImplicitFem im;
  build(im, beamYaml(16, 4, 4, "dynamic", kRelease));
  const double dti = T0 / 200;
  std::vector<double> ti, yi;
  t0 = std::chrono::steady_clock::now();
  run(im, dti, std::uint64_t(3.5 * T0 / dti), [&](std::uint64_t n) {
    ti.push_back(double(n + 1) * dti);  // implicit scalars refer to t_{n+1}
    yi.push_back(im.tipDeflection());
    return true;
  });
  const double wall_im = seconds(t0);
  const double Te = period(te, ye), Ti = period(ti, yi);
  std::printf("free vibration 16x4x4: explicit T = %.5e s (dt %.3e, %llu steps, %.2f s), Newmark T = %.5e s "
              "(%.2f s), EB %.5e s; max energy drift %.3e\n",
              Te, dte, (unsigned long long)ne, wall_ex, Ti, wall_im, T0, emax);
  REQUIRE(Ti > 0);
  CHECK(std::abs(Te / Ti - 1) < 0.02);  // tolerance: 2 %
  CHECK(emax < 0.005);                  // tolerance: 0.5 % over 10 periods
  // The 3D beam is a little more flexible than Euler-Bernoulli (shear): T above T_EB.
  CHECK(Ti > T0);
}

namespace {

// Exact highest frequency of the constrained, lumped-mass system (dense eigensolver).
double exactOmegaMax(const floe::fem::Model& model) {
  Eigen::SparseMatrix<double> K = model.stiffness();
  std::vector<int> free;
  for (std::size_t i = 0; i < model.ndof; ++i)
    if (!model.constrained[i]) free.push_back(int(i));
  Eigen::MatrixXd Kd = Eigen::MatrixXd(K), A(free.size(), free.size());
  for (std::size_t i = 0; i < free.size(); ++i)
    for (std::size_t j = 0; j < free.size(); ++j)
      A(i, j) = Kd(free[i], free[j]) / std::sqrt(model.mass[free[i]] * model.mass[free[j]]);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A, Eigen::EigenvaluesOnly);
  return std::sqrt(es.eigenvalues().maxCoeff());
}

// Largest (K + U) / E0 over the run; +inf when the energy guard stopped it (it must say why).
double energyGrowth(const std::string& yaml, double dt, std::uint64_t steps) {
  floe::fem::ExplicitFem m;
  build(m, yaml);
  const double e0 = m.strainEnergy();
  double emax = 0;
  try {
    run(m, dt, steps, [&](std::uint64_t) {
      emax = std::max(emax, (m.kineticEnergy() + m.strainEnergy()) / e0);
      return emax < 1e6;
    });
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("dt above the stable limit") != std::string::npos);
    return std::numeric_limits<double>::infinity();
  }
  return emax;
}

}  // namespace

TEST_CASE("stableTimeStep is a safe and close bound of the central-difference limit", "[fem][dt]") {
  const std::string yaml = beamYaml(8, 2, 2, "dynamic", kRelease);
  floe::fem::ExplicitFem m;
  build(m, yaml);
  const double dt_bound = m.stableTimeStep(), dt_exact = 2.0 / exactOmegaMax(m.model());
  const double stable = energyGrowth(yaml, 0.9 * dt_bound, 3000);
  const double at_bound = energyGrowth(yaml, dt_bound, 3000);
  const double above = energyGrowth(yaml, 1.1 * dt_exact, 3000);
  std::printf("dt bound %.4e s, exact limit %.4e s (ratio %.3f); energy ratio 0.9 bound %.4f, bound %.4f, "
              "1.1 exact %.3e\n", dt_bound, dt_exact, dt_bound / dt_exact, stable, at_bound, above);
  // The element eigenvalue bound (omega_max <= max over elements) never exceeds the exact limit
  // and is within 25 % of it. Tolerances: energy bounded within 1 % at 0.9x and 1.0x the bound;
  // 1.1x the exact limit grows without bound.
  CHECK(dt_bound <= dt_exact * (1 + 1e-12));
  CHECK(dt_bound > 0.75 * dt_exact);
  CHECK(stable < 1.01);
  CHECK(at_bound < 1.01);
  CHECK(above > 1e3);
  // Order of magnitude against the dilatational wave speed: dt ~ h / c.
  const double c = std::sqrt(1.2e9 / 900), h = 1e-3;
  CHECK(dt_bound > 0.3 * h / c);
  CHECK(dt_bound < 1.0 * h / c);
}

TEST_CASE("ADR with the orchestrator's global sums equals ADR on own sums", "[fem][adr]") {
  floe::fem::ExplicitFem a, b;
  build(a, beamYaml(8, 2, 2, "static", kTipLoad));
  build(b, beamYaml(8, 2, 2, "static", kTipLoad));
  const double dt = 0.9 * a.stableTimeStep();
  a.initialize(dt);
  b.initialize(dt);
  std::map<std::string, double> global;
  for (std::uint64_t n = 0; n < 400; ++n) {
    floe::StepInfo s;
    s.step = n;
    s.time = double(n) * dt;
    s.dt = dt;
    a.advance(s);
    s.global = n ? &global : nullptr;  // as the orchestrator: empty at step 0
    b.advance(s);
    floe::Scalars out;
    b.scalars(out);
    global.clear();
    for (std::size_t i = 0; i < out.names().size(); ++i)
      if (out.names()[i].rfind("sum:", 0) == 0) global[out.names()[i].substr(4)] = out.values()[i];
  }
  CHECK(global.count("adr_num") == 1);
  CHECK(a.tipDeflection() == b.tipDeflection());  // identical arithmetic: exact
  CHECK(a.adrCoefficient() > 0);
}
