#include "lindqvist.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "floe/params.hpp"

namespace floe::hull {

namespace {
constexpr double kPi = 3.14159265358979323846;
double rad(double deg) { return deg * kPi / 180.0; }
void requireAngle(double deg, const char* what) {
  if (!(deg > 0.0 && deg < 90.0))
    throw std::invalid_argument(std::string("lindqvist: ") + what + " must be in (0, 90) deg, got " +
                                std::to_string(deg));
}
void requirePositive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("lindqvist: ") + what + " must be positive, got " + std::to_string(v));
}
}  // namespace

double lindqvistFlareAngleDeg(double stem_angle_deg, double waterline_angle_deg) {
  requireAngle(stem_angle_deg, "stem angle");
  requireAngle(waterline_angle_deg, "waterline angle");
  // Lindqvist (1989): tan(psi) = tan(phi) / sin(alpha).
  return std::atan(std::tan(rad(stem_angle_deg)) / std::sin(rad(waterline_angle_deg))) * 180.0 / kPi;
}

LindqvistResult lindqvist(const LindqvistInput& in) {
  requireAngle(in.stem_angle_deg, "stem angle");
  requireAngle(in.waterline_angle_deg, "waterline angle");
  requirePositive(in.ice_thickness_m, "ice thickness");
  requirePositive(in.bending_strength_Pa, "bending strength");
  requirePositive(in.youngs_modulus_Pa, "Young's modulus");
  requirePositive(in.length_m, "ship length");
  requirePositive(in.breadth_m, "ship breadth");
  requirePositive(in.draft_m, "draft");
  requirePositive(in.water_density, "water density");
  requirePositive(in.gravity, "gravity");
  if (!(in.speed_m_per_s >= 0.0)) throw std::invalid_argument("lindqvist: speed must be >= 0");
  if (!(in.friction >= 0.0)) throw std::invalid_argument("lindqvist: friction must be >= 0");
  if (!(in.poisson_ratio > -1.0 && in.poisson_ratio < 0.5))
    throw std::invalid_argument("lindqvist: Poisson's ratio must be in (-1, 0.5)");

  const double psi_deg = std::isnan(in.flare_angle_deg)
                             ? lindqvistFlareAngleDeg(in.stem_angle_deg, in.waterline_angle_deg)
                             : in.flare_angle_deg;
  requireAngle(psi_deg, "flare angle");
  const double phi = rad(in.stem_angle_deg), alpha = rad(in.waterline_angle_deg), psi = rad(psi_deg);
  const double h = in.ice_thickness_m, sb = in.bending_strength_Pa, mu = in.friction;
  const double B = in.breadth_m, T = in.draft_m, L = in.length_m, g = in.gravity;
  const double v = in.speed_m_per_s;

  // Crushing at the stem (Lindqvist 1989, eq. for R_c):
  //   R_c = 0.5 sigma_b h^2 (tan(phi) + mu cos(phi)/cos(psi)) / (1 - mu sin(phi)/cos(psi))
  const double Rc = 0.5 * sb * h * h * (std::tan(phi) + mu * std::cos(phi) / std::cos(psi)) /
                    (1.0 - mu * std::sin(phi) / std::cos(psi));

  // Breaking by bending (Lindqvist 1989, eq. for R_b):
  //   R_b = 27/64 sigma_b B h^1.5 / sqrt(E / (12 (1 - nu^2) g rho_w))
  //         * (tan(psi) + mu cos(phi) / (sin(alpha) cos(psi))) * (1 + 1/cos(psi))
  // (h^1.5 / sqrt(E/(12(1-nu^2) g rho_w)) = h^3 / l_c^2, l_c the characteristic length of the
  // floating ice plate, l_c^4 = E h^3 / (12 (1 - nu^2) rho_w g).)
  const double plate = std::sqrt(in.youngs_modulus_Pa /
                                 (12.0 * (1.0 - in.poisson_ratio * in.poisson_ratio) * g * in.water_density));
  const double Rb = 27.0 / 64.0 * sb * B * std::pow(h, 1.5) / plate *
                    (std::tan(psi) + mu * std::cos(phi) / (std::sin(alpha) * std::cos(psi))) *
                    (1.0 + 1.0 / std::cos(psi));

  // Submersion (Lindqvist 1989, eq. for R_s):
  //   R_s = (rho_w - rho_i) g h B [ T (B + T)/(B + 2T)
  //         + mu (0.7 L - T/tan(phi) - B/(4 tan(alpha))
  //               + T cos(phi) cos(psi) sqrt(1/sin^2(phi) + 1/tan^2(alpha))) ]
  const double Rs =
      (in.water_density - in.ice_density) * g * h * B *
      (T * (B + T) / (B + 2.0 * T) +
       mu * (0.7 * L - T / std::tan(phi) - B / (4.0 * std::tan(alpha)) +
             T * std::cos(phi) * std::cos(psi) *
                 std::sqrt(1.0 / (std::sin(phi) * std::sin(phi)) + 1.0 / (std::tan(alpha) * std::tan(alpha)))));

  // Speed dependence (Lindqvist 1989, fitted to full-scale Baltic data):
  //   R_ice = (R_c + R_b) (1 + 1.4 v / sqrt(g h)) + R_s (1 + 9.4 v / sqrt(g L))
  const double fcb = 1.0 + 1.4 * v / std::sqrt(g * h);
  const double fs = 1.0 + 9.4 * v / std::sqrt(g * L);

  LindqvistResult r;
  r.crushing_static_N = Rc;
  r.bending_static_N = Rb;
  r.submersion_static_N = Rs;
  r.crushing_bending_speed_factor = fcb;
  r.submersion_speed_factor = fs;
  r.crushing_N = Rc * fcb;
  r.bending_N = Rb * fcb;
  r.submersion_N = Rs * fs;
  r.total_N = r.crushing_N + r.bending_N + r.submersion_N;
  r.stem_angle_deg = in.stem_angle_deg;
  r.waterline_angle_deg = in.waterline_angle_deg;
  r.flare_angle_deg = psi_deg;
  r.speed_m_per_s = v;
  r.ice_thickness_m = h;
  return r;
}

