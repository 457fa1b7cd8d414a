// The hull module through its contract: motion at the given speed, force and moment sums,
// contact statistics, scene errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "floe/params.hpp"
#include "hull.hpp"
#include "lindqvist.hpp"

using namespace floe;
using namespace floe::hull;

namespace {
Params section(const std::string& yaml) { return Params(parseYaml(yaml, "test"), "modules.hull"); }
void configure(Hull& h, const std::string& yaml) {
  Params p = section(yaml);
  h.configure(p);
  p.finish();
}
}  // namespace

TEST_CASE("hull moves at the prescribed speed (knots = 1852/3600 m/s)") {
  Hull h;
  configure(h, "speed_knots: 3\nstart_position: [10, 2, 0.5]\n");
  h.setup();
  CHECK(h.stableTimeStep() == std::numeric_limits<double>::infinity());
  const double dt = 1e-3, v = 3 * 1852.0 / 3600.0;
  CHECK(h.config().speed == Approx(v).epsilon(1e-15));
  CouplingMesh cm = h.couplingMesh("surface");
  CHECK(cm.cell_type == "tri3");
  CHECK(cm.cells == h.localMesh().triangles);
  REQUIRE(cm.pointCount() == h.localMesh().vertexCount());
  h.initialize(dt);
  std::vector<double> pos(cm.points.size()), force(cm.points.size(), 0.0);
  h.writeData("surface", "position", pos);
  for (std::size_t i = 0; i < pos.size(); ++i) CHECK(pos[i] == cm.points[i]);
  CHECK(pos[0] == Approx(h.localMesh().points[0] + 10.0));
  const int steps = 250;
  for (int n = 0; n < steps; ++n) {
    h.readData("surface", "force", force);
    StepInfo s;
    s.step = n;
    s.time = n * dt;
    s.dt = dt;
    h.advance(s);
    h.writeData("surface", "position", pos);
  }
  for (std::size_t i = 0; i < h.localMesh().vertexCount(); ++i) {
    CHECK(pos[3 * i] == Approx(h.localMesh().points[3 * i] + 10.0 + v * steps * dt).margin(1e-12));
    CHECK(pos[3 * i + 1] == Approx(h.localMesh().points[3 * i + 1] + 2.0).margin(1e-12));
    CHECK(pos[3 * i + 2] == Approx(h.localMesh().points[3 * i + 2] + 0.5).margin(1e-12));
  }
  auto r = h.finalize();
  CHECK(r.at("mean_ice_force_x_N") == 0.0);  // no contact
  CHECK(r.at("ice_contact_time_s") == 0.0);
  CHECK(r.at("time_averaged_ice_resistance_N") == 0.0);
  CHECK(std::isnan(r.at("first_ice_contact_s")));  // null in summary.json
  CHECK(r.at("speed_m_per_s") == Approx(v));
}

TEST_CASE("speed in m/s and a heading") {
  Hull h;
  configure(h, "speed_m_per_s: 2.0\nheading: [0, -2, 0]\n");
  h.setup();
  auto o = h.originAt(1.5);
  CHECK(o[0] == 0.0);
  CHECK(o[1] == Approx(-3.0));
}

TEST_CASE("force and moment sums about the reference point") {
  std::vector<double> pts = {1, 0, 0, 0, 2, 0, 0, 0, 3};
  std::vector<double> f = {0, 10, 0, 0, 0, -5, 7, 0, 0};
  std::array<double, 3> F, M;
  forceAndMoment(pts, f, {0, 0, 0}, F, M);
  CHECK(F[0] == 7);
  CHECK(F[1] == 10);
  CHECK(F[2] == -5);
  // r x f: (1,0,0)x(0,10,0) = (0,0,10); (0,2,0)x(0,0,-5) = (-10,0,0); (0,0,3)x(7,0,0) = (0,21,0)
  CHECK(M[0] == -10);
  CHECK(M[1] == 21);
  CHECK(M[2] == 10);
  forceAndMoment(pts, f, {1, 1, 1}, F, M);  // M' = M - (r0 x F)
  // r0 x F = (1,1,1) x (7,10,-5) = (1*-5 - 1*10, 1*7 - 1*-5, 1*10 - 1*7) = (-15, 12, 3)
  CHECK(M[0] == Approx(-10 + 15));
  CHECK(M[1] == Approx(21 - 12));
  CHECK(M[2] == Approx(10 - 3));
}

