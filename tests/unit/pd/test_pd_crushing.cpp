// The crushing limit at the hull contact (contact.crushing_pressure, modules/pd/src/contact.*,
// docs/ship.md "Crushing at the contact"): a rigid inclined face driven into an ice block crushes
// it at the given pressure over the face area inside the ice, and the load does not depend on dx.
//
// Reference (statics of a plane pressed into a block, written out here): the face is the plane
// x = x0(t) + z tan(alpha) (a stem inclined by alpha from the vertical), wider than the block in y
// and reaching beyond it in z. Once it has entered the whole thickness h, the part of it inside
// the ice has area A = w h / cos(alpha). A uniform pressure p on it is a force p A along the
// face normal (cos(alpha), 0, -sin(alpha)) on the ice, so
//     F_x = p w h            F_z = -p w h tan(alpha),
// whatever the penetration, the lattice or alpha.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "floe/params.hpp"
#include "pd_module.hpp"
#include "pd_test_util.hpp"

namespace {

constexpr double kPressure = 2.0e6;  // [Pa]
constexpr double kWidth = 1.0, kThickness = 0.5, kLength = 1.5;
constexpr double kSpeed = 2.0;  // [m/s] in +x

// critical_stretch 0.05: no bond fails in these tests unless stated; failure "bonds" or "contact"
// (contact.crushing_failure).
std::string blockYaml(double dx, double crushing_pressure, double critical_stretch = 0.05,
                      const char* failure = "bonds") {
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"(dimension: 3
dx: %.17g
threads: 1
material: {youngs_modulus: 6.83e9, poissons_ratio: 0.25, density: 894, critical_stretch: %.17g}
regions: [{min: [0.0, 0.0, 0.0], max: [%.17g, %.17g, %.17g]}]
boundary: [{min: [%.17g, 0.0, 0.0], max: [%.17g, %.17g, %.17g], type: fixed}]
contact: {csh_factor: 5, friction: 0, radius_factor: 0.5, crushing_pressure: %.17g, crushing_failure: %s}
)",
                dx, critical_stretch, kLength, kWidth, kThickness, kLength - 0.25, kLength, kWidth, kThickness,
                crushing_pressure, failure);
  return buf;
}

// A box x in [-3, 0] (the front face at x = 0 for z = 0), y in [-1, 2], z in [-1, 1.5], sheared
// so that its front and back faces are the planes x = x0 + z tan(alpha): 8 vertices, 12 triangles.
struct InclinedBox {
  double tan_alpha = 0;
  double x0 = 0;  // front face at z = 0, at t = 0
  floe::CouplingMesh mesh() const { return pdtest::boxHull(x0 - 3.0, x0, -1.0, 2.0, -1.0, 1.5, tan_alpha); }
  std::vector<double> positions(double t) const {
    auto p = mesh().points;
    for (std::size_t i = 0; i < p.size(); i += 3) p[i] += kSpeed * t;
    return p;
  }
};

struct Load {
  double fx = 0, fz = 0;  // time averages on the ice over the window [N]
  double area = 0;        // time-averaged crushing area [m^2]
  double max_area = 0;    // summary key contact_max_crushing_area_m2
  double crushed = -1;    // summary key contact_crushed_particles (crushing_failure: contact)
  double broken = 0;      // summary key broken_bonds
};

