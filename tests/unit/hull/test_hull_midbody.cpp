// The parametric bow's optional parallel midbody and flat bottom (issue 12, 2(c)), the
// waterline geometry measured from a mesh (bow length, parallel midbody) and the vertex
// regions (stem, flanks, bottom, midbody).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <vector>

#include "helpers.hpp"
#include "hull_test_util.hpp"
#include "mesh.hpp"
#include "regions.hpp"

using namespace floe::hull;
using floe::hull::test::checkMirror;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Closed, consistently oriented, outward, no degenerate triangles, sphere topology.
void requireClosedOutward(const TriMesh& m) {
  MeshCheck c = checkMesh(m);
  INFO(c.describe());
  REQUIRE(c.ok());
  floe::hull::test::checkClosedSurface(m);
}

}  // namespace

TEST_CASE("bow without midbody: parallel_midbody_length_m = 0 is the mesh of before") {
  BowParams p;
  BowParams q = p;
  q.parallel_midbody_length_m = 0.0;
  TriMesh a = buildBow(p), b = buildBow(q);
  CHECK(a.points == b.points);
  CHECK(a.triangles == b.triangles);
  CHECK(a.triangleCount() == 290);  // docs/hull.md: [10, 6] gives 290 triangles, 147 vertices
  CHECK(a.vertexCount() == 147);
  CHECK(midbodyDivisionsLong(p) == 0);
}

TEST_CASE("bow with a parallel midbody: closed, outward, mirror-symmetric, volume + B D Lp") {
  for (auto div : {std::pair{10, 6}, std::pair{20, 12}, std::pair{3, 2}, std::pair{4, 1}})
    for (double Lp : {1.0, 17.3, 60.0}) {
      BowParams p;
      p.divisions_long = div.first;
      p.divisions_vert = div.second;
      INFO("divisions " << div.first << " x " << div.second << ", Lp " << Lp);
      const TriMesh bow = buildBow(p);
      p.parallel_midbody_length_m = Lp;
      const TriMesh m = buildBow(p);
      requireClosedOutward(m);
      // The prism aft of the bow: breadth B, depth D (keel to deck), length Lp.
      const double prism = p.breadth * p.depth * Lp;
      CHECK(signedVolume(m) - signedVolume(bow) == Approx(prism).epsilon(1e-12));
      // it ends at x = -l - Lp, the flat bottom at z = -T, full breadth
      double xmin = 1e300, zmin = 1e300, ymax = -1e300;
      for (std::size_t i = 0; i < m.vertexCount(); ++i)
        xmin = std::min(xmin, m.points[3 * i]), ymax = std::max(ymax, m.points[3 * i + 1]),
        zmin = std::min(zmin, m.points[3 * i + 2]);
      CHECK(xmin == Approx(-p.bow_length - Lp).epsilon(1e-14));
      CHECK(zmin == -p.draft);
      CHECK(ymax == 0.5 * p.breadth);
      // the bow's flanks and the midbody's two sides, 2 triangles per panel, all mirrored
      const int nm = midbodyDivisionsLong(p), nb = midbodyDivisionsAcross(p);
      CHECK(nb % 2 == 0);
      CHECK(checkMirror(m) == 4 * div.first * div.second + 4 * nm * div.second);
      // the bow itself is untouched: its vertices come first, unchanged
      REQUIRE(m.vertexCount() > bow.vertexCount());
      CHECK(std::vector<double>(m.points.begin(), m.points.begin() + long(bow.points.size())) == bow.points);
      // flat bottom: nm rings with nb - 1 interior points at z = -T
      std::size_t interior = 0;
      for (std::size_t i = 0; i < m.vertexCount(); ++i)
        if (m.points[3 * i + 2] == -p.draft && std::abs(m.points[3 * i + 1]) < 0.5 * p.breadth) ++interior;
      // the bow's keel vertices (|y| < B/2 before the aft column) are counted too
      CHECK(interior == std::size_t(nm * (nb - 1)) + std::size_t(2 * div.first - 1));
    }
  BowParams bad;
  bad.parallel_midbody_length_m = -1;
  CHECK_THROWS_WITH(buildBow(bad), Catch::Contains("parallel midbody"));
}