LindqvistInput parseLindqvistIce(const Params& p, LindqvistInput in) {
  in.ice_thickness_m = p.number("thickness", Range::positive());
  in.bending_strength_Pa = p.number("bending_strength", in.bending_strength_Pa, Range::positive());
  in.youngs_modulus_Pa = p.number("youngs_modulus", in.youngs_modulus_Pa, Range::positive());
  in.poisson_ratio = p.number("poissons_ratio", in.poisson_ratio, Range::closed(0.0, 0.49));
  in.ice_density = p.number("density", in.ice_density, Range::positive());
  in.water_density = p.number("water_density", in.water_density, Range::positive());
  in.gravity = p.number("gravity", in.gravity, Range::positive());
  in.friction = p.number("friction", in.friction, Range::closed(0.0, 1.0));
  if (!(in.ice_density < in.water_density))
    p.fail("density", "ice denser than water (water_density " + std::to_string(in.water_density) + ") does not float");
  return in;
}

std::map<std::string, double> lindqvistKeys(const LindqvistResult& r) {
  return {{"lindqvist_crushing_N", r.crushing_N},
          {"lindqvist_bending_N", r.bending_N},
          {"lindqvist_submersion_N", r.submersion_N},
          {"lindqvist_total_N", r.total_N},
          {"stem_angle_deg", r.stem_angle_deg},
          {"waterline_angle_deg", r.waterline_angle_deg},
          {"flare_angle_deg", r.flare_angle_deg},
          {"speed_m_per_s", r.speed_m_per_s},
          {"ice_thickness_m", r.ice_thickness_m}};
}

}  // namespace floe::hull
