// floe::Vec3 (interfaces/floe/vec3.hpp): the hull mesh, its regions, the hull forces, the FEM face
// areas and the mappings moved from hand-written 3-vector helpers to Eigen with their results
// bitwise unchanged. That rests on Eigen evaluating dot, squaredNorm, norm and cross in the
// order of the formulas written out here, under this build's -ffp-contract=off.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "floe/vec3.hpp"

using floe::Vec3;

TEST_CASE("Vec3: dot, norm and cross in the textbook order, bit for bit") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  std::size_t differ = 0;
  for (int i = 0; i < 100000; ++i) {
    const double a[3] = {u(rng), u(rng), u(rng)}, b[3] = {u(rng), u(rng), u(rng)};
    const Vec3 A = floe::vec3At(a), B = floe::vec3At(b);
    const double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    const double norm = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double cross[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    const Vec3 C = A.cross(B);
    differ += A.dot(B) != dot;
    differ += A.squaredNorm() != a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
    differ += A.norm() != norm;
    differ += C[0] != cross[0] || C[1] != cross[1] || C[2] != cross[2];
  }
  CHECK(differ == 0);
}

TEST_CASE("Vec3: views of flat coordinate arrays") {
  std::vector<double> xyz = {0, 1, 2, 3, 4, 5};
  CHECK(floe::vec3At(xyz, 1) == Vec3(3, 4, 5));
  double p[3] = {0, 0, 0};
  floe::vec3At(p) = Vec3(7, 8, 9);
  CHECK(p[1] == 8);
  CHECK(floe::toArray(floe::toVec3({1, 2, 3})) == std::array<double, 3>{1, 2, 3});
}