// Drives the face into the block until it is `depth` into the ice at z = 0; averages over the last
// `window` metres of travel (the face then is inside the whole thickness).
Load crush(double dx, double alpha_deg, double crushing_pressure, double depth = 0.5, double window = 0.3,
           double critical_stretch = 0.05, const char* failure = "bonds") {
  floe::pd::PdModule m;
  m.configure(floe::Params(floe::parseYaml(blockYaml(dx, crushing_pressure, critical_stretch, failure), "test"),
                           "modules.pd"));
  m.setup();
  InclinedBox box;
  box.tan_alpha = std::tan(alpha_deg * M_PI / 180.0);
  box.x0 = -kThickness * box.tan_alpha - 0.05;  // the top corner touches first, after 0.05 m
  m.adoptMesh("hull", box.mesh());
  (void)m.couplingMesh("hull");
  const double dt = 0.8 * m.stableTimeStep();
  m.initialize(dt);
  const double t_end = (depth - box.x0) / kSpeed, t_from = t_end - window / kSpeed;
  const auto steps = static_cast<std::uint64_t>(std::ceil(t_end / dt));
  std::vector<double> hforce(24);
  Load l;
  int n_avg = 0;
  for (std::uint64_t n = 0; n < steps; ++n) {
    m.readData("hull", "position", box.positions(static_cast<double>(n) * dt));
    floe::StepInfo info;
    info.step = n;
    info.time = static_cast<double>(n) * dt;
    info.dt = dt;
    m.advance(info);
    m.writeData("hull", "force", hforce);
    if (info.time < t_from) continue;
    floe::Scalars sc;
    m.scalars(sc);
    const auto names = sc.names();
    const auto values = sc.values();
    auto value = [&](const std::string& k) {
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == k) return values[i];
      FAIL("scalar " << k << " missing");
      return 0.0;
    };
    l.fx += value("contact_force_x_N");
    l.fz += value("contact_force_z_N");
    if (crushing_pressure > 0) l.area += value("contact_crushing_area_m2");
    ++n_avg;
  }
  REQUIRE(n_avg > 100);
  l.fx /= n_avg;
  l.fz /= n_avg;
  l.area /= n_avg;
  std::map<std::string, double> r = m.finalize();
  if (crushing_pressure > 0) {
    REQUIRE(r.count("contact_max_crushing_area_m2") == 1);
    l.max_area = r["contact_max_crushing_area_m2"];
  }
  if (std::string(failure) == "contact") {
    REQUIRE(r.count("contact_crushed_particles") == 1);
    l.crushed = r["contact_crushed_particles"];
  } else {
    CHECK(r.count("contact_crushed_particles") == 0);
  }
  REQUIRE(r.count("broken_bonds") == 1);
  l.broken = r["broken_bonds"];
  return l;
}

}  // namespace

TEST_CASE("crushing at the contact: an inclined face crushes a block at p over its area inside the ice, for any dx",
          "[pd][contact][crushing]") {
  const double alpha = 30.0, ta = std::tan(alpha * M_PI / 180.0);
  const double fx_ref = kPressure * kWidth * kThickness;  // 1.0 MN
  const double fz_ref = -fx_ref * ta;
  const double area_ref = kWidth * kThickness / std::cos(alpha * M_PI / 180.0);
  std::vector<double> fx, err;
  for (double dx : {0.125, 0.0625}) {
    const Load l = crush(dx, alpha, kPressure);
    std::printf("crushing dx %.4g m: Fx %.4g N (ref %.4g, %+.2f %%), Fz %.4g N (ref %.4g, %+.2f %%), area %.4g m^2 "
                "(ref %.4g), max area %.4g\n",
                dx, l.fx, fx_ref, 100 * (l.fx / fx_ref - 1), l.fz, fz_ref, 100 * (l.fz / fz_ref - 1), l.area, area_ref,
                l.max_area);
    INFO("dx " << dx << ": Fx " << l.fx << " Fz " << l.fz << " area " << l.area);
    // Tolerance 5 %. The lattice points in the contact band (|s| < r, a slab dx thick) average
    // to the face area when they are still; a contacted particle is pushed along by the face
    // before it is overrun, so it stays in the band a little longer and the time-averaged area
    // is a few per cent above the geometric one (measured 2026-12-17: +3.5 % at dx = 0.125 m,
    // +2.5 % at 0.0625 m), an excess that falls with dx.
    CHECK(std::abs(l.fx / fx_ref - 1) < 0.05);
    CHECK(std::abs(l.fz / fz_ref - 1) < 0.05);
    CHECK(std::abs(l.area / area_ref - 1) < 0.05);
    CHECK(l.max_area >= l.area);
    fx.push_back(l.fx);
    err.push_back(std::abs(l.area / area_ref - 1));
  }
  // Halving dx changes the load by less than 2 %, and the area error falls.
  CHECK(std::abs(fx[1] / fx[0] - 1) < 0.02);
  CHECK(err[1] < err[0]);
}

