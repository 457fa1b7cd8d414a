// 3-vectors for the geometry of the hull mesh and its regions, the hull forces, the pre-cracks,
// the FEM face areas and the mappings (not the hull contact: triangle_geometry.hpp says why):
// Eigen's fixed-size vector, so that sums, cross and dot products, norms and normals are written
// once (Eigen) instead of in every file. Storage stays flat (x0 y0 z0 x1 ...): vec3At maps a point
// of such an array without a copy.
//
// Floating-point order: for a Vector3d Eigen evaluates a.dot(b) as (a0 b0 + a1 b1) + a2 b2 and
// a.cross(b) component by component as the textbook formula, which is the order the hand-written
// helpers it replaced used; under -ffp-contract=off (every target but the PD kernel library,
// CMakeLists.txt) the results are bitwise those of before.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <vector>

namespace floe {

using Vec3 = Eigen::Vector3d;

// The point i of a flat coordinate array (3 doubles per point).
inline Eigen::Map<const Vec3> vec3At(const std::vector<double>& xyz, std::int64_t i) {
  return Eigen::Map<const Vec3>(xyz.data() + 3 * i);
}
inline Eigen::Map<const Vec3> vec3At(const double* xyz) { return Eigen::Map<const Vec3>(xyz); }
inline Eigen::Map<Vec3> vec3At(double* xyz) { return Eigen::Map<Vec3>(xyz); }

inline Vec3 toVec3(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }
inline std::array<double, 3> toArray(const Vec3& v) { return {v[0], v[1], v[2]}; }

}  // namespace floe
