// The full-engagement (steady) window, the resistance by hull region and their summary.json
// form (issue 12, item 1): window start = first contact + the mesh's bow length / speed, to the
// end of the run; null when the run ends before it opens; region shares that add up to the
// total; restart gives the same values.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "floe/json.hpp"
#include "helpers.hpp"
#include "floe/params.hpp"
#include "hull.hpp"
#include "hull_test_util.hpp"

using namespace floe;
using namespace floe::hull;

namespace {
using floe::hull::test::configure;

// Contact forces of step n on vertex i: from step 5 on, none at step 40; a per-vertex pattern
// with x, y and z parts. The hand-computed resistance of each step is kept (heading +x: -sum f_x).
struct Drive {
  double dt = 0.01;
  std::vector<double> resistance;  // per step, 0 without contact
  std::vector<double> force(const Hull& h, std::uint64_t n) const {
    const std::size_t nv = h.localMesh().vertexCount();
    std::vector<double> f(3 * nv, 0.0);
    if (n < 5 || n == 40) return f;
    for (std::size_t i = 0; i < nv; ++i) {
      f[3 * i] = -10.0 * (1.0 + std::sin(0.7 * double(n) + 0.3 * double(i)) * std::sin(0.7 * double(n) + 0.3 * double(i)));
      f[3 * i + 1] = 3.0 * std::cos(0.2 * double(n * i));
      f[3 * i + 2] = 5.0 * std::sin(0.1 * double(n) + double(i));
    }
    return f;
  }
  void run(Hull& h, std::uint64_t from, std::uint64_t to) {
    for (std::uint64_t n = from; n < to; ++n) {
      std::vector<double> f = force(h, n);
      double fx = 0;
      for (std::size_t i = 0; i < f.size() / 3; ++i) fx += f[3 * i];
      if (resistance.size() <= n) resistance.resize(n + 1, 0.0);
      resistance[n] = -fx;
      h.readData("surface", "force", f);
      StepInfo s;
      s.step = n;
      s.time = double(n) * dt;
      s.dt = dt;
      h.advance(s);
    }
  }
};

double mean(const std::vector<double>& v, std::size_t from) {
  double s = 0;
  for (std::size_t i = from; i < v.size(); ++i) s += v[i];
  return s / double(v.size() - from);
}
double stddev(const std::vector<double>& v, std::size_t from) {
  const double m = mean(v, from);
  double s = 0;
  for (std::size_t i = from; i < v.size(); ++i) s += (v[i] - m) * (v[i] - m);
  return std::sqrt(s / double(v.size() - from));
}
}  // namespace

TEST_CASE("steady window: from first contact + bow length / speed to the end of the run") {
  Hull h;
  // 100 m/s: the default bow's 29.6 m take 0.296 s; the first contact is at step 5 (0.05 s)
  configure(h, "speed_m_per_s: 100\nice: {thickness: 1.0}\n");
  h.setup();
  h.initialize(0.01);
  REQUIRE(h.waterline().ok);
  CHECK(h.waterline().bowLength() == Approx(29.6).epsilon(1e-12));
  Drive d;
  d.run(h, 0, 60);
  CHECK(h.steadyWindowStart() == Approx(0.05 + 29.6 / 100).epsilon(1e-12));
  auto r = h.finalize();
  // steps with t_n = n dt >= 0.346 s: n = 35..59 (step 40 without contact counts as 0)
  REQUIRE(r.count("steady_window_s[0]") == 1);
  CHECK(r.count("steady_window_s") == 0);
  CHECK(r.at("steady_window_s[0]") == Approx(0.35));
  CHECK(r.at("steady_window_s[1]") == Approx(0.60));
  CHECK(d.resistance[40] == 0.0);
  CHECK(r.at("steady_ice_resistance_N") == Approx(mean(d.resistance, 35)).epsilon(1e-12));
  CHECK(r.at("steady_ice_resistance_std_N") == Approx(stddev(d.resistance, 35)).epsilon(1e-9));
  CHECK(r.at("time_averaged_ice_resistance_N") == Approx(mean(d.resistance, 5)).epsilon(1e-12));
  CHECK(r.at("hull_bow_length_m") == Approx(29.6).epsilon(1e-12));
  CHECK(r.at("hull_parallel_midbody_length_m") == Approx(0.0).margin(1e-9));

  // Regions: the shares over the same window add up to the steady resistance, and each is the
  // hand sum over the vertices of its label.
  REQUIRE(r.count("resistance_by_region_N/stem") == 1);
  REQUIRE(r.count("resistance_by_region_N/flanks") == 1);
  CHECK(r.count("resistance_by_region_N/bottom") == 0);  // the bow alone has none
  CHECK(r.count("resistance_by_region_N/midbody") == 0);
  CHECK(r.at("resistance_by_region_window_s[0]") == r.at("steady_window_s[0]"));
  CHECK(r.at("resistance_by_region_window_s[1]") == r.at("steady_window_s[1]"));
  const double sum = r.at("resistance_by_region_N/stem") + r.at("resistance_by_region_N/flanks");
  CHECK(sum == Approx(r.at("steady_ice_resistance_N")).epsilon(1e-12));
  double stem = 0;
  for (std::uint64_t n = 35; n < 60; ++n) {
    auto f = d.force(h, n);
    for (std::size_t i = 0; i < h.regions().size(); ++i)
      if (h.regions()[i] == Region::Stem) stem -= f[3 * i];
  }
  CHECK(r.at("resistance_by_region_N/stem") == Approx(stem / 25.0).epsilon(1e-12));
  CHECK(r.at("resistance_by_region_N/stem") > 0);
}

