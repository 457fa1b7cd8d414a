#include "mesh.hpp"

#include "floe/vec3.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace floe::hull {

namespace {
constexpr double kPi = 3.14159265358979323846;
double rad(double d) { return d * kPi / 180.0; }

Vec3 vtx(const TriMesh& m, std::int64_t i) { return vec3At(m.points, i); }
}  // namespace

// ---------------------------------------------------------------- parametric bow

double bowWaterlineExponent(const BowParams& p) {
  return std::max(1.0, 2.0 * p.bow_length * std::tan(rad(p.waterline_angle_deg)) / p.breadth);
}

double bowFlareAngleDeg(const BowParams& p) {
  // The surface at the stem on the waterline contains the stem line (angle phi to the
  // horizontal) and the waterline tangent (angle alpha_eff to the centre line):
  // tan(psi) = tan(phi) / sin(alpha_eff), as in Lindqvist (1989).
  double alpha_eff = std::atan(bowWaterlineExponent(p) * p.breadth / (2.0 * p.bow_length));
  return std::atan(std::tan(rad(p.stem_angle_deg)) / std::sin(alpha_eff)) * 180.0 / kPi;
}

TriMesh buildBow(const BowParams& p) {
  auto bad = [](const std::string& m) { throw std::invalid_argument("parametric bow: " + m); };
  if (!(p.breadth > 0 && p.depth > 0 && p.bow_length > 0 && p.draft > 0)) bad("dimensions must be positive");
  if (!(p.draft < p.depth)) bad("draft must be less than depth (the deck is above the waterline)");
  if (!(p.stem_angle_deg > 0 && p.stem_angle_deg < 90)) bad("stem angle must be in (0, 90) deg");
  if (!(p.waterline_angle_deg > 0 && p.waterline_angle_deg < 90)) bad("waterline angle must be in (0, 90) deg");
  if (p.divisions_long < 1 || p.divisions_vert < 1) bad("divisions must be >= 1");
  if (!(p.parallel_midbody_length_m >= 0)) bad("parallel midbody length must be >= 0");
  const double tphi = std::tan(rad(p.stem_angle_deg));
  // The stem reaches x = z / tan(phi); at the keel it must stay ahead of the aft face.
  if (!(-p.draft / tphi > -p.bow_length))
    bad("the stem at the keel (x = -draft / tan(stem angle) = " + std::to_string(-p.draft / tphi) +
        " m) lies aft of the bow length; increase bow_length or the stem angle");
  const int nu = p.divisions_long, nz = p.divisions_vert;
  const double n = bowWaterlineExponent(p);
  TriMesh m;
  // Vertex ids per (side, i, k); the stem column (i = 0) is shared by both sides.
  std::vector<std::int64_t> id(2 * (nu + 1) * (nz + 1), -1);
  auto at = [&](int side, int i, int k) -> std::int64_t& { return id[(side * (nu + 1) + i) * (nz + 1) + k]; };
  for (int side = 0; side < 2; ++side) {       // 0: port (y > 0), 1: starboard
    for (int i = 0; i <= nu; ++i) {
      double u = double(i) / nu;
      double yh = 0.5 * p.breadth * (1.0 - std::pow(1.0 - u, n));
      for (int k = 0; k <= nz; ++k) {
        if (i == 0 && side == 1) {               // the stem column exists once
          at(1, 0, k) = at(0, 0, k);
          continue;
        }
        double z = -p.draft + p.depth * double(k) / nz;
        double xs = z / tphi;                    // the stem at this level
        double x = xs * (1.0 - u) - u * p.bow_length;  // from the stem (u = 0) to x = -l (u = 1)
        at(side, i, k) = static_cast<std::int64_t>(m.vertexCount());
        m.points.insert(m.points.end(), {x, side == 0 ? yh : -yh, z});
      }
    }
  }
  auto tri = [&](std::int64_t a, std::int64_t b, std::int64_t c) { m.triangles.insert(m.triangles.end(), {a, b, c}); };
  auto quad = [&](std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d) {
    // a b c d counter-clockwise seen from outside; a == b or c == d degenerate to one triangle
    if (a != b) tri(a, b, c);
    if (c != d) tri(a, c, d);
  };
  for (int i = 0; i < nu; ++i)
    for (int k = 0; k < nz; ++k) {
      // port: d(u) x d(z) points to +y
      quad(at(0, i, k), at(0, i + 1, k), at(0, i + 1, k + 1), at(0, i, k + 1));
      // starboard: reversed, and split along the mirror image of the port diagonal
      // (i, k)-(i + 1, k + 1): the quads are twisted, so the other diagonal would put the two
      // flanks up to 0.26 m apart ([10, 6]) and make a head-on impact lopsided.
      quad(at(1, i, k), at(1, i, k + 1), at(1, i + 1, k + 1), at(1, i + 1, k));
    }
  for (int i = 0; i < nu; ++i) {
    // deck (normal +z) and keel (normal -z); at i = 0 port and starboard share the stem vertex
    quad(at(1, i, nz), at(0, i, nz), at(0, i + 1, nz), at(1, i + 1, nz));
    quad(at(0, i, 0), at(1, i, 0), at(1, i + 1, 0), at(0, i + 1, 0));
  }
  if (!(p.parallel_midbody_length_m > 0)) {
    for (int k = 0; k < nz; ++k)  // aft face x = -l, normal -x
      quad(at(0, nu, k), at(1, nu, k), at(1, nu, k + 1), at(0, nu, k + 1));
    return m;
  }
  // Parallel midbody: rings j = 0..nm at x_j = -l - Lp j / nm; ring 0 is the bow's aft column.
  // Each ring has the port and starboard sides (y = +-B/2, the bow's levels z_k) and, from
  // ring 1 on, nb - 1 interior points of the flat bottom (z = -T) between them, so that a load
  // on the bottom reaches bottom vertices. All panels are planar.
  const int nm = midbodyDivisionsLong(p), nb = midbodyDivisionsAcross(p);
  const double half = 0.5 * p.breadth;
  std::vector<std::int64_t> side(2 * (nm + 1) * (nz + 1)), bot((nm + 1) * (nb + 1), -1);
  auto sd = [&](int s, int j, int k) -> std::int64_t& { return side[(s * (nm + 1) + j) * (nz + 1) + k]; };
  auto bt = [&](int j, int mm) -> std::int64_t& { return bot[j * (nb + 1) + mm]; };  // mm = 0 port .. nb starboard
  for (int k = 0; k <= nz; ++k) sd(0, 0, k) = at(0, nu, k), sd(1, 0, k) = at(1, nu, k);
  for (int j = 1; j <= nm; ++j) {
    const double x = -p.bow_length - p.parallel_midbody_length_m * double(j) / nm;
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k <= nz; ++k) {
        sd(s, j, k) = static_cast<std::int64_t>(m.vertexCount());
        m.points.insert(m.points.end(), {x, s == 0 ? half : -half, -p.draft + p.depth * double(k) / nz});
      }
    for (int mm = 1; mm < nb; ++mm) {
      // y from the nearer side, mirrored exactly: y(nb - mm) = -y(mm)
      const int q = std::min(mm, nb - mm);
      const double y = q == nb - q ? 0.0 : half * (1.0 - 2.0 * double(q) / nb);
      bt(j, mm) = static_cast<std::int64_t>(m.vertexCount());
      m.points.insert(m.points.end(), {x, mm <= nb / 2 ? y : -y, -p.draft});
    }
  }
  for (int j = 0; j <= nm; ++j) bt(j, 0) = sd(0, j, 0), bt(j, nb) = sd(1, j, 0);
  for (int j = 0; j < nm; ++j) {
    for (int k = 0; k < nz; ++k) {  // sides, as the bow's flanks
      quad(sd(0, j, k), sd(0, j + 1, k), sd(0, j + 1, k + 1), sd(0, j, k + 1));
      quad(sd(1, j, k), sd(1, j, k + 1), sd(1, j + 1, k + 1), sd(1, j + 1, k));
    }
    quad(sd(1, j, nz), sd(0, j, nz), sd(0, j + 1, nz), sd(1, j + 1, nz));  // deck, normal +z
    if (j == 0) {
      // bottom from the bow's keel edge (2 points) to ring 1 (nb + 1 points): a fan from each
      // end of the edge over its half, and one triangle in the middle (normal -z)
      const std::int64_t P0 = bt(0, 0), S0 = bt(0, nb);
      for (int mm = 0; mm < nb / 2; ++mm) tri(P0, bt(1, mm + 1), bt(1, mm));
      tri(P0, S0, bt(1, nb / 2));
      for (int mm = nb / 2; mm < nb; ++mm) tri(S0, bt(1, mm + 1), bt(1, mm));
    } else {
      for (int mm = 0; mm < nb; ++mm) quad(bt(j, mm), bt(j, mm + 1), bt(j + 1, mm + 1), bt(j + 1, mm));
    }
  }
  // aft face x = -l - Lp (normal -x): strips between the sides above the lowest level, and
  // over the lowest panel a fan from its upper corners to the bottom row
  for (int k = 1; k < nz; ++k) quad(sd(0, nm, k), sd(1, nm, k), sd(1, nm, k + 1), sd(0, nm, k + 1));
  const std::int64_t P1 = sd(0, nm, 1), S1 = sd(1, nm, 1);
  for (int mm = 0; mm < nb / 2; ++mm) tri(P1, bt(nm, mm), bt(nm, mm + 1));
  tri(P1, bt(nm, nb / 2), S1);
  for (int mm = nb / 2; mm < nb; ++mm) tri(S1, bt(nm, mm), bt(nm, mm + 1));
  return m;
}

