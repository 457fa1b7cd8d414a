// floe-fem-dealii, the independent reference FEM on deal.II (issue 16), swapped into the shipped
// scenes with one --set and compared with floe's own FEM and with the converged 3D solution.
// Every case runs `floe` as a user would; docs/fem.md ("The deal.II reference") has the numbers.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "helpers.hpp"

using namespace floe::test;

namespace {

const char* kDealii = "--set modules.fem.exec=floe-fem-dealii";

std::string runScene(const std::string& scene, const std::string& tag, const std::string& extra) {
  for (const char* e : {"floe", "floe-fem", "floe-fem-implicit", "floe-fem-dealii"}) {
    INFO(bin(e) << " must be built: deal.II (libdeal.ii-dev) is installed by scripts/install-deps.sh");
    REQUIRE(std::filesystem::exists(bin(e)));
  }
  const std::string out = tempDir("fem-dealii-" + tag);
  const std::string cmd = bin("floe") + " run " + scene + " --out " + out + " --quiet " + extra;
  const Result r = sh(cmd);
  INFO(cmd << "\n" << r.output);
  REQUIRE(r.status == 0);
  return out;
}

std::string summary(const std::string& dir) { return readFile(dir + "/summary.json"); }

// Times of the upward zero crossings of a sampled signal (linear interpolation).
std::vector<double> upCrossings(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> out;
  for (std::size_t i = 1; i < y.size(); ++i)
    if (y[i - 1] < 0 && y[i] >= 0) out.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-y[i - 1]) / (y[i] - y[i - 1]));
  return out;
}

}  // namespace

// Q1 is the plain trilinear hexahedron with 2 x 2 x 2 Gauss points: the same discrete problem as
// floe-fem's `formulation: full`, assembled here by deal.II from its own mesh, shape functions,
// constraints and face integrals. The two must agree to round-off; any difference in mesh,
// boundary conditions, loads or assembly would show. floe's default element (incompatible modes)
// does not lock in bending: Q1 is stiffer than it.
TEST_CASE("deal.II Q1 is floe-fem's plain hex8, and stiffer than its incompatible element", "[fem_dealii][scene]") {
  const std::string beam = source("configs/beam_fem.yaml");
  const double q1 = jsonNumber(summary(runScene(beam, "q1", kDealii)), "tip_deflection_m");
  const std::string plain =
      summary(runScene(beam, "plain", "--set modules.fem.exec=floe-fem-implicit --set modules.fem.formulation=full"));
  const std::string incompatible = summary(runScene(beam, "incompatible", "--set modules.fem.exec=floe-fem-implicit"));
  const double full = jsonNumber(plain, "tip_deflection_m"), inc = jsonNumber(incompatible, "tip_deflection_m");
  std::printf("beam 16x4x4: deal.II Q1 %.10e, floe hex8 full %.10e (rel. %.2e), floe incompatible %.6e (Q1 %.2f %% stiffer)\n",
              q1, full, std::abs(q1 / full - 1), inc, 100 * (1 - q1 / inc));
  CHECK(q1 == Approx(full).epsilon(1e-9));  // tolerance: round-off of two direct solves
  CHECK(std::abs(q1) < std::abs(inc));      // locking: the plain element is stiffer
  CHECK(1 - q1 / inc > 0.02);               // by 3.0 % (docs/fem.md: full 16x4x4 is -3.7 % off)
}

