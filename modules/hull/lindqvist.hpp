// Lindqvist's (1989) ice resistance of a ship in level ice: crushing at the stem, breaking by
// bending and submersion, each with its own speed factor.
//
//   G. Lindqvist, "A straightforward method for calculation of ice resistance of ships",
//   Proc. POAC'89, Luleå, Sweden, 1989, Vol. 2, pp. 722-735.
//
// Angles follow Lindqvist: phi = stem angle (between the stem and the horizontal), alpha =
// waterline entrance angle (between the waterline and the centre line at the stem), psi =
// flare angle at the stem, psi = arctan(tan(phi) / sin(alpha)) (a normal-to-hull angle, from
// phi and alpha; it may be given instead to override the computed value).
#pragma once

#include <limits>
#include <map>
#include <string>

namespace floe {
class Params;
}

namespace floe::hull {

struct LindqvistInput {
  double stem_angle_deg = 20.0;        // phi (Liu et al. 2023, Table 2: alpha = 20 deg)
  double waterline_angle_deg = 24.0;   // alpha (Table 2: "flooding angle" beta = 24 deg)
  double flare_angle_deg = std::numeric_limits<double>::quiet_NaN();  // psi; NaN: computed
  double speed_m_per_s = 3.0 * 1852.0 / 3600.0;
  double ice_thickness_m = 1.0;        // h
  double bending_strength_Pa = 2.96e6; // sigma_b (Table 3)
  double youngs_modulus_Pa = 6.83e9;   // E (Table 3)
  double poisson_ratio = 0.25;         // nu (Table 3)
  double length_m = 166.0;             // L (Table 2)
  double breadth_m = 22.6;             // B
  double draft_m = 8.0;                // T
  double friction = 0.15;              // mu, ship-ice (Table 2)
  double ice_density = 894.0;          // rho_i [kg/m^3] (Table 3)
  double water_density = 1025.0;       // rho_w [kg/m^3] (not in the paper: sea water)
  double gravity = 9.81;               // g [m/s^2]
};

struct LindqvistResult {
  // Speed-corrected components [N] and their sum.
  double crushing_N = 0, bending_N = 0, submersion_N = 0, total_N = 0;
  // The same at zero speed (the bracketed terms of Lindqvist's eq.), and the factors.
  double crushing_static_N = 0, bending_static_N = 0, submersion_static_N = 0;
  double crushing_bending_speed_factor = 1;  // 1 + 1.4 v / sqrt(g h)
  double submersion_speed_factor = 1;        // 1 + 9.4 v / sqrt(g L)
  // Inputs actually used.
  double stem_angle_deg = 0, waterline_angle_deg = 0, flare_angle_deg = 0;
  double speed_m_per_s = 0, ice_thickness_m = 0;
};

// Throws std::invalid_argument for angles outside (0, 90) deg or non-positive dimensions.
LindqvistResult lindqvist(const LindqvistInput& in);

// psi = arctan(tan(phi) / sin(alpha)) [deg].
double lindqvistFlareAngleDeg(double stem_angle_deg, double waterline_angle_deg);

// The ice properties of a hull scene section's `ice:` block (docs/hull.md): `thickness` [m]
// (required), `bending_strength` [Pa], `youngs_modulus` [Pa], `poissons_ratio`, `density`
// [kg/m^3], `water_density` [kg/m^3], `gravity` [m/s^2], `friction` (ship-ice); defaults: Liu,
// Xue & Lu (2023) Tables 2-3 (friction 0.15), sea water 1025 kg/m^3, g 9.81. The hull's own
// dimensions, angles and speed are left at `base` (the caller fills them). Throws ConfigError
// naming the key.
LindqvistInput parseLindqvistIce(const Params& ice, LindqvistInput base = {});

// The keys every consumer reports (summary.json of a ship scene, `floe lindqvist`): the three
// components, each with its speed factor, their total, and the inputs used.
std::map<std::string, double> lindqvistKeys(const LindqvistResult& r);
inline const char* const kLindqvistKeyNames[] = {
    "lindqvist_crushing_N", "lindqvist_bending_N", "lindqvist_submersion_N", "lindqvist_total_N",
    "stem_angle_deg",       "waterline_angle_deg", "flare_angle_deg",        "speed_m_per_s",
    "ice_thickness_m"};

constexpr double kKnot = 1852.0 / 3600.0;  // m/s per knot

}  // namespace floe::hull