TEST_CASE("ice load scalars and statistics over the contact interval") {
  Hull h;
  configure(h, "speed_knots: 2\nmoment_reference: [0, 0, 0]\n");
  h.setup();
  const double dt = 0.01;
  h.initialize(dt);
  std::size_t nv = h.localMesh().vertexCount();
  std::vector<double> force(3 * nv, 0.0);
  // steps 0-1: no contact; steps 2-4: a total of Fx = -100, -200, -300 N spread over vertices
  // 0 and 1; step 5: no contact
  std::vector<double> fx = {0, 0, -100, -200, -300, 0};
  Scalars sc;
  for (int n = 0; n < 6; ++n) {
    std::fill(force.begin(), force.end(), 0.0);
    force[0] = 0.25 * fx[n];
    force[3] = 0.75 * fx[n];
    force[3 + 2] = n == 3 ? 40.0 : 0.0;  // a vertical component at step 3
    h.readData("surface", "force", force);
    StepInfo s;
    s.step = n;
    s.time = n * dt;
    s.dt = dt;
    h.advance(s);
    sc.clear();
    h.scalars(sc);
    CHECK(sc.names()[0] == "ice_force_x_N");
    CHECK(sc.values()[0] == Approx(fx[n]));
    if (n == 3) {
      CHECK(sc.values()[2] == Approx(40.0));
      // moment about the moving origin: sum over vertices of (p - o) x f = local coordinates x f
      const auto& lp = h.localMesh().points;
      double mz = lp[0] * 0 - lp[1] * force[0] + lp[3] * 0 - lp[4] * force[3];
      double my = lp[2] * force[0] - lp[0] * 0 + lp[5] * force[3] - lp[3] * force[5];
      CHECK(h.moment()[2] == Approx(mz).margin(1e-9));
      CHECK(h.moment()[1] == Approx(my).margin(1e-9));
    }
  }
  auto r = h.finalize();
  CHECK(r.at("mean_ice_force_x_N") == Approx(-200.0));
  CHECK(r.at("max_ice_force_x_N") == Approx(-100.0));
  CHECK(r.at("std_ice_force_x_N") == Approx(std::sqrt(20000.0 / 3.0)));
  CHECK(r.at("mean_ice_resistance_N") == Approx(200.0));  // heading +x: resistance = -Fx
  CHECK(r.at("max_ice_resistance_N") == Approx(300.0));
  CHECK(r.at("ice_contact_time_s") == Approx(3 * dt));
  // from the first contact (step 2) to the end (6 steps): (100 + 200 + 300 + 0) / 4
  CHECK(r.at("time_averaged_ice_resistance_N") == Approx(150.0));
  CHECK(r.at("first_ice_contact_s") == Approx(2 * dt));
}

TEST_CASE("hull scene errors name the key") {
  Hull h;
  CHECK_THROWS_WITH(configure(h, "start_position: [0, 0, 0]\n"), Catch::Contains("speed_knots"));
  CHECK_THROWS_WITH(configure(h, "speed_knots: 3\nspeed_m_per_s: 1\n"), Catch::Contains("not both"));
  CHECK_THROWS_WITH(configure(h, "speed_knots: 3\nbow: {draft: 20}\n"), Catch::Contains("modules.hull.bow.draft"));
  CHECK_THROWS_WITH(configure(h, "speed_knots: 3\nbow: {stem_agle_deg: 20}\n"), Catch::Contains("stem_agle_deg"));
  CHECK_THROWS_WITH(configure(h, "speed_knots: 3\ngeometry: stl\nstl: {file: /nonexistent/hull.stl}\n"),
                    Catch::Contains("/nonexistent/hull.stl"));
}

