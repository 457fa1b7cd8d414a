// floe_lindqvist: Lindqvist's (1989) level-ice resistance as a JSON object.
//   floe_lindqvist [--speed-knots 3 | --speed-m-per-s V] [--ice-thickness-m 1] [--stem-angle-deg 20]
//                  [--waterline-angle-deg 24] [--flare-angle-deg PSI] [--bending-strength-Pa 2.96e6]
//                  [--youngs-modulus-Pa 6.83e9] [--poisson-ratio 0.25] [--length-m 166] [--breadth-m 22.6]
//                  [--draft-m 8] [--friction 0.15] [--ice-density 894] [--water-density 1025] [--gravity 9.81]
//                  [--bow-length-m 29.6] [--parallel-midbody-length-m 0]
// Defaults: Liu, Xue & Lu (2023) Tables 2 and 3 at 3 kn. Also prints Riska et al.'s (1997)
// resistance (riska_total_N) for the same ship, ice and speed (L_bow, L_par from the options).
#include <cxxopts.hpp>

#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "floe/json.hpp"
#include "lindqvist.hpp"
#include "riska.hpp"

int main(int argc, char** argv) {
  using floe::hull::LindqvistInput;
  LindqvistInput in;
  floe::hull::RiskaInput rin;
  // Each option: its name, its help, and where its value goes (unset: the Tables 2-3 default).
  const std::vector<std::pair<std::string, std::pair<std::string, std::function<void(double)>>>> opt = {
      {"speed-knots", {"ship speed [kn]", [&](double v) { in.speed_m_per_s = v * floe::hull::kKnot; }}},
      {"speed-m-per-s", {"ship speed [m/s]", [&](double v) { in.speed_m_per_s = v; }}},
      {"ice-thickness-m", {"ice thickness h [m]", [&](double v) { in.ice_thickness_m = v; }}},
      {"stem-angle-deg", {"stem angle phi [deg]", [&](double v) { in.stem_angle_deg = v; }}},
      {"waterline-angle-deg", {"waterline entrance angle alpha [deg]", [&](double v) { in.waterline_angle_deg = v; }}},
      {"flare-angle-deg", {"flare angle psi [deg] (default atan(tan phi / sin alpha))", [&](double v) { in.flare_angle_deg = v; }}},
      {"bending-strength-Pa", {"ice bending strength sigma_b [Pa]", [&](double v) { in.bending_strength_Pa = v; }}},
      {"youngs-modulus-Pa", {"ice Young's modulus E [Pa]", [&](double v) { in.youngs_modulus_Pa = v; }}},
      {"poisson-ratio", {"ice Poisson's ratio", [&](double v) { in.poisson_ratio = v; }}},
      {"length-m", {"waterline length L [m]", [&](double v) { in.length_m = v; }}},
      {"breadth-m", {"breadth B [m]", [&](double v) { in.breadth_m = v; }}},
      {"draft-m", {"draft T [m]", [&](double v) { in.draft_m = v; }}},
      {"friction", {"ice-hull friction mu", [&](double v) { in.friction = v; }}},
      {"ice-density", {"ice density [kg/m^3]", [&](double v) { in.ice_density = v; }}},
      {"water-density", {"water density [kg/m^3]", [&](double v) { in.water_density = v; }}},
      {"gravity", {"gravity [m/s^2]", [&](double v) { in.gravity = v; }}},
      {"bow-length-m", {"bow length L_bow for Riska [m]", [&](double v) { rin.bow_length_m = v; }}},
      {"parallel-midbody-length-m", {"parallel midbody length L_par for Riska [m]",
                                     [&](double v) { rin.parallel_midbody_length_m = v; }}},
  };
  cxxopts::Options options("floe_lindqvist", "prints Lindqvist's (1989) and Riska's (1997) ice resistance as JSON "
                                             "(defaults: Liu et al. 2023, 3 kn, 1 m)");
  options.add_options()("h,help", "this help");
  for (const auto& [name, o] : opt) options.add_options()(name, o.first, cxxopts::value<double>(), "VALUE");
  try {
    const auto args = options.parse(argc, argv);
    if (args.count("help")) {
      std::printf("%s", options.help().c_str());
      return 0;
    }
    if (!args.unmatched().empty()) throw std::runtime_error(args.unmatched().front() + " is not an option (see --help)");
    for (const auto& [name, o] : opt)
      if (args.count(name)) o.second(args[name].as<double>());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floe_lindqvist: %s\n", e.what());
    return 2;
  }
  try {
    auto r = floe::hull::lindqvist(in);
    floe::hull::shareShipAndIce(rin, in);
    auto rr = floe::hull::riska(rin);
    floe::json::Value o = {{"lindqvist_crushing_N", r.crushing_N},
                           {"lindqvist_bending_N", r.bending_N},
                           {"lindqvist_submersion_N", r.submersion_N},
                           {"lindqvist_total_N", r.total_N},
                           {"lindqvist_crushing_bending_N", r.crushing_N + r.bending_N},
                           {"lindqvist_crushing_bending_speed_factor", r.crushing_bending_speed_factor},
                           {"lindqvist_submersion_speed_factor", r.submersion_speed_factor},
                           {"stem_angle_deg", r.stem_angle_deg},
                           {"waterline_angle_deg", r.waterline_angle_deg},
                           {"flare_angle_deg", r.flare_angle_deg},
                           {"speed_m_per_s", r.speed_m_per_s},
                           {"ice_thickness_m", r.ice_thickness_m},
                           {"riska_total_N", rr.total_N},
                           {"riska_C1_N", rr.C1_N},
                           {"riska_C2_N_s_per_m", rr.C2_N_s_per_m}};
    std::printf("%s\n", floe::json::text(o).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floe_lindqvist: %s\n", e.what());
    return 1;
  }
  return 0;
}