TEST_CASE("crushing at the contact: without crushing_pressure the contact is eq. 28 alone and far stiffer",
          "[pd][contact][crushing]") {
  // A vertical face (alpha = 0) 0.1 m into the block, whose far end is fixed 1.25 m away: with the
  // paper's penalty contact only, the face compresses the block elastically (8 % strain, a load of
  // order E 0.08 w h = 2.7e8 N) instead of crushing it; with the limit the load is p w h.
  const Load l = crush(0.125, 0.0, 0.0, 0.1, 0.05);
  std::printf("no crushing limit: Fx %.4g N at 0.05-0.1 m\n", l.fx);
  CHECK(l.fx > 20 * kPressure * kWidth * kThickness);
  const Load capped = crush(0.125, 0.0, kPressure, 0.1, 0.05);
  std::printf("crushing limit: Fx %.4g N at 0.05-0.1 m (p w h %.4g N)\n", capped.fx, kPressure * kWidth * kThickness);
  CHECK(std::abs(capped.fx / (kPressure * kWidth * kThickness) - 1) < 0.05);
}

TEST_CASE("crushing at the contact: with crushing_failure: contact the crushed ice is the swept volume, at p over "
          "the face",
          "[pd][contact][crushing]") {
  // A vertical face 0.3 m into the block at p = 2 MPa, with the bonds of the 2-layer sheet
  // (s0 = 1.02e-3, from modules.pd.flexural_strength). With crushing as the only failure at the
  // contact, the load is p w h (statics, above) at either dx, and a particle is crushed (all its
  // bonds broken) once the face has passed its centre by r = dx / 2: the layers of particles with
  // centres (i + 1/2) dx <= d - r, i.e. floor(d / dx) layers of (w / dx)(h / dx) particles
  // (d = 0.3 m lies 0.4 dx and 0.8 dx from a threshold at dx = 0.125 and 0.0625 m).
  // With the 4-layer sheet's s0 = 3.67e-4 (s0 E = 2.5 MPa) the block itself fails under the
  // stress waves of the 2 m/s impact (at dx = 0.0625 m, 2 MPa; at 3.5 MPa at either dx, with
  // either crushing_failure; measured 2026-12-17), which this test is not about.
  const double p = 2.0e6, s0 = 1.0218e-3, depth = 0.3;
  const double fx_ref = p * kWidth * kThickness;
  std::vector<double> fx;
  for (double dx : {0.125, 0.0625}) {
    const Load l = crush(dx, 0.0, p, depth, 0.15, s0, "contact");
    const double layers = std::floor(depth / dx + 1e-9);
    const double crushed_ref = layers * std::round(kWidth / dx) * std::round(kThickness / dx);
    std::printf("crushing_failure contact, dx %.4g m: Fx %.4g N (p w h %.4g, %+.2f %%), crushed %.0f (ref %.0f), "
                "broken bonds %.0f\n",
                dx, l.fx, fx_ref, 100 * (l.fx / fx_ref - 1), l.crushed, crushed_ref, l.broken);
    INFO("dx " << dx << ": Fx " << l.fx << " crushed " << l.crushed);
    // Tolerance 5 %: as above, plus the contacted particles, which now keep their bonds, ride
    // with the face a little longer before it overruns them (measured 2026-12-17: +3.0 % at
    // dx = 0.125 m).
    CHECK(std::abs(l.fx / fx_ref - 1) < 0.05);
    CHECK(l.crushed == crushed_ref);
    CHECK(l.broken > 0);
    fx.push_back(l.fx);
  }
  CHECK(std::abs(fx[1] / fx[0] - 1) < 0.03);
}

TEST_CASE("crushing at the contact: crushing_failure: contact needs a crushing_pressure", "[pd][contact][crushing]") {
  floe::pd::PdModule m;
  CHECK_THROWS_WITH(m.configure(floe::Params(floe::parseYaml(blockYaml(0.125, 0.0, 0.05, "contact"), "test"),
                                             "modules.pd")),
                    Catch::Contains("modules.pd.contact.crushing_failure") && Catch::Contains("crushing_pressure > 0"));
}
