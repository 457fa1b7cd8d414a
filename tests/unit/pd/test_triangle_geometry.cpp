// The point-triangle geometry of the hull contact (modules/pd/src/triangle_geometry.hpp, eq.
// 22-27 and the edge/vertex extension) against geometry written out here: a right triangle in
// the plane z = 0, where the closest point of each region (face, beyond each edge, beyond each
// vertex) is known by hand, a point on an edge, degenerate triangles, and a skewed triangle in
// space against a brute-force search over a fine barycentric grid.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "triangle_geometry.hpp"

using floe::pd::TriangleClosest;
using floe::pd::TriangleFeature;

namespace {

constexpr double kTol = 1e-14;

// A = origin, B = e_x, C = e_y: counter-clockwise seen from +z, unit normal e_z.
const double kA[3] = {0, 0, 0}, kB[3] = {1, 0, 0}, kC[3] = {0, 1, 0}, kN[3] = {0, 0, 1};

TriangleClosest closest(const std::array<double, 3>& p) {
  return floe::pd::closestPointOnTriangle(p.data(), kA, kB, kC, kN);
}

void checkClosest(const TriangleClosest& h, TriangleFeature feature, int index, const double (&x)[3],
                  const double (&w)[3], double dist2) {
  CHECK(h.feature == feature);
  CHECK(h.index == index);
  for (int d = 0; d < 3; ++d) {
    CHECK(h.x[d] == Approx(x[d]).margin(kTol));
    CHECK(h.w[d] == Approx(w[d]).margin(kTol));
  }
  CHECK(h.dist2 == Approx(dist2).margin(kTol));
}

}  // namespace

TEST_CASE("triangle unit normal: right-handed, sign flips with the order, degenerate refused", "[pd][contact]") {
  double n[3] = {7, 7, 7};
  REQUIRE(floe::pd::triangleUnitNormal(kA, kB, kC, n));
  CHECK(n[0] == 0.0);
  CHECK(n[1] == 0.0);
  CHECK(n[2] == 1.0);
  REQUIRE(floe::pd::triangleUnitNormal(kA, kC, kB, n));
  CHECK(n[2] == -1.0);
  // Scaled triangle in the plane x + y + z = 3: normal (1, 1, 1) / sqrt 3.
  const double A[3] = {3, 0, 0}, B[3] = {0, 3, 0}, C[3] = {0, 0, 3};
  REQUIRE(floe::pd::triangleUnitNormal(A, B, C, n));
  for (int d = 0; d < 3; ++d) CHECK(n[d] == Approx(1 / std::sqrt(3.0)).epsilon(1e-15));
  const double P0[3] = {0, 0, 0}, P1[3] = {1, 1, 1}, P2[3] = {2, 2, 2};
  double m[3] = {7, 7, 7};
  CHECK_FALSE(floe::pd::triangleUnitNormal(P0, P1, P2, m));
  CHECK_FALSE(floe::pd::triangleUnitNormal(P1, P1, P1, m));
  CHECK(m[0] == 7.0);  // untouched
}