TEST_CASE("steady window: a run that ends before it opens gives null keys, regions over the contact period") {
  Hull h;
  configure(h, "speed_m_per_s: 100\nice: {thickness: 1.0}\n");
  h.setup();
  h.initialize(0.01);
  Drive d;
  d.run(h, 0, 20);  // ends at 0.2 s < 0.346 s
  auto r = h.finalize();
  CHECK(std::isnan(r.at("steady_ice_resistance_N")));
  CHECK(std::isnan(r.at("steady_ice_resistance_std_N")));
  CHECK(std::isnan(r.at("steady_window_s")));
  CHECK(r.count("steady_window_s[0]") == 0);
  // regions over the whole contact period (first contact to the end), which the window key says
  CHECK(r.at("resistance_by_region_window_s[0]") == Approx(0.05));
  CHECK(r.at("resistance_by_region_window_s[1]") == Approx(0.20));
  CHECK(r.at("resistance_by_region_N/stem") + r.at("resistance_by_region_N/flanks") ==
        Approx(r.at("time_averaged_ice_resistance_N")).epsilon(1e-12));
  // summary.json: null for the three steady keys; arrays and objects for the others
  json::Value members = json::results(r);
  CHECK(members.at("steady_ice_resistance_N").is_null());
  CHECK(members.at("steady_ice_resistance_std_N").is_null());
  CHECK(members.at("steady_window_s").is_null());
  // and as text, read back by an independent parser
  YAML::Node y = YAML::Load(json::text(members));
  CHECK(y["steady_window_s"].IsNull());
  REQUIRE(y["resistance_by_region_window_s"].IsSequence());
  CHECK(y["resistance_by_region_window_s"].size() == 2);
  CHECK(y["resistance_by_region_window_s"][0].as<double>() == r.at("resistance_by_region_window_s[0]"));
  REQUIRE(y["resistance_by_region_N"].IsMap());
  CHECK(y["resistance_by_region_N"].size() == 2);
  CHECK(y["resistance_by_region_N"]["stem"].as<double>() == r.at("resistance_by_region_N/stem"));

  // zero speed: the bow never sails past the first contact
  Hull z;
  configure(z, "speed_m_per_s: 0\nice: {thickness: 1.0}\n");
  z.setup();
  z.initialize(0.01);
  Drive dz;
  dz.run(z, 0, 60);
  CHECK(std::isnan(z.finalize().at("steady_ice_resistance_N")));
  // no contact at all: region keys null
  Hull n;
  configure(n, "speed_m_per_s: 100\nice: {thickness: 1.0}\n");
  n.setup();
  n.initialize(0.01);
  auto rn = n.finalize();
  CHECK(std::isnan(rn.at("resistance_by_region_N")));
  CHECK(std::isnan(rn.at("resistance_by_region_window_s")));
  // no `ice:` block and no stem_region_m: no region keys; with stem_region_m: regions
  Hull q;
  configure(q, "speed_m_per_s: 100\n");
  q.setup();
  CHECK(q.regions().empty());
  CHECK(q.finalize().count("resistance_by_region_N") == 0);
  Hull s;
  configure(s, "speed_m_per_s: 100\nstem_region_m: 2.5\n");
  s.setup();
  CHECK(s.regions().size() == s.localMesh().vertexCount());
}