int midbodyDivisionsLong(const BowParams& p) {
  if (!(p.parallel_midbody_length_m > 0)) return 0;
  const double panel = p.bow_length / p.divisions_long;
  return std::max(1, int(std::ceil(p.parallel_midbody_length_m / panel - 1e-9)));
}

int midbodyDivisionsAcross(const BowParams& p) {
  const double panel = p.bow_length / p.divisions_long;
  return 2 * std::max(1, int(std::ceil(0.5 * p.breadth / panel - 1e-9)));
}

// ---------------------------------------------------------------- checks

double signedVolume(const TriMesh& m) {
  double v = 0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    auto a = vtx(m, m.triangles[3 * t]), b = vtx(m, m.triangles[3 * t + 1]), c = vtx(m, m.triangles[3 * t + 2]);
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

std::string MeshCheck::describe() const {
  if (ok()) return "closed, consistently oriented, outward normals, no degenerate triangles";
  std::ostringstream s;
  const char* sep = "";
  if (!closed)
    s << sep << "not closed (" << open_edges << " open edges, " << nonmanifold_edges
      << " edges shared by more than two triangles)", sep = "; ";
  if (!consistent)
    s << sep << "normals not consistently oriented (" << flipped_edges
      << " edges traversed the same way by both triangles: a flipped triangle)", sep = "; ";
  if (!outward && closed && consistent)
    s << sep << "normals point inward (enclosed volume " << volume << " m^3 < 0)", sep = "; ";
  if (degenerate) s << sep << degenerate << " degenerate (zero-area) triangles", sep = "; ";
  return s.str();
}

MeshCheck checkMesh(const TriMesh& m) {
  MeshCheck c;
  if (m.triangleCount() == 0) {
    c.closed = false;
    c.outward = false;
    return c;
  }
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < m.vertexCount(); ++i)
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], m.points[3 * i + d]), hi[d] = std::max(hi[d], m.points[3 * i + d]);
  double diag2 = 0;
  for (int d = 0; d < 3; ++d) diag2 += (hi[d] - lo[d]) * (hi[d] - lo[d]);
  // directed edge counts per undirected edge
  std::map<std::pair<std::int64_t, std::int64_t>, std::pair<int, int>> edges;  // (min,max) -> (forward, backward)
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const std::int64_t* v = &m.triangles[3 * t];
    auto a = vtx(m, v[0]), b = vtx(m, v[1]), cc = vtx(m, v[2]);
    double area = 0.5 * (b - a).cross(cc - a).norm();
    c.area += area;
    if (area <= 1e-12 * diag2 || v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) ++c.degenerate;
    for (int e = 0; e < 3; ++e) {
      std::int64_t p = v[e], q = v[(e + 1) % 3];
      if (p == q) continue;
      auto& cnt = edges[{std::min(p, q), std::max(p, q)}];
      (p < q ? cnt.first : cnt.second)++;
    }
  }
  for (auto& [e, cnt] : edges) {
    int total = cnt.first + cnt.second;
    if (total == 1) ++c.open_edges;
    else if (total > 2) ++c.nonmanifold_edges;
    else if (cnt.first != 1) ++c.flipped_edges;
  }
  c.closed = c.open_edges == 0 && c.nonmanifold_edges == 0;
  c.consistent = c.flipped_edges == 0;
  c.volume = signedVolume(m);
  c.outward = c.volume > 0;
  return c;
}