// ---- checkpoint / restart (issue 7 item 1)

#include <cstring>
#include <filesystem>

#include "../fem/checkpoint_test_util.hpp"

namespace {

// Drives the hull as the orchestrator does, with a contact force that comes and goes; records
// every value it hands out (positions, scalars) and writes fields every 4 steps.
struct HullDriver {
  std::string dir;
  double dt = 0.01;
  std::uint64_t steps = 0;
  int index = 0;
  std::vector<double> record;
  void run(Hull& h, std::uint64_t from, std::uint64_t to) {
    const std::size_t nv = h.localMesh().vertexCount();
    for (std::uint64_t n = from; n < to; ++n) {
      std::vector<double> f(3 * nv, 0.0);
      if (n % 7 != 3)  // contact in most steps, not all
        for (std::size_t i = 0; i < nv; ++i) {
          f[3 * i] = -1e3 * (1 + std::sin(0.3 * double(n) + double(i)));
          f[3 * i + 1] = 2e2 * std::cos(0.17 * double(n * i));
          f[3 * i + 2] = 5e2 * std::sin(0.05 * double(n) + 0.1 * double(i));
        }
      h.readData("surface", "force", f);
      StepInfo s;
      s.step = n;
      s.time = double(n) * dt;
      s.dt = dt;
      h.advance(s);
      std::vector<double> p(3 * nv);
      h.writeData("surface", "position", p);
      record.insert(record.end(), p.begin(), p.end());
      Scalars sc;
      h.scalars(sc);
      record.insert(record.end(), sc.values().begin(), sc.values().end());
      if ((n + 1) % 4 == 0 || n + 1 == steps) {
        OutputRequest r;
        r.dir = dir;
        r.name = "hull";
        r.step = n + 1;
        r.time = double(n + 1) * dt;
        r.index = index++;
        r.last = n + 1 == steps;
        h.writeOutput(r);
      }
    }
  }
  void finish(Hull& h) {
    for (const auto& [k, v] : h.finalize()) record.push_back(v);
  }
};

void startHull(Hull& h, const std::string& yaml, double dt) {
  configure(h, yaml);
  h.setup();
  (void)h.couplingMesh("surface");
  h.initialize(dt);
}

}  // namespace

TEST_CASE("hull restarts bitwise from a checkpoint (forces, statistics, fields)", "[hull][checkpoint]") {
  namespace fs = std::filesystem;
  const std::string yaml = "speed_knots: 3\nstart_position: [-5, 0, 0]\ncontact_threshold_N: 100\n";
  for (std::uint64_t k : {std::uint64_t(2), std::uint64_t(13), std::uint64_t(16)}) {
    const std::string base = cptest::freshDir("hull-" + std::to_string(k));
    const std::string cp = base + "/hull.ckpt";
    fs::create_directories(base + "/a");
    fs::create_directories(base + "/b");
    const std::uint64_t steps = 30;
    Hull a;
    HullDriver da;
    da.dir = base + "/a";
    da.steps = steps;
    startHull(a, yaml, da.dt);
    da.run(a, 0, k);
    a.saveCheckpoint(cp);
    HullDriver db = da;
    const std::size_t mark = da.record.size();
    da.run(a, k, steps);
    da.finish(a);
    fs::copy_file(base + "/a/hull_fields.h5", base + "/b/hull_fields.h5");
    Hull b;
    db.dir = base + "/b";
    db.record.clear();
    startHull(b, yaml, db.dt);
    b.restoreCheckpoint(cp);
    db.run(b, k, steps);
    db.finish(b);
    const std::vector<double> tail(da.record.begin() + static_cast<std::ptrdiff_t>(mark), da.record.end());
    INFO("checkpoint after step " << k - 1);
    REQUIRE(tail.size() == db.record.size());
    REQUIRE(cptest::bitwiseEqual(tail, db.record));
    const auto fa = cptest::datasets(base + "/a/hull_fields.h5"), fb = cptest::datasets(base + "/b/hull_fields.h5");
    REQUIRE(fa.size() > 2);
    REQUIRE(fa == fb);
    CHECK(cptest::text(base + "/a/hull.xdmf") == cptest::text(base + "/b/hull.xdmf"));
    fs::remove_all(base);
  }
}