// The 2D plate element (element: quad4, plane stress, thickness t): deal.II's Q1 on
// quadrilaterals is floe's plain quad4 (formulation: full) of the same mesh; both solve the
// plane-stress cantilever of tests/unit/fem/test_beam.cpp (8 x 2 mm, t = 2 mm, E = 1 GPa,
// nu = 0.25, 0.64 N at the free end). Incompatible modes do not lock: Q1 is stiffer.
TEST_CASE("deal.II quad4 is floe-fem's plain plane-stress quad4, and stiffer than its incompatible one",
          "[fem_dealii][scene][2d]") {
  const std::string dir = tempDir("fem-dealii-quad4-scene");
  const std::string scene = dir + "/cantilever_2d.yaml";
  writeFile(scene,
            "scene: cantilever_2d\n"
            "modules:\n"
            "  fem:\n"
            "    exec: floe-fem-implicit\n"
            "    analysis: static\n"
            "    element: quad4\n"
            "    thickness: 2.0e-3\n"
            "    material: {E: 1.0e9, nu: 0.25, rho: 900}\n"
            "    mesh: {size: [8.0e-3, 2.0e-3, 0], divisions: [16, 4, 1]}\n"
            "    fixed: [{face: xmin}]\n"
            "    probe: {face: xmax, component: y}\n"
            "    tractions: [{face: xmax, total: [0, -0.64, 0]}]\n"
            "time: {steps: 1}\n");
  const std::string q1 = summary(runScene(scene, "quad4-q1", kDealii));
  const double tip = jsonNumber(q1, "tip_deflection_m");
  const double full =
      jsonNumber(summary(runScene(scene, "quad4-full", "--set modules.fem.formulation=full")), "tip_deflection_m");
  const double inc = jsonNumber(summary(runScene(scene, "quad4-incompatible", "")), "tip_deflection_m");
  std::printf("plane-stress cantilever 16x4: deal.II quad4 %.10e, floe quad4 full %.10e (rel. %.2e), incompatible %.6e\n",
              tip, full, std::abs(tip / full - 1), inc);
  CHECK(tip == Approx(full).epsilon(1e-9));  // tolerance: round-off of two direct solves
  CHECK(jsonNumber(q1, "reaction_force_N") == Approx(-0.64).epsilon(1e-9));  // the load, through t and the edge
  CHECK(1 - tip / inc > 0.02);               // locking: 2.8 % stiffer
}

// The coupled plate with a central crack (configs/plate_crack_pdfem.yaml, paper Section 4.2)
// with the deal.II FEM regions, against the PD-only plate (configs/plate_crack_pd.yaml, the
// reference of that scene) after 450 steps, when the tips are half-way to the edges. With the
// FEM regions at 32 x 8 quads (the scene's comment: the paper's 8 x 2 quads of 25 dx pass the
// edge load on too early or too late: floe-fem +2 dx, deal.II's consistent mass -5 dx at this
// step, docs/fem.md) the tips are within 1 dx of the PD-only plate's.
TEST_CASE("the coupled cracking plate with deal.II quad4 regions against the PD-only plate", "[fem_dealii][scene][2d]") {
  const std::string steps = "--set time.steps=450";
  const std::string pd_only = summary(runScene(source("configs/plate_crack_pd.yaml"), "plate-pd", steps));
  const std::string coupled =
      summary(runScene(source("configs/plate_crack_pdfem.yaml"), "plate-dealii",
                       std::string(kDealii) + " " + steps +
                           " --set modules.fem.mesh.boxes.0.divisions=[32,8,1]"
                           " --set modules.fem.mesh.boxes.1.divisions=[32,8,1]"));
  const double dx = 2.5e-4;
  for (const char* key : {"crack_tip_left_m", "crack_tip_right_m"}) {
    const double a = jsonNumber(pd_only, key), b = jsonNumber(coupled, key);
    std::printf("plate at step 450: %s PD-only %+.6f m, PD + deal.II FEM %+.6f m (%.1f dx)\n", key, a, b, (b - a) / dx);
    CHECK(std::abs(a) > 0.01);                 // half-way: the tips have run from the 5 mm pre-crack
    CHECK(std::abs(b - a) <= 1.01 * dx);      // tolerance: 1 dx
  }
}

