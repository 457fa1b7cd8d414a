// Lindqvist (1989) against values computed by hand (a calculator, step by step) and the
// paper's Table 5 row, which is (R_c + R_b)(1 + 1.4 v / sqrt(g h)) with a static part of
// 1.6234 MN (see docs/hull.md).
#include <catch2/catch.hpp>

#include <cmath>

#include "lindqvist.hpp"

using namespace floe::hull;

TEST_CASE("Lindqvist: hand-computed case, Table 2/3 data at 3 kn, 1 m ice") {
  // Reference values from an independent Python transcription of the same equations
  // (docs/hull.md, "Lindqvist"), checked term by term on a calculator:
  //   psi = atan(tan 20 / sin 24) = atan(0.363970 / 0.406737) = 41.8239 deg
  //   R_c = 1.48e6 (0.363970 + 0.15 * 0.939693 / 0.745198) / (1 - 0.15 * 0.342020 / 0.745198) = 879,142 N
  //   sqrt(E / (12 (1 - nu^2) g rho_w)) = sqrt(6.83e9 / (12 * 0.9375 * 9.81 * 1025)) = 245.718
  //   R_b = 27/64 * 2.96e6 * 22.6 / 245.718 * (0.894854 + 0.15 * 0.939693 / (0.406737 * 0.745198))
  //         * (1 + 1 / 0.745198) = 114,854 * 1.359861 * 2.341841 = 365,785 N
  //   R_s = 131 * 9.81 * 22.6 * [8 * 30.6/38.6 + 0.15 (116.2 - 21.980 - 12.691 + 8 cos20 cos psi
  //         sqrt(1/sin^2 20 + 1/tan^2 24))] = 629,361 N
  //   1 + 1.4 v / sqrt(g h) = 1 + 1.4 * 1.543333 / 3.132092 = 1.689848
  //   1 + 9.4 v / sqrt(g L) = 1 + 9.4 * 1.543333 / 40.354 = 1.359500
  LindqvistInput in;  // phi = 20, alpha = 24, Table 2/3, rho_w = 1025, g = 9.81
  in.speed_m_per_s = 3 * kKnot;
  auto r = lindqvist(in);
  CHECK(r.flare_angle_deg == Approx(41.823922976691875).epsilon(1e-12));
  CHECK(r.crushing_static_N == Approx(879141.8635005587).epsilon(1e-12));
  CHECK(r.bending_static_N == Approx(365784.6092907621).epsilon(1e-12));
  CHECK(r.submersion_static_N == Approx(629361.3327125568).epsilon(1e-12));
  CHECK(r.crushing_bending_speed_factor == Approx(1.6898477756448336).epsilon(1e-12));
  CHECK(r.submersion_speed_factor == Approx(1.3595001220718836).epsilon(1e-12));
  CHECK(r.crushing_N == Approx(r.crushing_static_N * r.crushing_bending_speed_factor));
  CHECK(r.bending_N == Approx(r.bending_static_N * r.crushing_bending_speed_factor));
  CHECK(r.submersion_N == Approx(r.submersion_static_N * r.submersion_speed_factor));
  CHECK(r.total_N == Approx(r.crushing_N + r.bending_N + r.submersion_N));
  CHECK(r.total_N == Approx(2959353.04).epsilon(1e-9));
}

TEST_CASE("Lindqvist: limits and overrides") {
  LindqvistInput in;
  in.speed_m_per_s = 0;
  auto r0 = lindqvist(in);
  CHECK(r0.crushing_N == r0.crushing_static_N);
  CHECK(r0.submersion_N == r0.submersion_static_N);
  in.friction = 0;  // frictionless: R_c = 0.5 sigma h^2 tan(phi)
  auto r1 = lindqvist(in);
  CHECK(r1.crushing_static_N == Approx(0.5 * 2.96e6 * std::tan(20 * 3.14159265358979323846 / 180)));
  in.flare_angle_deg = 30;  // overriding psi
  CHECK(lindqvist(in).flare_angle_deg == 30);
  in.stem_angle_deg = 95;
  CHECK_THROWS_WITH(lindqvist(in), Catch::Contains("stem angle"));
}