void requireValid(const TriMesh& m, const std::string& what) {
  MeshCheck c = checkMesh(m);
  if (!c.ok()) throw std::runtime_error(what + ": " + c.describe());
}

void transform(TriMesh& m, double scale, const std::array<double, 3>& o, const std::array<double, 3>& r) {
  double cx = std::cos(rad(r[0])), sx = std::sin(rad(r[0]));
  double cy = std::cos(rad(r[1])), sy = std::sin(rad(r[1]));
  double cz = std::cos(rad(r[2])), sz = std::sin(rad(r[2]));
  for (std::size_t i = 0; i < m.vertexCount(); ++i) {
    double* p = &m.points[3 * i];
    double x = scale * (p[0] - o[0]), y = scale * (p[1] - o[1]), z = scale * (p[2] - o[2]);
    double y1 = cx * y - sx * z, z1 = sx * y + cx * z;      // Rx
    double x2 = cy * x + sy * z1, z2 = -sy * x + cy * z1;   // Ry
    double x3 = cz * x2 - sz * y1, y3 = sz * x2 + cz * y1;  // Rz
    p[0] = x3, p[1] = y3, p[2] = z2;
  }
}

// ---------------------------------------------------------------- STL

namespace {
struct VertexMerger {
  TriMesh& m;
  std::map<std::tuple<double, double, double>, std::int64_t> ids;
  std::int64_t add(double x, double y, double z) {
    auto [it, fresh] = ids.try_emplace({x, y, z}, static_cast<std::int64_t>(m.vertexCount()));
    if (fresh) m.points.insert(m.points.end(), {x, y, z});
    return it->second;
  }
};
}  // namespace