// The converged 3D tip of this cantilever is -8.476e-5 m (+- 0.05 %): floe-fem-implicit's
// incompatible hexahedra at 32x8x8 and 48x12x12 extrapolated with their observed order
// (docs/fem.md), an independent element and code. Beam theory brackets it: Euler-Bernoulli
// F L^3 / (3 E I) = 8.192e-5 m below, Timoshenko (Cowper's kappa) 8.570e-5 m above.
TEST_CASE("deal.II Q2 at 16x4x4 is within 0.3 % of the converged 3D cantilever", "[fem_dealii][scene]") {
  const std::string s = summary(runScene(source("configs/beam_fem.yaml"), "q2", std::string(kDealii) + " --set modules.fem.element=Q2"));
  const double tip = jsonNumber(s, "tip_deflection_m"), converged = -8.476e-5;
  const double L = 8e-3, b = 2e-3, h = 2e-3, E = 1e9, nu = 0.25, F = 0.64;
  const double I = b * h * h * h / 12, G = E / (2 * (1 + nu)), kappa = 10 * (1 + nu) / (12 + 11 * nu);
  const double eb = F * L * L * L / (3 * E * I), timo = eb + F * L / (kappa * G * b * h);
  std::printf("beam 16x4x4 Q2: tip %.6e m, %.3f %% against the converged %.4e m; EB %.4e, Timoshenko %.4e\n", tip,
              100 * (tip / converged - 1), converged, eb, timo);
  CHECK(tip == Approx(converged).epsilon(0.003));  // the 0.3 %
  CHECK(std::abs(tip) > eb);
  CHECK(std::abs(tip) < timo);
  CHECK(jsonNumber(s, "reaction_force_N") == Approx(-0.64).epsilon(1e-9));  // equilibrium of the supports
}

// Free vibration: the beam released from its static deflection under the tip load (until: 0,
// initial_state: static). The first bending period from Newmark (deal.II Q2 at 8x2x2, consistent
// mass; static tip -0.42 % from the converged one) against floe-fem's explicit central difference
// (incompatible hex8 16x4x4, lumped mass; static tip -0.66 %). 1.4 periods: two upward crossings.
// The beam released from its static deflection: a FEM-only dynamic scene (written to `dir`).
std::string vibrationScene(const std::string& dir) {
  const std::string scene = dir + "/vibration.yaml";
  writeFile(scene,
            "scene: beam_vibration\n"
            "modules:\n"
            "  fem:\n"
            "    exec: floe-fem\n"
            "    analysis: dynamic\n"
            "    element: hex8\n"
            "    material: {E: 1.0e9, nu: 0.25, rho: 900}\n"
            "    mesh: {origin: [0, 0, 0], size: [8.0e-3, 2.0e-3, 2.0e-3], divisions: [16, 4, 4]}\n"
            "    fixed: [{face: xmin, components: xyz}]\n"
            "    tractions: [{face: xmax, total: [0, 0, -0.64], until: 0}]\n"
            "    initial_state: static\n"
            "    probe: {face: xmax, component: z}\n"
            "time: {dt: auto, safety: 0.9, end: 2.7e-4}\n"
            "output: {interval: 2, fields: 0}\n");
  return scene;
}

TEST_CASE("the beam's first bending frequency: deal.II Newmark against floe-fem explicit", "[fem_dealii][scene]") {
  const std::string scene = vibrationScene(tempDir("fem-dealii-vibration-scene"));
  double period[2] = {0, 0}, amplitude[2] = {0, 0};
  const char* label[2] = {"floe-fem explicit 16x4x4", "deal.II Q2 8x2x2 Newmark"};
  for (int k = 0; k < 2; ++k) {
    const std::string out =
        runScene(scene, k ? "vib-dealii" : "vib-floe",
                 k ? std::string(kDealii) + " --set modules.fem.element=Q2 --set modules.fem.mesh.divisions=[8,2,2]" : "");
    const auto t = readDataset(out + "/results.h5", "/time");
    const auto y = readDataset(out + "/results.h5", "/fem/tip_deflection");
    REQUIRE(t.size() == y.size());
    const auto up = upCrossings(t, y);
    INFO(label[k] << ": " << up.size() << " upward zero crossings");
    REQUIRE(up.size() >= 2);
    period[k] = (up.back() - up.front()) / double(up.size() - 1);
    amplitude[k] = -y.front();
  }
  std::printf("beam free vibration: period %s %.6e s (%.1f Hz), %s %.6e s (%.1f Hz): %.3f %%\n", label[0], period[0],
              1 / period[0], label[1], period[1], 1 / period[1], 100 * (period[1] / period[0] - 1));
  CHECK(period[1] == Approx(period[0]).epsilon(0.01));        // the 1 %
  CHECK(amplitude[1] == Approx(amplitude[0]).epsilon(0.01));  // the same static start
}