TEST_CASE("Lindqvist: speed dependence of the paper's Table 5 row") {
  // Table 5 (Liu, Xue & Lu 2023): 2..7 kn at 1 m. Each value divided by 1 + 1.4 v/sqrt(g h)
  // gives the same static part within 0.12 %: the row is crushing + bending only.
  const double paper[6] = {2.370e6, 2.743e6, 3.120e6, 3.490e6, 3.863e6, 4.237e6};
  LindqvistInput in;
  for (int i = 0; i < 6; ++i) {
    in.speed_m_per_s = (i + 2) * kKnot;
    auto r = lindqvist(in);
    double k = paper[i] / r.crushing_bending_speed_factor;
    CHECK(k == Approx(1.6234e6).epsilon(1.2e-3));
    // our (R_c + R_b) for phi = 20, alpha = 24 is 23 % below the paper's static part
    CHECK((r.crushing_N + r.bending_N) / paper[i] == Approx(0.7668).epsilon(2e-3));
  }
}

// The hull module's `ice:` block: the module computes Lindqvist for its own bow and speed and
// reports the keys in finalize() (summary.json, `floe lindqvist`).
#include "floe/params.hpp"
#include "hull.hpp"

namespace {
void configureHull(Hull& h, const std::string& yaml) {
  floe::Params p(floe::parseYaml(yaml, "test"), "modules.hull");
  h.configure(p);
  p.finish();
}
}  // namespace

TEST_CASE("Lindqvist: the hull module's ice block and finalize() keys") {
  Hull h;
  configureHull(h, "speed_knots: 3\nice: {thickness: 1.0}\n");
  REQUIRE(h.hasLindqvist());
  h.setup();
  h.initialize(1e-3);
  auto r = h.finalize();
  LindqvistInput in;  // Table 2/3 defaults = the default bow and the ice block's defaults
  in.speed_m_per_s = 3 * kKnot;
  auto ref = lindqvist(in);
  for (const char* k : kLindqvistKeyNames) CHECK(r.count(k) == 1);
  CHECK(r["lindqvist_total_N"] == Approx(ref.total_N).epsilon(1e-14));
  CHECK(r["lindqvist_crushing_N"] == Approx(ref.crushing_N).epsilon(1e-14));
  CHECK(r["lindqvist_bending_N"] == Approx(ref.bending_N).epsilon(1e-14));
  CHECK(r["lindqvist_submersion_N"] == Approx(ref.submersion_N).epsilon(1e-14));
  CHECK(r["ice_thickness_m"] == 1.0);
  CHECK(r["flare_angle_deg"] == Approx(41.823922976691875));

  // Inputs follow the bow and the ice block.
  Hull h2;
  configureHull(h2, "speed_m_per_s: 2\nbow: {stem_angle_deg: 25, breadth: 20}\n"
                    "ice: {thickness: 0.5, bending_strength: 1e6, friction: 0.1}\n");
  LindqvistInput in2;
  in2.speed_m_per_s = 2;
  in2.stem_angle_deg = 25;
  in2.breadth_m = 20;
  in2.ice_thickness_m = 0.5;
  in2.bending_strength_Pa = 1e6;
  in2.friction = 0.1;
  CHECK(h2.lindqvistResult().total_N == Approx(lindqvist(in2).total_N).epsilon(1e-14));

  // No ice block: no Lindqvist keys.
  Hull h3;
  configureHull(h3, "speed_knots: 3\n");
  CHECK_FALSE(h3.hasLindqvist());
  h3.setup();
  CHECK(h3.finalize().count("lindqvist_total_N") == 0);

  // Errors name the key.
  Hull h4;
  CHECK_THROWS_WITH(configureHull(h4, "speed_knots: 3\nice: {bending_strength: 1e6}\n"),
                    Catch::Contains("modules.hull.ice.thickness"));
  CHECK_THROWS_WITH(configureHull(h4, "speed_knots: 3\nice: {thickness: 1, density: 1100}\n"),
                    Catch::Contains("modules.hull.ice.density"));
  CHECK_THROWS_WITH(configureHull(h4, "speed_knots: 3\nice: {thickness: 1, colour: 2}\n"),
                    Catch::Contains("modules.hull.ice.colour"));
  CHECK_THROWS_WITH(configureHull(h4, "speed_knots: 3\nice: {thickness: 1}\nlindqvist_hull: {length: 1}\n"),
                    Catch::Contains("modules.hull.lindqvist_hull"));
}