TriMesh readStl(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("STL file " + path + ": cannot open");
  std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  auto fail = [&](const std::string& msg) -> void { throw std::runtime_error("STL file " + path + ": " + msg); };
  TriMesh m;
  VertexMerger merge{m, {}};
  bool binary = false;
  std::uint32_t count = 0;
  if (data.size() >= 84) {
    std::memcpy(&count, data.data() + 80, 4);
    if (data.size() == 84 + 50ull * count) binary = true;
  }
  bool starts_solid = data.compare(0, 5, "solid") == 0;
  if (!binary && !starts_solid) {
    if (data.size() < 84) fail("truncated binary STL (" + std::to_string(data.size()) + " bytes, less than the 84-byte header)");
    fail("truncated or corrupt binary STL: header says " + std::to_string(count) + " triangles = " +
         std::to_string(84 + 50ull * count) + " bytes, the file has " + std::to_string(data.size()));
  }
  if (binary) {
    for (std::uint32_t t = 0; t < count; ++t) {
      const char* rec = data.data() + 84 + 50ull * t;
      float v[12];
      std::memcpy(v, rec, 48);
      std::int64_t ids[3];
      for (int k = 0; k < 3; ++k) {
        for (int d = 0; d < 3; ++d)
          if (!std::isfinite(v[3 + 3 * k + d])) fail("triangle " + std::to_string(t) + " has a non-finite coordinate");
        ids[k] = merge.add(v[3 + 3 * k], v[4 + 3 * k], v[5 + 3 * k]);
      }
      m.triangles.insert(m.triangles.end(), {ids[0], ids[1], ids[2]});
    }
  } else {
    std::istringstream in(data);
    std::string word;
    std::vector<std::int64_t> facet;
    bool in_facet = false, ended = false;
    std::size_t n_facets = 0;
    while (in >> word) {
      if (word == "facet") {
        if (in_facet) fail("facet " + std::to_string(n_facets) + " is not closed by endfacet");
        in_facet = true;
        facet.clear();
      } else if (word == "vertex") {
        double x, y, z;
        if (!(in >> x >> y >> z)) fail("facet " + std::to_string(n_facets) + ": bad vertex line");
        if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) fail("non-finite vertex");
        facet.push_back(merge.add(x, y, z));
      } else if (word == "endfacet") {
        if (facet.size() != 3)
          fail("facet " + std::to_string(n_facets) + " has " + std::to_string(facet.size()) + " vertices, not 3");
        m.triangles.insert(m.triangles.end(), facet.begin(), facet.end());
        in_facet = false;
        ++n_facets;
      } else if (word == "endsolid") {
        ended = true;
        break;
      }
    }
    if (in_facet || !ended) fail("truncated ASCII STL (no endsolid" + std::string(in_facet ? ", last facet unfinished)" : ")"));
  }
  if (m.triangleCount() == 0) fail("no triangles");
  return m;
}

