#include "bond_law.hpp"

#include <cmath>
#include <numbers>

namespace floe::pd {

namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

Pmb Pmb::make(int dimension, double youngs_modulus, double poissons_ratio, double thickness, double delta,
              double critical_stretch, double compressive_factor, double compressive_strength) {
  Pmb law;
  law.micromodulus = dimension == 3 ? micromodulus3D(youngs_modulus, poissons_ratio, delta)
                                    : micromodulus2D(youngs_modulus, thickness, delta);
  law.critical_stretch = critical_stretch;
  if (compressive_strength > 0) law.compressive_stretch = compressive_strength / youngs_modulus;  // |s_c| = sigma_c / E
  else
    law.compressive_stretch = std::isfinite(compressive_factor) && std::isfinite(critical_stretch)
                                  ? compressive_factor * critical_stretch  // |s_c| = 4 s0 in the paper (Section 5.1.1)
                                  : std::numeric_limits<double>::infinity();
  return law;
}

double Pmb::micromodulus3D(double youngs_modulus, double poissons_ratio, double delta) {
  const double K = youngs_modulus / (3.0 * (1.0 - 2.0 * poissons_ratio));
  return 18.0 * K / (kPi * std::pow(delta, 4));  // c = 18K/(pi delta^4) (eq. 2; = 12E/(pi delta^4) at nu = 1/4)
}

double Pmb::micromodulus2D(double youngs_modulus, double thickness, double delta) {
  return 9.0 * youngs_modulus / (kPi * thickness * std::pow(delta, 3));  // c = 9E/(pi t delta^3), plane stress
}

double Pmb::criticalStretchFromG0(int dimension, double G0, double youngs_modulus, double delta) {
  if (dimension == 3) return std::sqrt(5.0 * kPi * G0 / (18.0 * youngs_modulus * delta));  // eq. 15 (as in the paper)
  return std::sqrt(4.0 * kPi * G0 / (9.0 * youngs_modulus * delta));  // 2D plane stress (Madenci & Oterkus)
}

double Pmb::criticalStretchFromKIC(int dimension, double KIC, double youngs_modulus, double delta) {
  return criticalStretchFromG0(dimension, KIC * KIC / youngs_modulus, youngs_modulus, delta);  // G0 = K_I^2/E (eq. 17) -> eq. 18
}

}  // namespace floe::pd