TEST_CASE("signed plane distance: positive on the side of the normal (eq. 22-23)", "[pd][contact]") {
  const double above[3] = {0.2, 0.3, 0.5}, below[3] = {5.0, -2.0, -0.4};
  CHECK(floe::pd::signedPlaneDistance(above, kA, kN) == Approx(0.5).margin(kTol));
  CHECK(floe::pd::signedPlaneDistance(below, kA, kN) == Approx(-0.4).margin(kTol));
  // Plane x + y + z = 3 through (3, 0, 0): the origin is sqrt 3 below it.
  const double A[3] = {3, 0, 0}, n[3] = {1 / std::sqrt(3.0), 1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
  const double O[3] = {0, 0, 0};
  CHECK(floe::pd::signedPlaneDistance(O, A, n) == Approx(-std::sqrt(3.0)).epsilon(1e-14));
}

TEST_CASE("projection onto the triangle: barycentric weights and the inside test (eq. 24-27)", "[pd][contact]") {
  // Q = (x, y, 0) has weights (1 - x - y, x, y) of A, B, C; inside iff all are >= 0.
  struct Case {
    double p[3];
    bool inside;
  };
  const Case cases[] = {{{0.2, 0.3, 0.5}, true},   {{0.2, 0.3, -0.4}, true}, {{0.4, -0.5, 0.3}, false},
                        {{0.8, 0.6, 0.2}, false},  {{-0.3, 0.7, 0.1}, false}, {{0.5, 0.0, 0.3}, true},
                        {{0.0, 0.0, 0.1}, true},   {{1.5, -0.2, 0.0}, false}};
  for (const Case& c : cases) {
    const double s = floe::pd::signedPlaneDistance(c.p, kA, kN);
    double Q[3], w[3];
    bool inside = !c.inside;
    REQUIRE(floe::pd::projectOntoTriangle(c.p, kA, kB, kC, kN, s, Q, w, inside));
    CHECK(inside == c.inside);
    CHECK(Q[0] == Approx(c.p[0]).margin(kTol));
    CHECK(Q[1] == Approx(c.p[1]).margin(kTol));
    CHECK(Q[2] == Approx(0.0).margin(kTol));
    CHECK(w[0] == Approx(1 - c.p[0] - c.p[1]).margin(kTol));
    CHECK(w[1] == Approx(c.p[0]).margin(kTol));
    CHECK(w[2] == Approx(c.p[1]).margin(kTol));
  }
  // Degenerate (collinear, a point): refused.
  const double P0[3] = {0, 0, 0}, P1[3] = {1, 0, 0}, P2[3] = {2, 0, 0}, p[3] = {0.5, 0.5, 0.5};
  double Q[3], w[3] = {7, 7, 7};
  bool inside = true;
  CHECK_FALSE(floe::pd::projectOntoTriangle(p, P0, P1, P2, kN, 0.5, Q, w, inside));
  CHECK_FALSE(floe::pd::projectOntoTriangle(p, P1, P1, P1, kN, 0.5, Q, w, inside));
  CHECK(w[0] == 7.0);
}

TEST_CASE("closest point of the triangle: face, each edge, each vertex", "[pd][contact]") {
  using F = TriangleFeature;
  SECTION("above and below the face: the projection") {
    checkClosest(closest({0.2, 0.3, 0.5}), F::face, -1,
                 {0.2, 0.3, 0}, {0.5, 0.2, 0.3}, 0.25);
    checkClosest(closest({0.1, 0.1, -0.4}), F::face, -1,
                 {0.1, 0.1, 0}, {0.8, 0.1, 0.1}, 0.16);
  }
  SECTION("beyond edge AB (0): X = (x, 0, 0)") {
    checkClosest(closest({0.4, -0.5, 0.3}), F::edge, 0,
                 {0.4, 0, 0}, {0.6, 0.4, 0}, 0.25 + 0.09);
  }
  SECTION("beyond edge BC (1): X = B + t (C - B), t = (P - B).(C - B) / 2") {
    // t = (0.2 + 0.6) / 2 = 0.4: X = (0.6, 0.4, 0), |P - X|^2 = 0.04 + 0.04 + 0.04.
    checkClosest(closest({0.8, 0.6, 0.2}), F::edge, 1,
                 {0.6, 0.4, 0}, {0, 0.6, 0.4}, 0.12);
  }
  SECTION("beyond edge CA (2): X = (0, y, 0)") {
    checkClosest(closest({-0.3, 0.7, 0.1}), F::edge, 2,
                 {0, 0.7, 0}, {0.3, 0, 0.7}, 0.09 + 0.01);
  }
  SECTION("beyond each vertex: the vertex") {
    checkClosest(closest({-0.3, -0.2, 0.1}), F::vertex, 0,
                 {0, 0, 0}, {1, 0, 0}, 0.09 + 0.04 + 0.01);
    checkClosest(closest({1.5, -0.2, 0.0}), F::vertex, 1,
                 {1, 0, 0}, {0, 1, 0}, 0.25 + 0.04);
    checkClosest(closest({-0.1, 1.4, 0.2}), F::vertex, 2,
                 {0, 1, 0}, {0, 0, 1}, 0.01 + 0.16 + 0.04);
  }
  SECTION("on an edge: the closed face holds it (eq. 27 with a zero weight)") {
    checkClosest(closest({0.5, 0.0, 0.0}), F::face, -1,
                 {0.5, 0, 0}, {0.5, 0.5, 0}, 0);
    checkClosest(closest({0.5, 0.5, 0.3}), F::face, -1,
                 {0.5, 0.5, 0}, {0, 0.5, 0.5}, 0.09);
  }
  SECTION("the boundary alone: a point on edge AB and one inside (nearest edge AB, 0.1 away)") {
    TriangleClosest h;
    const double on_ab[3] = {0.5, 0.0, 0.0};
    floe::pd::closestPointOnTriangleBoundary(on_ab, kA, kB, kC, h);
    checkClosest(h, F::edge, 0, {0.5, 0, 0}, {0.5, 0.5, 0}, 0);
    TriangleClosest g;
    const double in[3] = {0.3, 0.1, 0.0};
    floe::pd::closestPointOnTriangleBoundary(in, kA, kB, kC, g);
    checkClosest(g, F::edge, 0, {0.3, 0, 0}, {0.7, 0.3, 0}, 0.01);
  }
  SECTION("degenerate triangle: no face, no closest point") {
    const double P0[3] = {0, 0, 0}, P1[3] = {1, 0, 0}, P2[3] = {2, 0, 0};
    const double p[3] = {0.5, 0.5, 0.5};
    const TriangleClosest h = floe::pd::closestPointOnTriangle(p, P0, P1, P2, kN);
    CHECK(h.feature == F::none);
    CHECK(h.index == -1);
    // Its boundary is still a segment: the closest point of [P0, P2] to (0.5, 0.5, 0.5).
    TriangleClosest g;
    floe::pd::closestPointOnTriangleBoundary(p, P0, P1, P2, g);
    CHECK(g.dist2 == Approx(0.5).margin(kTol));
    CHECK(g.x[0] == Approx(0.5).margin(kTol));
  }
}

TEST_CASE("closest point of a skewed triangle in space against a brute-force barycentric search", "[pd][contact]") {
  const double A[3] = {0.3, -0.2, 1.1}, B[3] = {2.1, 0.4, 0.7}, C[3] = {0.9, 1.8, 1.9};
  double n[3] = {0, 0, 0};
  REQUIRE(floe::pd::triangleUnitNormal(A, B, C, n));
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> U(-1.5, 3.5);
  const int N = 400;  // grid step 1/400 of each edge
  int faces = 0, edges = 0, vertices = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double p[3] = {U(rng), U(rng), U(rng)};
    const TriangleClosest h = floe::pd::closestPointOnTriangle(p, A, B, C, n);
    REQUIRE(h.feature != TriangleFeature::none);
    // The point is the weighted sum of the vertices, weights >= 0 summing to 1.
    CHECK(h.w[0] + h.w[1] + h.w[2] == Approx(1.0).margin(1e-13));
    for (int d = 0; d < 3; ++d) {
      CHECK(h.w[d] >= -1e-13);
      CHECK(h.x[d] == Approx(h.w[0] * A[d] + h.w[1] * B[d] + h.w[2] * C[d]).margin(1e-12));
    }
    double dist2 = 0;
    for (int d = 0; d < 3; ++d) dist2 += (p[d] - h.x[d]) * (p[d] - h.x[d]);
    CHECK(h.dist2 == Approx(dist2).margin(1e-12));
    // Brute force: no grid point is closer, and the nearest is within the grid's resolution.
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= N; ++i)
      for (int j = 0; i + j <= N; ++j) {
        const double wb = static_cast<double>(i) / N, wc = static_cast<double>(j) / N, wa = 1 - wb - wc;
        double q2 = 0;
        for (int d = 0; d < 3; ++d) {
          const double x = wa * A[d] + wb * B[d] + wc * C[d];
          q2 += (p[d] - x) * (p[d] - x);
        }
        best = std::min(best, q2);
      }
    CHECK(h.dist2 <= best + 1e-12);
    CHECK(std::sqrt(best) - std::sqrt(h.dist2) < 0.01);
    switch (h.feature) {
      case TriangleFeature::face: ++faces; break;
      case TriangleFeature::edge: ++edges; break;
      case TriangleFeature::vertex: ++vertices; break;
      default: break;
    }
  }
  // The sample reaches every kind of region.
  CHECK(faces > 0);
  CHECK(edges > 0);
  CHECK(vertices > 0);
}
