#include "regions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace floe::hull {

namespace {
Vec3 vtx(const TriMesh& m, std::int64_t i) { return vec3At(m.points, i); }

// The horizontal unit direction of the heading and the port direction across it (z x d).
bool horizontalFrame(const std::array<double, 3>& heading, Vec3& d, Vec3& e) {
  const double n = std::hypot(heading[0], heading[1]);
  if (!(n > 0)) return false;
  d = Vec3(heading[0] / n, heading[1] / n, 0.0);
  e = Vec3(-d[1], d[0], 0.0);
  return true;
}

// Points of the mesh's section by the horizontal plane z = level: every edge that crosses it
// (each edge is met twice, once per triangle: harmless) and every vertex on it.
template <class F>
void sectionPoints(const TriMesh& m, double level, F&& f) {
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    for (int e = 0; e < 3; ++e) {
      const Vec3 a = vtx(m, m.triangles[3 * t + e]), b = vtx(m, m.triangles[3 * t + (e + 1) % 3]);
      if (a[2] == level) f(a);
      if ((a[2] < level && b[2] > level) || (a[2] > level && b[2] < level)) {
        const double s = (level - a[2]) / (b[2] - a[2]);
        f(Vec3{a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), level});
      }
    }
}

double extent(const TriMesh& m) {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < m.vertexCount(); ++i)
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], m.points[3 * i + c]), hi[c] = std::max(hi[c], m.points[3 * i + c]);
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
}
}  // namespace

WaterlineGeometry waterlineGeometry(const TriMesh& m, const std::array<double, 3>& heading) {
  WaterlineGeometry g;
  Vec3 d, e;
  if (!horizontalFrame(heading, d, e)) return g;
  std::vector<std::array<double, 2>> sw;  // (along, across) of the waterline's points
  sectionPoints(m, 0.0, [&](const Vec3& p) { sw.push_back({p.dot(d), p.dot(e)}); });
  if (sw.empty()) return g;
  double wmax = -1e300, wmin = 1e300, smax = -1e300;
  for (auto& [s, w] : sw) wmax = std::max(wmax, w), wmin = std::min(wmin, w), smax = std::max(smax, s);
  g.breadth = wmax - wmin;
  if (!(g.breadth > 0)) return g;
  const double tol = kFullBreadthTolerance * g.breadth;
  // the extent along the heading of the full-breadth points on each side
  double port_hi = -1e300, port_lo = 1e300, stbd_hi = -1e300, stbd_lo = 1e300;
  for (auto& [s, w] : sw) {
    if (w >= wmax - tol) port_hi = std::max(port_hi, s), port_lo = std::min(port_lo, s);
    if (w <= wmin + tol) stbd_hi = std::max(stbd_hi, s), stbd_lo = std::min(stbd_lo, s);
  }
  g.ok = true;
  g.stem_s = smax;
  g.full_first_s = std::min(port_hi, stbd_hi);  // both sides at full breadth from here aft
  g.full_last_s = std::min(std::max(port_lo, stbd_lo), g.full_first_s);
  return g;
}

std::vector<Vec3> stemLine(const TriMesh& m, const std::array<double, 3>& heading, int levels) {
  std::vector<Vec3> line;
  Vec3 d, e;
  if (!horizontalFrame(heading, d, e) || m.vertexCount() == 0 || levels < 1) return line;
  double zlo = 1e300, zhi = -1e300;
  for (std::size_t i = 0; i < m.vertexCount(); ++i) zlo = std::min(zlo, m.points[3 * i + 2]), zhi = std::max(zhi, m.points[3 * i + 2]);
  for (int j = 0; j <= levels; ++j) {
    const double z = j == levels ? zhi : zlo + (zhi - zlo) * double(j) / levels;
    double best = -1e300;
    Vec3 fore = Vec3::Zero();
    sectionPoints(m, z, [&](const Vec3& p) {
      if (p.dot(d) > best) best = p.dot(d), fore = p;
    });
    if (best > -1e300) line.push_back(fore);
  }
  return line;
}

double distanceToPolyline(const Vec3& p, const std::vector<Vec3>& line) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < line.size(); ++i) {
    const Vec3& a = line[i];
    const Vec3& b = i + 1 < line.size() ? line[i + 1] : line[i];
    const Vec3 ab = b - a, ap = p - a;
    const double L2 = ab.squaredNorm();
    const double s = L2 > 0 ? std::clamp(ap.dot(ab) / L2, 0.0, 1.0) : 0.0;
    best = std::min(best, (ap - s * ab).norm());
  }
  return best;
}

std::vector<Region> hullRegions(const TriMesh& m, const std::array<double, 3>& heading, double stem_distance) {
  const std::size_t nv = m.vertexCount();
  std::vector<Region> r(nv, Region::Flanks);
  const auto line = stemLine(m, heading, 64);
  const WaterlineGeometry wl = waterlineGeometry(m, heading);
  const double len_tol = 1e-6 * extent(m);
  const bool has_midbody = wl.ok && wl.parallelLength() > len_tol;
  Vec3 d{1, 0, 0}, e{0, 1, 0};
  horizontalFrame(heading, d, e);
  const Vec3 aft = -toVec3(heading) / toVec3(heading).norm();
  const double c1 = std::cos(1.0 * 3.14159265358979323846 / 180.0);
  std::vector<char> any_down(nv, 0), all_down(nv, 1);
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const Vec3 a = vtx(m, m.triangles[3 * t]), b = vtx(m, m.triangles[3 * t + 1]), c = vtx(m, m.triangles[3 * t + 2]);
    Vec3 n = (b - a).cross(c - a);
    const double nn = n.norm();
    if (!(nn > 0)) continue;
    n /= nn;
    const bool closing = n.dot(aft) > c1, down = -n[2] > c1;
    for (int k = 0; k < 3; ++k) {
      const auto i = static_cast<std::size_t>(m.triangles[3 * t + k]);
      if (closing) continue;
      if (down) any_down[i] = 1;
      else all_down[i] = 0;
    }
  }
  for (std::size_t i = 0; i < nv; ++i) {
    const Vec3 p = vtx(m, static_cast<std::int64_t>(i));
    if (!line.empty() && distanceToPolyline(p, line) <= stem_distance) r[i] = Region::Stem;
    else if (any_down[i] && all_down[i]) r[i] = Region::Bottom;
    else if (has_midbody && p.dot(d) < wl.full_first_s - len_tol) r[i] = Region::Midbody;
  }
  return r;
}

}  // namespace floe::hull
