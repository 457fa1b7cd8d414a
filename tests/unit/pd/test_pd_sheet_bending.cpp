// A lattice sheet in pure cylindrical bending (Model::sheetBending; docs/pd.md, "A thin sheet in
// bending"): its bending stiffness against Kirchhoff's plate stiffness, the bond that fails first,
// and `material.flexural_strength` against the kernel's own breaking test.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "floe/params.hpp"
#include "pd_module.hpp"
#include "pd_test_util.hpp"

using floe::pd::Model;

namespace {

// Table 3 ice, a 12 x 12 m sheet 1 m thick at dx = h / layers.
floe::pd::Config sheet(int layers) {
  const double h = 1.0, dx = h / layers;
  auto c = pdtest::block(3, static_cast<int>(12.0 / dx), static_cast<int>(12.0 / dx), layers, dx);
  c.youngs_modulus = 6.83e9;
  c.density = 894;
  c.critical_stretch = 2.96e6 / 6.83e9;
  return c;
}

// Pure bending at curvature kappa as an exact circular arc (the finite-rotation form of
// Model::sheetBending's field, so that no bond far from the axis stretches by its rotation):
// the mid-plane fibre keeps its length, a fibre at height Z' (with the Poisson thickening
// nu/(1-nu) kappa Z^2/2) has strain -kappa Z' along x, eps_yy = 0.
void bend(Model& m, double kappa, double x0, double zmid) {
  const double nu = m.config().poissons_ratio, R = 1.0 / kappa;
  for (auto g : m.particleSites()) {
    const auto x = m.position(g);
    const double X = x[0] - x0, Z = x[2] - zmid;
    const double Zp = Z + 0.5 * nu / (1 - nu) * kappa * Z * Z, phi = X / R;
    m.ux()[g] = (R - Zp) * std::sin(phi) - X;
    m.uy()[g] = 0;
    m.uz()[g] = R - (R - Zp) * std::cos(phi) - Z;
  }
}

}  // namespace

// Reference: Kirchhoff's D = E h^3 / (12 (1 - nu^2)) of the continuum plate (the PD model's local
// limit). Tolerance 3 % at 8 layers (delta = 3 dx = 0.375 h); at 2 layers (delta = 1.5 h) the
// lattice has only its two outermost layers' in-layer bonds to carry the moment, and is far
// softer: the docs report it, the test only requires the convergence to be monotone.
// The first bond to fail is an in-layer bond of an outermost layer, at stretch kappa (h - dx)/2.
TEST_CASE("PD sheet in pure bending: stiffness converges to Kirchhoff's D, the outermost layer fails first",
          "[pd][sheet_bending]") {
  double previous = 0;
  for (int layers : {2, 4, 8}) {
    Model m;
    m.build(sheet(layers));
    const auto b = m.sheetBending();
    const double dx = 1.0 / layers, ratio = b.stiffness / b.plate_stiffness;
    std::printf("%d layers: D_pd/D = %.4f, s_hat = %.6f m, flexural strength at s0 = sigma_f/E: %.4g Pa\n", layers, ratio,
                b.stretch_per_curvature, b.flexural_strength);
    CHECK(b.layers == layers);
    CHECK(b.thickness == Approx(1.0).epsilon(1e-12));
    CHECK(b.plate_stiffness == Approx(6.83e9 / (12 * (1 - 0.0625))).epsilon(1e-12));
    CHECK(b.stretch_per_curvature == Approx(0.5 * (1.0 - dx)).epsilon(1e-5));  // + O(kappa |xi|) from the rotation
    CHECK(ratio > previous);
    previous = ratio;
    if (layers == 8) CHECK(std::abs(ratio - 1.0) < 0.03);
    // sigma = 6 M_f / h^2, M_f = D_pd s0 / s_hat
    CHECK(b.flexural_strength == Approx(6 * b.stiffness * (2.96e6 / 6.83e9) / b.stretch_per_curvature).epsilon(1e-12));
  }
}