// The floating PD-FEM sheet with no ship (configs/ice_sheet_pdfem.yaml, docs/floating.md) with the
// deal.II far field: weight, buoyancy and the Winkler foundation balance, max |u| < 1e-6 m for 1 s.
// With `exec` alone: a coupled dynamic scene gets solver: central by default, because Newmark
// coupled explicitly with PD grows from rest (docs/fem.md).
TEST_CASE("the floating PD-FEM sheet stays at rest with the deal.II far field", "[fem_dealii][scene]") {
  const std::string out = runScene(source("configs/ice_sheet_pdfem.yaml"), "sheet",
                                   std::string(kDealii) + " --set output.fields=1140");
  double umax[2] = {0, 0};
  const char* modules[2] = {"pd", "fem"};
  for (int m = 0; m < 2; ++m)
    for (int k = 0; k <= 10; ++k) {
      const auto u = readDataset(out + "/" + modules[m] + "_fields.h5", "/step_" + std::to_string(k) + "/displacement");
      for (double v : u) umax[m] = std::max(umax[m], std::isfinite(v) ? std::abs(v) : 1e300);
    }
  std::printf("floating sheet, deal.II far field: max |u| PD %.3e m, FEM %.3e m over 1 s\n", umax[0], umax[1]);
  CHECK(umax[0] < 1e-6);
  CHECK(umax[1] < 1e-6);
}

// The coupled cantilever (configs/beam_pdfem.yaml: FEM clamped half, PD loaded half, embedded
// layers, damped dynamics to equilibrium). deal.II Q1 with solver: central is the same discrete
// FEM as floe-fem's plain hexahedron (formulation: full), with the consistent instead of the
// lumped mass; the equilibrium does not depend on the mass, so the two coupled runs must end at
// the same tip, to the stop criterion (relative residual 1e-6 in both modules). This checks the
// coupling path (interface mesh, node-to-dof map, forces read, displacements written).
TEST_CASE("the coupled PD-FEM beam with deal.II Q1 against floe-fem's plain hexahedron", "[fem_dealii][scene]") {
  const std::string scene = source("configs/beam_pdfem.yaml");
  const double own =
      jsonNumber(summary(runScene(scene, "pdfem-floe", "--set modules.fem.formulation=full")), "tip_deflection_m");
  const double q1 = jsonNumber(summary(runScene(scene, "pdfem-q1", kDealii)), "tip_deflection_m");  // central: the default here
  std::printf("coupled beam: floe-fem full %.9e m, deal.II Q1 central %.9e m: %.2e\n", own, q1, std::abs(q1 / own - 1));
  CHECK(q1 == Approx(own).epsilon(1e-5));  // tolerance: the stop criterion's residual 1e-6, with margin
}

