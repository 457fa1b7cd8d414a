// The PMB bond law (modules/pd/src/bond_law.hpp) against formulas written out here: the
// micromodulus from the continuum energy of an isotropic stretch, the force as the derivative of
// the bond energy, the bond stiffness as the derivative of the force, the failure test of eq. 4
// with the compressive limit, and the critical stretch of eq. 15/18. Then the model: the kernel's
// strain energy (pd_kernel.cpp) equals the sum of Model::strainEnergyDensity, both from the law.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include "bond_law.hpp"
#include "pd_model.hpp"
#include "pd_test_util.hpp"

using floe::pd::Pmb;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// W = sum over the family of the law's bond energy at a uniform stretch s, the family being
// shells of radius xi (3D: volume 4 pi xi^2 dxi; 2D: 2 pi xi dxi t), beta = G = 1: the
// continuum integral 1/2 int_H (1/2 c s^2 |xi|) dV by the midpoint rule.
double familyEnergy(const Pmb& law, int dim, double delta, double thickness, double s) {
  const int n = 4000;
  const double h = delta / n;
  double W = 0;
  for (int i = 0; i < n; ++i) {
    const double xi = (i + 0.5) * h;
    const double dV = dim == 3 ? 4 * kPi * xi * xi * h : 2 * kPi * xi * h * thickness;
    W += Pmb::energyDensity(law.constants(1.0, dV, xi), 1.0, s);
  }
  return W;
}

// num = |xi+eta|^2 - |xi|^2 and rl = r + |xi| of a bond of length L stretched to r.
struct Kinematics { double num, r, rl, s; };
Kinematics stretched(double L, double r) { return {r * r - L * L, r, r + L, (r - L) / L}; }  // s: eq. 3

}  // namespace

TEST_CASE("PMB micromodulus: the bond energy of an isotropic stretch is the continuum energy", "[pd][bond_law]") {
  const double E = 6.83e9, delta = 0.75, s = 1e-4;
  SECTION("3D: c = 18K/(pi delta^4); 12E/(pi delta^4) at nu = 1/4 (eq. 2)") {
    const double nu = 0.25, K = E / (3 * (1 - 2 * nu));
    const Pmb law = Pmb::make(3, E, nu, 0.0, delta, kInf, kInf);
    CHECK(law.micromodulus == Approx(12 * E / (kPi * std::pow(delta, 4))).epsilon(1e-14));
    // Continuum: W = 1/2 K (tr eps)^2 = 9/2 K s^2 for eps = s I.
    CHECK(familyEnergy(law, 3, delta, 0.0, s) == Approx(4.5 * K * s * s).epsilon(1e-6));
    // Another nu: c follows K, the energy still matches.
    const Pmb law3 = Pmb::make(3, E, 0.3, 0.0, delta, kInf, kInf);
    CHECK(familyEnergy(law3, 3, delta, 0.0, s) == Approx(4.5 * E / (3 * (1 - 0.6)) * s * s).epsilon(1e-6));
  }
  SECTION("2D plane stress: c = 9E/(pi t delta^3)") {
    const double t = 0.02;
    const Pmb law = Pmb::make(2, E, 1.0 / 3.0, t, delta, kInf, kInf);
    CHECK(law.micromodulus == Approx(9 * E / (kPi * t * std::pow(delta, 3))).epsilon(1e-14));
    // Continuum plane stress, eps = s I, nu = 1/3: sigma = E s/(1 - nu), W = sigma s = E s^2/(1 - nu).
    CHECK(familyEnergy(law, 2, delta, t, s) == Approx(E * s * s / (1 - 1.0 / 3.0)).epsilon(1e-6));
  }
}

TEST_CASE("PMB pairwise force is the derivative of the bond energy; the stiffness that of the force",
          "[pd][bond_law]") {
  const double E = 6.83e9, delta = 0.75, L = 0.5, V = 0.25 * 0.25 * 0.25, beta = 0.7, G = 1.3;
  const Pmb law = Pmb::make(3, E, 0.25, 0.0, delta, kInf, kInf);
  const auto b = law.constants(beta, V, L);
  CHECK(b.stiffness == Approx(law.micromodulus * beta * V / L).epsilon(1e-15));  // c beta V/|xi| (eq. 14)
  CHECK(b.bondStiffness(G) == Approx(G * law.micromodulus * beta * V / L).epsilon(1e-15));
  // The bond's energy, both halves: E(r) = 2 V W_share, W_share = 1/4 c s^2 |xi| G beta V.
  auto energy = [&](double r) { return 2 * V * Pmb::energyDensity(b, G, stretched(L, r).s); };
  // |force on i| [N] = V |f| = V forceScale |xi+eta| (eq. 2: f = c s G beta V (xi+eta)/|xi+eta|).
  auto force = [&](double r) {
    const auto k = stretched(L, r);
    return V * b.forceScale(G, k.num, k.r, k.rl) * k.r;
  };
  for (double s : {-3e-3, -1e-4, 2e-4, 5e-3}) {
    const double r = L * (1 + s), h = 1e-6 * L;
    CHECK(force(r) == Approx((energy(r + h) - energy(r - h)) / (2 * h)).epsilon(1e-6));
    CHECK(force(r) == Approx(V * law.micromodulus * G * beta * V * s).epsilon(1e-9));  // c s G beta V V_i
  }
  // d|f|/dr at s = 0: the bond stiffness (per V_i) of the stable time step (eq. 14).
  const double h = 1e-7 * L;
  CHECK((force(L + h) - force(L - h)) / (2 * h) / V == Approx(b.bondStiffness(G)).epsilon(1e-6));
}