TEST_CASE("waterline geometry from the mesh: bow length and parallel midbody, bow and STL") {
  for (double Lp : {0.0, 40.0}) {
    BowParams p;
    p.divisions_long = 20;
    p.divisions_vert = 12;
    p.parallel_midbody_length_m = Lp;
    const TriMesh m = buildBow(p);
    const WaterlineGeometry g = waterlineGeometry(m, {1, 0, 0});
    INFO("Lp " << Lp);
    REQUIRE(g.ok);
    CHECK(g.breadth == Approx(p.breadth).epsilon(1e-14));
    CHECK(g.stem_s == Approx(0.0).margin(1e-12));  // the stem crosses z = 0 at the origin
    CHECK(g.bowLength() == Approx(p.bow_length).epsilon(1e-12));  // full breadth at x = -l (u = 1)
    CHECK(g.parallelLength() == Approx(Lp).margin(1e-9));
    // the same from an STL file of the hull, moved and turned: along its own heading
    const auto path = floe::test::tempDir("hull_midbody") + "/hull.stl";
    writeStlBinary(m, path);
    TriMesh s = readStl(path);
    transform(s, 1.0, {0, 0, 0}, {0, 0, 30});  // turned 30 deg about z: heading (cos 30, sin 30, 0)
    const WaterlineGeometry gs = waterlineGeometry(s, {std::cos(kPi / 6), std::sin(kPi / 6), 0});
    REQUIRE(gs.ok);
    CHECK(gs.bowLength() == Approx(p.bow_length).epsilon(1e-6));  // float STL coordinates
    CHECK(gs.parallelLength() == Approx(Lp).margin(1e-4));
    CHECK(gs.breadth == Approx(p.breadth).epsilon(1e-6));
    std::filesystem::remove(path);
  }
  // a mesh entirely above z = 0 has no waterline
  TriMesh up = buildBow(BowParams{});
  transform(up, 1.0, {0, 0, -100}, {0, 0, 0});
  CHECK_FALSE(waterlineGeometry(up, {1, 0, 0}).ok);
}

TEST_CASE("vertex regions: stem within h of the stem line, flanks, flat bottom, midbody") {
  const double h = 1.0;
  for (double Lp : {0.0, 30.0}) {
    BowParams p;
    p.divisions_long = 20;
    p.divisions_vert = 12;
    p.parallel_midbody_length_m = Lp;
    const TriMesh m = buildBow(p);
    const auto reg = hullRegions(m, {1, 0, 0}, h);
    REQUIRE(reg.size() == m.vertexCount());
    // The stem line of the bow: x = z / tan(phi), y = 0, from the keel to the deck.
    const double t = std::tan(p.stem_angle_deg * kPi / 180), z0 = -p.draft, z1 = p.depth - p.draft;
    const floe::Vec3 a(z0 / t, 0, z0), b(z1 / t, 0, z1);
    std::map<Region, int> count;
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
      const floe::Vec3 q = floe::vec3At(m.points, static_cast<std::int64_t>(i));
      const double d = distanceToPolyline(q, {a, b});  // the exact line, not the sampled one
      ++count[reg[i]];
      INFO("vertex " << i << " at " << q[0] << ", " << q[1] << ", " << q[2] << ": distance " << d);
      if (reg[i] == Region::Stem) CHECK(d <= h + 1e-9);
      else CHECK(d > h - 1e-9);
      if (reg[i] == Region::Bottom) {
        CHECK(q[2] == -p.draft);
        CHECK(q[0] < -p.bow_length);
        CHECK(std::abs(q[1]) < 0.5 * p.breadth);
      }
      if (reg[i] == Region::Midbody) CHECK(q[0] < -p.bow_length);
      if (reg[i] == Region::Flanks) CHECK(q[0] >= -p.bow_length);
    }
    INFO("Lp " << Lp);
    CHECK(count[Region::Stem] >= 13);  // at least the stem column (13 levels)
    CHECK(count[Region::Flanks] > 0);
    if (Lp == 0) {
      CHECK(count[Region::Bottom] == 0);  // the bow's keel has no vertex off its edges
      CHECK(count[Region::Midbody] == 0);
    } else {
      CHECK(count[Region::Bottom] == midbodyDivisionsLong(p) * (midbodyDivisionsAcross(p) - 1));
      // the sides (2 x 13 levels per ring, rings 1..nm)
      CHECK(count[Region::Midbody] == 2 * 13 * midbodyDivisionsLong(p));
    }
  }
}
