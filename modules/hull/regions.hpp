// Hull geometry that floe-hull derives from its own mesh (any mesh: the parametric bow or an
// STL hull), for the steady window and the resistance by region (docs/hull.md):
// - the design waterline's stem, the first and the last section at full breadth along the
//   heading (the bow length and the parallel midbody length of the mesh);
// - the stem line (the foremost hull point at each height) and per-vertex region labels:
//   stem, flanks, bottom, midbody.
// Local frame of the hull (the scene's axes): the design waterline is the plane z = 0.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "floe/vec3.hpp"
#include "mesh.hpp"

namespace floe::hull {

struct WaterlineGeometry {
  bool ok = false;             // the plane z = 0 cuts the hull
  double breadth = 0;          // the waterline's full breadth, across the heading [m]
  double stem_s = 0;           // the foremost waterline point, along the heading [m]
  double full_first_s = 0;     // the foremost waterline section at full breadth (both sides)
  double full_last_s = 0;      // the aftmost one
  // stem to the first section at full breadth (the bow length of the waterline) [m]
  double bowLength() const { return stem_s - full_first_s; }
  // the length over which the waterline stays at full breadth (the parallel midbody) [m]
  double parallelLength() const { return full_first_s - full_last_s; }
};

// "Full breadth": within kFullBreadthTolerance * breadth of the widest point on each side.
constexpr double kFullBreadthTolerance = 1e-3;

// The section of the mesh by the plane z = 0 (triangle edges that cross it, vertices on it),
// measured along the horizontal part of `heading` and across it.
WaterlineGeometry waterlineGeometry(const TriMesh& m, const std::array<double, 3>& heading);

// The stem line: at `levels` + 1 heights evenly from the lowest to the highest vertex, the
// foremost point (along the heading) of the mesh's horizontal section; ordered by height.
std::vector<Vec3> stemLine(const TriMesh& m, const std::array<double, 3>& heading, int levels = 64);

// Distance from p to the polyline.
double distanceToPolyline(const Vec3& p, const std::vector<Vec3>& line);

enum class Region : int { Stem = 0, Flanks = 1, Bottom = 2, Midbody = 3 };
constexpr int kRegionCount = 4;
inline const char* const kRegionNames[kRegionCount] = {"stem", "flanks", "bottom", "midbody"};

// A label per vertex, in this order of precedence:
// - stem: within `stem_distance` of the stem line;
// - bottom: every triangle at the vertex faces down (normal within 1 deg of -z), the aft-facing
//   closing face of a cut hull (normal within 1 deg of -heading) not counted;
// - midbody: aft of the waterline's first full-breadth section (by more than 1e-6 of the hull's
//   extent), when the mesh has a parallel midbody (WaterlineGeometry::parallelLength() > 0);
// - flanks: the rest (the bow's sides and keel edge above the flat bottom, the deck edge).
std::vector<Region> hullRegions(const TriMesh& m, const std::array<double, 3>& heading, double stem_distance);

}  // namespace floe::hull