TEST_CASE("PMB failure: s >= s0 (eq. 4) and s <= -|s_c| break the bond", "[pd][bond_law]") {
  const double s0 = 4e-4, L = 0.5;
  auto broken = [&](const Pmb& law, double s) {
    const auto k = stretched(L, L * (1 + s));
    return law.constants(1.0, 1.0, L).broken(k.num, k.rl);
  };
  const Pmb law = Pmb::make(3, 6.83e9, 0.25, 0.0, 0.75, s0, 4.0);
  CHECK(law.critical_stretch == s0);
  CHECK(law.compressive_stretch == Approx(4 * s0).epsilon(1e-15));  // |s_c| = 4 s0 (Section 5.1.1)
  CHECK_FALSE(broken(law, 0.999 * s0));
  CHECK(broken(law, 1.001 * s0));
  CHECK_FALSE(broken(law, -0.999 * 4 * s0));
  CHECK(broken(law, -1.001 * 4 * s0));
  // No compressive limit, and no failure at all.
  const Pmb tension_only = Pmb::make(3, 6.83e9, 0.25, 0.0, 0.75, s0, kInf);
  CHECK(tension_only.compressive_stretch == kInf);
  CHECK_FALSE(broken(tension_only, -0.5));
  CHECK(broken(tension_only, 1.001 * s0));
  const Pmb elastic = Pmb::make(3, 6.83e9, 0.25, 0.0, 0.75, kInf, 4.0);
  CHECK(elastic.compressive_stretch == kInf);
  CHECK_FALSE(broken(elastic, 0.5));
  CHECK_FALSE(broken(elastic, -0.5));
  // compressive_strength sigma_c: |s_c| = sigma_c / E, whatever s0 and k.
  const Pmb stress = Pmb::make(3, 6.83e9, 0.25, 0.0, 0.75, s0, 4.0, 11.84e6);
  CHECK(stress.compressive_stretch == Approx(11.84e6 / 6.83e9).epsilon(1e-15));
  CHECK(Pmb::make(3, 6.83e9, 0.25, 0.0, 0.75, 2 * s0, kInf, 11.84e6).compressive_stretch == stress.compressive_stretch);
  CHECK(broken(stress, -1.001 * 11.84e6 / 6.83e9));
  CHECK_FALSE(broken(stress, -0.999 * 11.84e6 / 6.83e9));
  // Mixed precision: the same test on the constants rounded to float.
  const auto k = stretched(L, L * (1 + 1.001 * s0));
  CHECK(law.constants(1.0, 1.0, L).as<float>().broken(static_cast<float>(k.num), static_cast<float>(k.rl)));
}

TEST_CASE("PMB critical stretch from G0 (eq. 15) and K_IC (eq. 17-18)", "[pd][bond_law]") {
  const double E = 6.83e9, delta = 0.75, KIC = 115e3, G0 = KIC * KIC / E;
  CHECK(Pmb::criticalStretchFromG0(3, G0, E, delta) == Approx(std::sqrt(5 * kPi * G0 / (18 * E * delta))).epsilon(1e-15));
  CHECK(Pmb::criticalStretchFromKIC(3, KIC, E, delta) ==
        Approx(std::sqrt(5 * kPi * KIC * KIC / (18 * E * E * delta))).epsilon(1e-14));  // eq. 18
  // 2D: G0 = 9 E delta s0^2/(4 pi) (plane stress), inverted.
  const double s2 = Pmb::criticalStretchFromG0(2, G0, E, delta);
  CHECK(9 * E * delta * s2 * s2 / (4 * kPi) == Approx(G0).epsilon(1e-14));
}

TEST_CASE("The kernel's strain energy is the sum of Model::strainEnergyDensity (one law)", "[pd][bond_law]") {
  for (int dim : {2, 3}) {
    for (bool mixed : {false, true}) {
      auto cfg = pdtest::block(dim, 12, 9, dim == 3 ? 7 : 1, 1e-3, true);
      cfg.mixed_precision = mixed;
      floe::pd::Model m;
      m.build(cfg);
      CHECK(m.micromodulus() == floe::pd::bondLaw(cfg).micromodulus);
      // A non-uniform field: u = eps (x^2, x y, y z) / dx.
      const double eps = 1e-5, dx = cfg.dx;
      for (auto g : m.particleSites()) {
        const auto x = m.position(g);
        m.ux()[g] = eps * x[0] * x[0] / dx;
        m.uy()[g] = eps * x[0] * x[1] / dx;
        if (dim == 3) m.uz()[g] = eps * x[1] * x[2] / dx;
      }
      double W = 0;
      for (auto g : m.particleSites()) W += m.strainEnergyDensity(g) * m.particleVolume();
      INFO("dim " << dim << (mixed ? " mixed" : " double"));
      CHECK(W > 0);
      // Double: the same bond energies, summed in another order. Mixed: the kernel's bond
      // arithmetic in float (the stretch ~1e-4 to ~1e-2 with ~1e-7 relative error).
      CHECK(m.strainEnergy() == Approx(W).epsilon(mixed ? 1e-4 : 1e-12));
    }
  }
}
