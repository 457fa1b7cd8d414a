#include "riska.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace floe::hull {

namespace {
void requirePositive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("riska: ") + what + " must be positive, got " + std::to_string(v));
}
}  // namespace

RiskaResult riska(const RiskaInput& in) {
  requirePositive(in.length_m, "ship length");
  requirePositive(in.breadth_m, "ship breadth");
  requirePositive(in.draft_m, "draft");
  requirePositive(in.bow_length_m, "bow length");
  requirePositive(in.ice_thickness_m, "ice thickness");
  if (!(in.parallel_midbody_length_m >= 0.0)) throw std::invalid_argument("riska: parallel midbody length must be >= 0");
  if (!(in.speed_m_per_s >= 0.0)) throw std::invalid_argument("riska: speed must be >= 0");
  if (!(in.stem_angle_deg > 0.0 && in.stem_angle_deg <= 90.0))
    throw std::invalid_argument("riska: stem angle must be in (0, 90] deg, got " + std::to_string(in.stem_angle_deg));
  // Riska et al. (1997) constants [kN/m^3] and [kN/(m/s m^1.5 | m^2 | m^2.5)]
  constexpr double f1 = 0.23, f2 = 4.58, f3 = 1.47, f4 = 0.29;
  constexpr double g1 = 18.9, g2 = 0.67, g3 = 1.55;
  const double L = in.length_m, B = in.breadth_m, T = in.draft_m, Lbow = in.bow_length_m;
  const double Lpar = in.parallel_midbody_length_m, h = in.ice_thickness_m, phi1 = in.stem_angle_deg;
  // C1 = f1 B L_par h / (2T/B + 1) + (1 + 0.021 phi1)(f2 B h^2 + f3 L_bow h^2 + f4 B L_bow h)  [kN]
  const double C1 = f1 * B * Lpar * h / (2.0 * T / B + 1.0) +
                    (1.0 + 0.021 * phi1) * (f2 * B * h * h + f3 * Lbow * h * h + f4 * B * Lbow * h);
  // C2 = (1 + 0.063 phi1)(g1 h^1.5 + g2 B h) + g3 h (1 + 1.2 T/B) B^2 / sqrt(L)  [kN/(m/s)]
  const double C2 = (1.0 + 0.063 * phi1) * (g1 * std::pow(h, 1.5) + g2 * B * h) +
                    g3 * h * (1.0 + 1.2 * T / B) * B * B / std::sqrt(L);
  RiskaResult r;
  r.C1_N = 1e3 * C1;
  r.C2_N_s_per_m = 1e3 * C2;
  r.total_N = r.C1_N + r.C2_N_s_per_m * in.speed_m_per_s;  // R_i = C1 + C2 v
  return r;
}

void shareShipAndIce(RiskaInput& r, const LindqvistInput& in) {
  r.length_m = in.length_m;
  r.breadth_m = in.breadth_m;
  r.draft_m = in.draft_m;
  r.stem_angle_deg = in.stem_angle_deg;
  r.ice_thickness_m = in.ice_thickness_m;
  r.speed_m_per_s = in.speed_m_per_s;
}

}  // namespace floe::hull
