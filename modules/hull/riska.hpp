// Riska et al. (1997): the level-ice resistance of a ship, the formula behind the power
// requirement of the Finnish-Swedish ice class rules.
//
//   K. Riska, M. Wilhelmson, K. Englund, T. Leiviskä, "Performance of merchant vessels in ice
//   in the Baltic", Winter Navigation Research Board, Research Report No. 52, Helsinki, 1997.
//
//   R_i = C1 + C2 v                                                      [kN, v in m/s]
//   C1  = f1 B L_par h / (2 T/B + 1) + (1 + 0.021 phi1) (f2 B h^2 + f3 L_bow h^2 + f4 B L_bow h)
//   C2  = (1 + 0.063 phi1) (g1 h^1.5 + g2 B h) + g3 h (1 + 1.2 T/B) B^2 / sqrt(L)
//   f1..f4 = 0.23, 4.58, 1.47, 0.29 kN/m^3; g1 = 18.9 kN/(m/s m^1.5), g2 = 0.67 kN/(m/s m^2),
//   g3 = 1.55 kN/(m/s m^2.5); phi1 the stem angle at the centre line [deg].
// Validity and sources: docs/hull.md.
#pragma once

#include "lindqvist.hpp"

namespace floe::hull {

struct RiskaInput {
  double length_m = 166.0;                  // L
  double breadth_m = 22.6;                  // B
  double draft_m = 8.0;                     // T
  double bow_length_m = 29.6;               // L_bow
  double parallel_midbody_length_m = 0.0;   // L_par
  double stem_angle_deg = 20.0;             // phi1
  double ice_thickness_m = 1.0;             // h
  double speed_m_per_s = 3.0 * 1852.0 / 3600.0;  // v
};

struct RiskaResult {
  double C1_N = 0;          // [N]
  double C2_N_s_per_m = 0;  // [N / (m/s)]
  double total_N = 0;       // C1 + C2 v [N]
};

// The ship and ice that Riska's formula shares with Lindqvist's (L, B, T, phi1 = the stem angle,
// h, v) copied into r; L_bow and L_par are Riska's own and stay as r has them.
void shareShipAndIce(RiskaInput& r, const LindqvistInput& in);

// Throws std::invalid_argument for non-positive dimensions, a negative L_par or speed, or a
// stem angle outside (0, 90] deg.
RiskaResult riska(const RiskaInput& in);

}  // namespace floe::hull