// `material.flexural_strength`: s0 is set so that the first bond fails at M = sigma_f h^2 / 6;
// the kernel's breaking test (eq. 4) must agree: the bending field at 0.99 of that curvature
// breaks no bond, at 1.01 it breaks some.
TEST_CASE("PD flexural_strength: the kernel breaks the first bond at sigma_f h^2 / 6", "[pd][sheet_bending]") {
  const double sigma_f = 2.96e6;
  const std::string yaml = R"(dimension: 3
dx: 0.5
origin: [0, 0, 0]
material: {youngs_modulus: 6.83e9, density: 894, flexural_strength: 2.96e6, compressive_factor: 4}
regions: [{min: [0, 0, 0], max: [12, 12, 1]}]
)";
  floe::pd::PdModule mod;
  mod.configure(floe::Params(floe::parseYaml(yaml, "test"), "pd"));
  mod.setup();
  const auto r = mod.summary();
  REQUIRE(r.count("sheet_flexural_strength_Pa") == 1);
  REQUIRE(r.count("critical_stretch") == 1);
  REQUIRE(r.count("sheet_bending_stiffness_ratio") == 1);
  CHECK(r.at("sheet_flexural_strength_Pa") == Approx(sigma_f).epsilon(1e-12));
  const double s0 = r.at("critical_stretch");
  CHECK(s0 > 2.0 * sigma_f / 6.83e9);  // 2 layers: the strength-based s0 would break at 42 % (docs/pd.md)

  // The same sheet as a bare model with that s0: bend it to just below and just above kappa_f.
  auto c = sheet(2);
  c.origin = {0, 0, 0};
  c.critical_stretch = s0;
  c.compressive_factor = 4;
  for (double f : {0.99, 1.01}) {
    Model m;
    m.build(c);
    const auto b = m.sheetBending();
    const double kappa_f = s0 / b.stretch_per_curvature;
    bend(m, f * kappa_f, 6.25, 0.5);  // the column nearest the centre: x = 6.25 m (sites at (i + 1/2) dx)
    m.computeForces(false);
    INFO("curvature " << f << " x kappa_f");
    if (f < 1) CHECK(m.brokenBonds() == 0);
    else CHECK(m.brokenBonds() > 0);
  }
}

// `compressive_strength` keeps the compressive limit a stress, |s_c| = sigma_c / E, when s0 is
// calibrated from the flexural strength: uniform in-plane compression at 0.99 (1.01) of that
// strain breaks no (some) bond, in the module's own model after its setup.
TEST_CASE("PD compressive_strength: the compressive limit stays sigma_c / E under flexural_strength", "[pd][sheet_bending]") {
  const double sigma_c = 11.84e6, E = 6.83e9;
  for (double f : {0.99, 1.01}) {
    floe::pd::PdModule mod;
    mod.configure(floe::Params(floe::parseYaml(R"(dimension: 3
dx: 0.5
origin: [0, 0, 0]
material: {youngs_modulus: 6.83e9, density: 894, flexural_strength: 2.96e6, compressive_strength: 11.84e6}
regions: [{min: [0, 0, 0], max: [12, 12, 1]}]
)", "test"), "pd"));
    mod.setup();
    auto& m = mod.model();
    CHECK(m.config().critical_stretch > 2.0 * 2.96e6 / E);  // calibrated (2 layers)
    const double strain = f * sigma_c / E;
    for (auto g : m.particleSites()) m.ux()[g] = -strain * m.position(g)[0];
    m.computeForces(false);
    INFO("compression " << f << " x sigma_c / E");
    if (f < 1) CHECK(m.brokenBonds() == 0);
    else CHECK(m.brokenBonds() > 0);
  }
}

TEST_CASE("PD flexural_strength: refused where there is no sheet to bend", "[pd][sheet_bending]") {
  auto refused = [](const std::string& yaml, const std::string& what, bool at_setup) {
    INFO(yaml);
    floe::pd::PdModule mod;
    auto run = [&] {
      mod.configure(floe::Params(floe::parseYaml(yaml, "test"), "pd"));
      mod.setup();
    };
    if (at_setup) {
      mod.configure(floe::Params(floe::parseYaml(yaml, "test"), "pd"));
      CHECK_THROWS_WITH(mod.setup(), Catch::Contains(what));
    } else {
      CHECK_THROWS_WITH(run(), Catch::Contains(what));
    }
  };
  // A strip 1 m wide: no column is a horizon (1.5 m) from both long edges.
  refused(R"({dimension: 3, dx: 0.5, material: {youngs_modulus: 6.83e9, density: 894, flexural_strength: 2.96e6},
  regions: [{min: [0, 0, 0], max: [12, 1, 1]}]})", "material.flexural_strength", true);
  refused(R"({dimension: 2, dx: 0.5, thickness: 1, material: {youngs_modulus: 6.83e9, poissons_ratio: 0.3333, density: 894,
  flexural_strength: 2.96e6}, regions: [{min: [0, 0], max: [12, 12]}]})", "flexural_strength", false);
  refused(R"({dimension: 3, dx: 0.5, material: {youngs_modulus: 6.83e9, density: 894, flexural_strength: 2.96e6,
  critical_stretch: 1e-3}, regions: [{min: [0, 0, 0], max: [12, 12, 1]}]})", "one of", false);
  refused(R"({dimension: 3, dx: 0.5, material: {youngs_modulus: 6.83e9, density: 894, flexural_strength: 2.96e6,
  compressive_factor: 4, compressive_strength: 1e7}, regions: [{min: [0, 0, 0], max: [12, 12, 1]}]})",
          "material.compressive_strength", false);
}
