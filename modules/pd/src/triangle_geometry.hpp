// Point-triangle geometry of the hull contact (paper eq. 22-27, docs/ship.md): pure functions,
// no state, inline so that the contact loop (contact.cpp) keeps them in its body. The order of
// the floating-point operations is the contact loop's (its results are bitwise those of before
// the split).
// Scalar, not floe::Vec3 (Eigen), unlike the geometry outside the PD kernel library: this code is
// compiled with FMA contraction (floe_pd_core), under which Eigen's dot product (a packet product
// of x and y, then z) rounds differently from these contracted formulas. Measured with Eigen here:
// ship_ice_small's contact forces differed from the first contact step on (2.6e-16 relative, 5e-13
// after 0.3 s of contact), and with them every later step of every contact scene.
//
// A triangle is A, B, C (counter-clockwise seen from the side n points to); n its unit normal.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace floe::pd {

// Where on the triangle the closest point lies.
enum class TriangleFeature {
  none,    // degenerate triangle (zero area): no face projection
  face,    // the projection Q of the point is inside the triangle (eq. 27 holds)
  edge,    // inside edge `index`, from vertex index to vertex (index + 1) % 3
  vertex,  // vertex `index` (0: A, 1: B, 2: C)
};

struct TriangleClosest {
  TriangleFeature feature = TriangleFeature::none;
  int index = -1;                    // edge or vertex index; -1 on the face / none
  double x[3] = {0, 0, 0};           // the closest point
  double w[3] = {0, 0, 0};           // its barycentric weights of A, B, C (sum 1)
  double dist2 = 0;                  // |P - X|^2 (edge / vertex only)
};

// Unit normal (B - A) x (C - A) / |...|; false (n untouched) for a degenerate triangle.
inline bool triangleUnitNormal(const double* A, const double* B, const double* C, double* n) {
  const double e1[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]};
  const double e2[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
  const double nx = e1[1] * e2[2] - e1[2] * e2[1], ny = e1[2] * e2[0] - e1[0] * e2[2], nz = e1[0] * e2[1] - e1[1] * e2[0];
  const double nn = std::sqrt(nx * nx + ny * ny + nz * nz);
  if (!(nn > 0)) return false;
  n[0] = nx / nn;
  n[1] = ny / nn;
  n[2] = nz / nn;
  return true;
}

// Eq. 22-23: signed distance of P from the triangle's plane, positive on the side of n.
inline double signedPlaneDistance(const double* P, const double* A, const double* n) {
  return (P[0] - A[0]) * n[0] + (P[1] - A[1]) * n[1] + (P[2] - A[2]) * n[2];
}

// Eq. 24-27: the projection Q = P - s n and its barycentric weights w (of A, B, C). Returns false
// for a degenerate triangle (w untouched); else w, Q and whether Q is inside (eq. 27).
inline bool projectOntoTriangle(const double* P, const double* A, const double* B, const double* C, const double* n,
                                double s, double* Q, double* w, bool& inside) {
  for (int d = 0; d < 3; ++d) Q[d] = P[d] - s * n[d];
  const double dv[3] = {Q[0] - A[0], Q[1] - A[1], Q[2] - A[2]};
  const double a[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
  const double b[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]};
  const double aa = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
  const double bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
  const double ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const double da = dv[0] * a[0] + dv[1] * a[1] + dv[2] * a[2];
  const double db = dv[0] * b[0] + dv[1] * b[1] + dv[2] * b[2];
  const double den = aa * bb - ab * ab;
  if (!(den > 0)) return false;
  const double uu = (bb * da - ab * db) / den;  // eq. 25 (weight of C)
  const double vv = (aa * db - ab * da) / den;  // eq. 26 (weight of B)
  w[0] = 1 - uu - vv;
  w[1] = vv;
  w[2] = uu;
  inside = !(uu < 0 || vv < 0 || uu + vv > 1);  // eq. 27
  return true;
}

// The closest point of the triangle's boundary (its three edges, vertices included) to P: the
// closest point of the triangle when P's projection is outside it. Of equally close edges the
// first (0: AB, 1: BC, 2: CA) wins. A zero-length edge counts as its first vertex.
inline void closestPointOnTriangleBoundary(const double* P, const double* A, const double* B, const double* C,
                                           TriangleClosest& h) {
  const double* X[3] = {A, B, C};
  h.dist2 = std::numeric_limits<double>::infinity();
  for (int e = 0; e < 3; ++e) {
    const double* P0 = X[e];
    const double* P1 = X[(e + 1) % 3];
    const double ex[3] = {P1[0] - P0[0], P1[1] - P0[1], P1[2] - P0[2]};
    const double ee = ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2];
    double tt = ee > 0 ? ((P[0] - P0[0]) * ex[0] + (P[1] - P0[1]) * ex[1] + (P[2] - P0[2]) * ex[2]) / ee : 0.0;
    tt = std::clamp(tt, 0.0, 1.0);
    const double cx[3] = {P0[0] + tt * ex[0], P0[1] + tt * ex[1], P0[2] + tt * ex[2]};
    const double q2 = (P[0] - cx[0]) * (P[0] - cx[0]) + (P[1] - cx[1]) * (P[1] - cx[1]) + (P[2] - cx[2]) * (P[2] - cx[2]);
    if (q2 >= h.dist2) continue;
    h.dist2 = q2;
    for (int d = 0; d < 3; ++d) h.x[d] = cx[d];
    h.w[0] = h.w[1] = h.w[2] = 0;
    h.w[e] = 1 - tt;
    h.w[(e + 1) % 3] = tt;
    if (tt <= 0) {
      h.feature = TriangleFeature::vertex;
      h.index = e;
    } else if (tt >= 1) {
      h.feature = TriangleFeature::vertex;
      h.index = (e + 1) % 3;
    } else {
      h.feature = TriangleFeature::edge;
      h.index = e;
    }
  }
}

// The closest point of the triangle (face, edges, vertices) to P, n the triangle's unit normal
// (triangleUnitNormal). Face: x = Q, dist2 = s^2. Degenerate triangle: feature none, x = w = 0.
inline TriangleClosest closestPointOnTriangle(const double* P, const double* A, const double* B, const double* C,
                                              const double* n) {
  TriangleClosest h;
  const double s = signedPlaneDistance(P, A, n);
  double Q[3], w[3];
  bool inside = false;
  if (!projectOntoTriangle(P, A, B, C, n, s, Q, w, inside)) return h;
  if (inside) {
    h.feature = TriangleFeature::face;
    for (int d = 0; d < 3; ++d) {
      h.x[d] = Q[d];
      h.w[d] = w[d];
    }
    h.dist2 = s * s;
    return h;
  }
  closestPointOnTriangleBoundary(P, A, B, C, h);
  return h;
}

}  // namespace floe::pd