TEST_CASE("json::results: arrays from a[i], objects from a/b, numbers as before") {
  std::map<std::string, double> r{{"x", 1.5}, {"w[1]", 2}, {"w[0]", -1}, {"o/b", 3}, {"o/a", std::nan("")}, {"z", 0.1},
                                  {"g[2]", 4}};
  json::Value m = json::results(r);
  // the order of the names (a std::map's), each group at its first name's place
  CHECK(json::text(m, 0) == "{\"g\":[null,null,4],\"o\":{\"a\":null,\"b\":3},\"w\":[-1,2],\"x\":1.5,\"z\":0.1}");
  CHECK(json::text(json::real(-0.0), 0) == "-0.0");
  CHECK(json::text(json::real(1e300), 0) == "1e+300");
  CHECK(json::Value::parse(json::text(m)).at("z").get<double>() == 0.1);  // shortest form, round trip
  CHECK_THROWS_WITH(json::results({{"a", 1}, {"a[0]", 2}}), Catch::Contains("'a'"));
  CHECK_THROWS_WITH(json::results({{"a/b", 1}, {"a[0]", 2}}), Catch::Contains("'a'"));
}

TEST_CASE("resistance by region with a parallel midbody: bottom and midbody shares add up", "[hull]") {
  Hull h;
  configure(h, "speed_m_per_s: 100\nbow: {parallel_midbody_length_m: 20}\nice: {thickness: 1.0}\n");
  h.setup();
  h.initialize(0.01);
  CHECK(h.waterline().parallelLength() == Approx(20).margin(1e-9));
  Drive d;
  d.run(h, 0, 60);
  auto r = h.finalize();
  double total = 0;
  for (const char* k : kRegionNames) {
    INFO(k);
    REQUIRE(r.count(std::string("resistance_by_region_N/") + k) == 1);
    total += r.at(std::string("resistance_by_region_N/") + k);
  }
  CHECK(r.at("resistance_by_region_N/bottom") != 0.0);
  CHECK(r.at("resistance_by_region_N/midbody") != 0.0);
  CHECK(total == Approx(r.at("steady_ice_resistance_N")).epsilon(1e-12));
  CHECK(r.at("hull_parallel_midbody_length_m") == Approx(20).margin(1e-9));
  CHECK(r.at("hull_volume_m3") > 20 * 22.6 * 13.5);
}

TEST_CASE("steady window and regions restart bitwise from a checkpoint", "[hull][checkpoint]") {
  namespace fs = std::filesystem;
  const std::string yaml = "speed_m_per_s: 100\nbow: {parallel_midbody_length_m: 10}\nice: {thickness: 1.0}\n";
  Hull ref;
  configure(ref, yaml);
  ref.setup();
  ref.initialize(0.01);
  Drive dref;
  dref.run(ref, 0, 60);
  const auto want = ref.finalize();
  for (std::uint64_t k : {std::uint64_t(3), std::uint64_t(20), std::uint64_t(37), std::uint64_t(59)}) {
    const fs::path dir = floe::test::tempDir("hull_steady_restart_" + std::to_string(k));
    const std::string cp = (dir / "hull.ckpt").string();
    Hull a;
    configure(a, yaml);
    a.setup();
    a.initialize(0.01);
    Drive da;
    da.run(a, 0, k);
    a.saveCheckpoint(cp);
    Hull b;
    configure(b, yaml);
    b.setup();
    b.initialize(0.01);
    b.restoreCheckpoint(cp);
    Drive db;
    db.run(b, k, 60);
    const auto got = b.finalize();
    INFO("checkpoint after step " << k - 1);
    REQUIRE(got.size() == want.size());
    for (const auto& [key, v] : want) {
      INFO(key);
      REQUIRE(got.count(key) == 1);
      CHECK(std::memcmp(&v, &got.at(key), sizeof v) == 0);
    }
    fs::remove_all(dir);
  }
  CHECK(want.count("steady_window_s[0]") == 1);
}

TEST_CASE("floe run: summary.json has null steady keys when the window never opens") {
  namespace fs = std::filesystem;
  const fs::path out = floe::test::tempDir("hull_steady_scene");
  const std::string cmd = std::string(FLOE_BIN_DIR) + "/floe run " + FLOE_SOURCE_DIR + "/configs/hull_only.yaml --out " +
                          out.string() + " > /dev/null 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  YAML::Node s = YAML::LoadFile((out / "summary.json").string());
  REQUIRE(s["steady_window_s"]);
  CHECK(s["steady_window_s"].IsNull());
  CHECK(s["steady_ice_resistance_N"].IsNull());
  CHECK(s["steady_ice_resistance_std_N"].IsNull());
  CHECK(s["hull_bow_length_m"].as<double>() == Approx(29.6).epsilon(1e-12));
  CHECK(s["time_averaged_ice_resistance_N"].as<double>() == 0.0);  // an existing key, unchanged
  fs::remove_all(out);
}