TEST_CASE("a hull checkpoint of another hull mesh or dt is refused with a clear message", "[hull][checkpoint]") {
  namespace fs = std::filesystem;
  const std::string base = cptest::freshDir("hull-refuse");
  const std::string cp = base + "/hull.ckpt";
  Hull a;
  startHull(a, "speed_knots: 3\n", 0.01);
  a.saveCheckpoint(cp);
  {
    Hull b;
    startHull(b, "speed_knots: 3\nbow: {divisions: [12, 6]}\n", 0.01);
    REQUIRE_THROWS_WITH(b.restoreCheckpoint(cp), Catch::Contains("was written for a hull of") &&
                                                     Catch::Contains("restart with the scene"));
  }
  {
    Hull b;
    startHull(b, "speed_knots: 3\n", 0.02);
    REQUIRE_THROWS_WITH(b.restoreCheckpoint(cp), Catch::Contains("was written with dt ="));
  }
  {
    // The old text format (and any other file) is refused, not misread.
    std::FILE* f = std::fopen((base + "/old.ckpt").c_str(), "w");
    std::fputs("floe-hull-checkpoint 1\n0\n", f);
    std::fclose(f);
    Hull b;
    startHull(b, "speed_knots: 3\n", 0.01);
    REQUIRE_THROWS_WITH(b.restoreCheckpoint(base + "/old.ckpt"), Catch::Contains("not a readable HDF5 file"));
  }
  fs::remove_all(base);
}

TEST_CASE("hull field output: each output's geometry is the hull at that output's time", "[hull][output]") {
  // (The step used to take the mesh of the previous output: ParaView showed the hull one output
  // behind the ice.)
  const std::string base = cptest::freshDir("hull-xdmf-time");
  std::filesystem::create_directories(base);
  Hull h;
  HullDriver d;
  d.dir = base;
  d.steps = 12;  // outputs after steps 4, 8, 12
  startHull(h, "speed_m_per_s: 5\nstart_position: [-5, 0, 0]\n", d.dt);
  d.run(h, 0, d.steps);
  const std::string xdmf = cptest::text(base + "/hull.xdmf");
  const auto sets = cptest::datasets(base + "/hull_fields.h5");
  std::size_t at = 0;
  int outputs = 0;
  while ((at = xdmf.find("<Time Value=\"", at)) != std::string::npos) {
    at += 13;
    const double t = std::stod(xdmf.substr(at));
    const std::size_t g = xdmf.find("<Geometry", at);
    REQUIRE(g != std::string::npos);
    const std::size_t p0 = xdmf.find("hull_fields.h5:", g) + 15, p1 = xdmf.find('<', p0);
    std::string path = xdmf.substr(p0, p1 - p0);
    if (!path.empty() && path[0] == '/') path = path.substr(1);
    INFO("output at t = " << t << ": geometry " << path);
    REQUIRE(sets.count(path));
    const auto& bytes = sets.at(path);
    REQUIRE(bytes.size() == 3 * h.localMesh().vertexCount() * sizeof(double));
    double x0;
    std::memcpy(&x0, bytes.data(), sizeof x0);
    CHECK(x0 == Approx(h.localMesh().points[0] - 5.0 + 5.0 * t).margin(1e-12));
    ++outputs;
  }
  CHECK(outputs == 3);
}