// The same beam with deal.II Q2 against floe-fem. On the scene's FEM half (4 x 2 x 2 cells of
// 1 mm) floe's incompatible hexahedron is 1.5 % stiffer than Q2 (as on the FEM-only beam at that
// cell size: -1.7 % against -0.4 %), so the comparison is made where floe-fem's own mesh error is
// below the tolerance: its FEM half at 8 x 4 x 4 (docs/fem.md: 4/8/16 and Q2 4/8 both extrapolate
// to -8.72e-5 m). Q2 couples through hex27 cells (every dof of the interface cells), time.safety
// 0.6 because the consistent-mass Q2 limit lies just below PD's and the interface bonds stiffen it.
TEST_CASE("the coupled PD-FEM beam with deal.II Q2 against floe-fem", "[fem_dealii][scene]") {
  const std::string scene = source("configs/beam_pdfem.yaml");
  const double own =
      jsonNumber(summary(runScene(scene, "pdfem-floe8", "--set modules.fem.mesh.divisions=[8,4,4]")), "tip_deflection_m");
  const double q2 = jsonNumber(
      summary(runScene(scene, "pdfem-q2",
                       std::string(kDealii) + " --set modules.fem.element=Q2 --set time.safety=0.6")),
      "tip_deflection_m");
  std::printf("coupled beam: floe-fem (FEM half 8x4x4) %.6e m, deal.II Q2 (4x2x2) %.6e m: %.3f %%\n", own, q2,
              100 * (q2 / own - 1));
  CHECK(q2 == Approx(own).epsilon(0.005));  // the 0.5 %
}

// Newmark coupled explicitly with PD diverges in the coupled beam (docs/fem.md); the module stops
// it with a message instead of reporting a diverged tip with exit 0.
TEST_CASE("a diverging PD-FEM coupling stops with a message", "[fem_dealii][scene]") {
  const std::string out = tempDir("fem-dealii-diverge");
  const std::string cmd = bin("floe") + " run " + source("configs/beam_pdfem.yaml") + " --out " + out +
                          " --quiet --set modules.fem.exec=floe-fem-dealii --set modules.fem.solver=newmark";
  const Result r = sh(cmd);
  INFO(cmd << "\n" << r.output);
  CHECK(r.status != 0);
  const bool named = r.output.find("the run went unstable") != std::string::npos ||
                     r.output.find("non-finite") != std::string::npos;
  CHECK(named);
  CHECK(!std::filesystem::exists(out + "/summary.json"));
}

// Checkpoint and restart: the Newmark run (Q1, 1550 steps) killed (SIGKILL of floe) after a checkpoint and resumed
// with --restart ends with results.h5 and the field file of the uninterrupted run, bitwise.
TEST_CASE("deal.II Newmark killed after a checkpoint resumes bitwise", "[fem_dealii][scene][restart]") {
  const std::string dir = tempDir("fem-dealii-restart");
  const std::string scene = vibrationScene(dir);
  const std::string sets = std::string(kDealii) + " --set output.fields=500";
  const std::string ref = runScene(scene, "restart-ref", sets), run = dir + "/run";
  // (append, not operator+ on a literal: GCC 12's -Wrestrict false positive, PR 105329)
  std::string kill_cmd("(");
  kill_cmd.append(bin("floe")).append(" run ").append(scene).append(" --out ").append(run).append(" --quiet ");
  kill_cmd.append(sets).append(" --checkpoint-every 300 & FP=$!; while [ ! -f ").append(run);
  kill_cmd.append("/checkpoints/latest ]; do sleep 0.02; done; sleep 0.3; kill -9 $FP; wait $FP; echo rc=$?)");
  const Result killed = sh(kill_cmd);
  INFO(killed.output);
  REQUIRE(std::filesystem::exists(run + "/checkpoints/latest"));
  REQUIRE_FALSE(std::filesystem::exists(run + "/summary.json"));
  const Result resumed = sh(bin("floe") + " run --restart " + run + " --quiet");
  INFO(resumed.output);
  REQUIRE(resumed.status == 0);
  for (const char* d : {"/time", "/fem/tip_deflection", "/fem/kinetic_energy", "/fem/strain_energy", "/fem/external_work"})
    CHECK(readDataset(run + "/results.h5", d) == readDataset(ref + "/results.h5", d));
  for (int k = 0; k <= 3; ++k) {
    const std::string f = "/step_" + std::to_string(k) + "/displacement";
    CHECK(readDataset(run + "/fem_fields.h5", f) == readDataset(ref + "/fem_fields.h5", f));
  }
}