void writeStlAscii(const TriMesh& m, const std::string& path, const std::string& solid) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("STL file " + path + ": cannot write");
  f.precision(17);
  f << "solid " << solid << "\n";
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    auto a = vtx(m, m.triangles[3 * t]), b = vtx(m, m.triangles[3 * t + 1]), c = vtx(m, m.triangles[3 * t + 2]);
    Vec3 nrm = (b - a).cross(c - a);
    const double l = nrm.norm();
    if (l > 0) nrm /= l;
    f << "  facet normal " << nrm[0] << " " << nrm[1] << " " << nrm[2] << "\n    outer loop\n";
    for (auto& p : {a, b, c}) f << "      vertex " << p[0] << " " << p[1] << " " << p[2] << "\n";
    f << "    endloop\n  endfacet\n";
  }
  f << "endsolid " << solid << "\n";
}

void writeStlBinary(const TriMesh& m, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("STL file " + path + ": cannot write");
  char header[80] = {};
  std::strncpy(header, "floe hull binary STL", 79);
  f.write(header, 80);
  std::uint32_t n = static_cast<std::uint32_t>(m.triangleCount());
  f.write(reinterpret_cast<const char*>(&n), 4);
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    auto a = vtx(m, m.triangles[3 * t]), b = vtx(m, m.triangles[3 * t + 1]), c = vtx(m, m.triangles[3 * t + 2]);
    const Vec3 nrm = (b - a).cross(c - a);
    const double l = nrm.norm();
    float rec[12];
    for (int d = 0; d < 3; ++d) {
      rec[d] = static_cast<float>(l > 0 ? nrm[d] / l : 0.0);
      rec[3 + d] = static_cast<float>(a[d]);
      rec[6 + d] = static_cast<float>(b[d]);
      rec[9 + d] = static_cast<float>(c[d]);
    }
    f.write(reinterpret_cast<const char*>(rec), 48);
    std::uint16_t attr = 0;
    f.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

}  // namespace floe::hull
