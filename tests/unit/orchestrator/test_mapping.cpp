// Mappings: linear fields are interpolated exactly by hex8 and quad4 cells (also distorted
// ones); the conservative transpose preserves total force and virtual work to 1e-12 relative;
// the projection onto the interface segment preserves the total force only. The registry:
// unknown names refused (also in a scene), each mapping's declared needs enforced.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>

#include "mapping.hpp"
#include "mapping_registry.hpp"
#include "mappings/cell_interpolation.hpp"
#include "mappings/identity.hpp"
#include "mappings/nearest.hpp"
#include "mappings/projection.hpp"
#include "scene.hpp"

using floe::orch::Mapping;
using floe::orch::MeshData;
namespace mappings = floe::orch::mappings;

namespace {

// A structured grid of nx x ny x nz hex8 cells (or quads when nz == 0), nodes jittered.
MeshData grid(int nx, int ny, int nz, double jitter, std::mt19937& rng) {
  MeshData m;
  m.name = "fem/interface";
  bool hex = nz > 0;
  int pz = hex ? nz + 1 : 1;
  std::uniform_real_distribution<double> u(-jitter, jitter);
  for (int k = 0; k < pz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        bool inner = i > 0 && i < nx && j > 0 && j < ny && (!hex || (k > 0 && k < nz));
        m.points.push_back(i + (inner ? u(rng) : 0));
        m.points.push_back(j + (inner ? u(rng) : 0));
        m.points.push_back(hex ? k + (inner ? u(rng) : 0) : 0.0);
      }
  auto id = [&](int i, int j, int k) { return static_cast<std::int64_t>((k * (ny + 1) + j) * (nx + 1) + i); };
  m.cell_type = hex ? "hex8" : "quad4";
  for (int k = 0; k < (hex ? nz : 1); ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        std::int64_t c[8] = {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                             id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        m.cells.insert(m.cells.end(), c, c + (hex ? 8 : 4));
      }
  return m;
}

MeshData cloud(int n, double lx, double ly, double lz, std::mt19937& rng) {
  MeshData m;
  m.name = "pd/embedded";
  std::uniform_real_distribution<double> ux(0.02, lx - 0.02), uy(0.02, ly - 0.02), uz(0.02, lz > 0 ? lz - 0.02 : 0.02);
  for (int i = 0; i < n; ++i) {
    m.points.push_back(ux(rng));
    m.points.push_back(uy(rng));
    m.points.push_back(lz > 0 ? uz(rng) : 0.0);
  }
  return m;
}

double linear(const double* x, int c) { return 0.3 + (c + 1) * 1.7 * x[0] - 0.9 * x[1] + (c - 1) * 2.1 * x[2]; }

void checkExactAndConservative(const MeshData& cells, const MeshData& pts) {
  Mapping m = mappings::cellInterpolation(pts, cells);
  REQUIRE(m.rows() == pts.pointCount());
  REQUIRE(m.cols() == cells.pointCount());
  // Consistent: a linear field on the nodes is reproduced exactly at every point (trilinear
  // / bilinear shape functions contain the linear polynomials, also on distorted cells).
  std::vector<double> u_nodes(3 * cells.pointCount()), u_pts(3 * pts.pointCount());
  for (std::size_t i = 0; i < cells.pointCount(); ++i)
    for (int c = 0; c < 3; ++c) u_nodes[3 * i + c] = linear(&cells.points[3 * i], c);
  m.apply(u_nodes, u_pts, 3);
  double worst = 0;
  for (std::size_t i = 0; i < pts.pointCount(); ++i)
    for (int c = 0; c < 3; ++c) {
      double exact = linear(&pts.points[3 * i], c);
      worst = std::max(worst, std::abs(u_pts[3 * i + c] - exact) / (1 + std::abs(exact)));
    }
  CHECK(worst < 1e-12);

  // Conservative: forces on the points go to the nodes with the transpose.
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  std::vector<double> f_pts(3 * pts.pointCount()), f_nodes(3 * cells.pointCount());
  for (double& f : f_pts) f = g(rng);
  m.applyTranspose(f_pts, f_nodes, 3);
  for (int c = 0; c < 3; ++c) {
    double a = 0, b = 0, scale = 0;
    for (std::size_t i = 0; i < pts.pointCount(); ++i) {
      a += f_pts[3 * i + c];
      scale += std::abs(f_pts[3 * i + c]);
    }
    for (std::size_t i = 0; i < cells.pointCount(); ++i) b += f_nodes[3 * i + c];
    CHECK(std::abs(a - b) <= 1e-12 * scale);
  }
  // Virtual work: f_nodes . u_nodes == f_pts . u_pts for any nodal displacement.
  for (double& u : u_nodes) u = g(rng);
  m.apply(u_nodes, u_pts, 3);
  double w_nodes = 0, w_pts = 0, scale = 0;
  for (std::size_t i = 0; i < u_nodes.size(); ++i) w_nodes += f_nodes[i] * u_nodes[i];
  for (std::size_t i = 0; i < u_pts.size(); ++i) {
    w_pts += f_pts[i] * u_pts[i];
    scale += std::abs(f_pts[i] * u_pts[i]);
  }
  CHECK(std::abs(w_nodes - w_pts) <= 1e-12 * scale);
}

}  // namespace

TEST_CASE("hex8 cell interpolation: exact for linear fields, conservative transpose", "[mapping]") {
  std::mt19937 rng(1);
  SECTION("regular cells") { checkExactAndConservative(grid(4, 3, 2, 0.0, rng), cloud(500, 4, 3, 2, rng)); }
  SECTION("distorted cells") { checkExactAndConservative(grid(4, 3, 2, 0.2, rng), cloud(500, 4, 3, 2, rng)); }
}

// hex27 cells (floe-fem-dealii's Q2 interface) on a regular grid of nx x ny x nz unit boxes: the
// 27 nodes of each box at corner + (xi + 1) / 2, shared between neighbours.
MeshData grid27(int nx, int ny, int nz) {
  MeshData m;
  m.name = "fem/interface";
  m.cell_type = "hex27";
  auto id = [&](int i, int j, int k) {  // i, j, k on the half-step lattice
    return static_cast<std::int64_t>((k * (2 * ny + 1) + j) * (2 * nx + 1) + i);
  };
  for (int k = 0; k <= 2 * nz; ++k)
    for (int j = 0; j <= 2 * ny; ++j)
      for (int i = 0; i <= 2 * nx; ++i) {
        m.points.push_back(0.5 * i);
        m.points.push_back(0.5 * j);
        m.points.push_back(0.5 * k);
      }
  const auto& ref = floe::cells::reference(floe::cells::CellType::Hex27);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (int a = 0; a < 27; ++a)
          m.cells.push_back(id(2 * i + 1 + int(ref.xi[a][0]), 2 * j + 1 + int(ref.xi[a][1]), 2 * k + 1 + int(ref.xi[a][2])));
  return m;
}

TEST_CASE("hex27 cell interpolation: exact for quadratic fields, conservative transpose", "[mapping]") {
  std::mt19937 rng(5);
  const MeshData cells = grid27(3, 2, 2);
  const MeshData pts = cloud(300, 3, 2, 2, rng);
  checkExactAndConservative(cells, pts);
  // A quadratic field, which hex8 cells would not reproduce.
  Mapping m = mappings::cellInterpolation(pts, cells);
  auto q = [](const double* x) { return 0.2 + x[0] * x[0] - 0.5 * x[1] * x[2] + 0.3 * x[2] * x[2] * x[0]; };
  std::vector<double> u_nodes(cells.pointCount()), u_pts(pts.pointCount());
  for (std::size_t i = 0; i < cells.pointCount(); ++i) u_nodes[i] = q(&cells.points[3 * i]);
  m.apply(u_nodes, u_pts, 1);
  double worst = 0;
  for (std::size_t i = 0; i < pts.pointCount(); ++i) worst = std::max(worst, std::abs(u_pts[i] - q(&pts.points[3 * i])));
  CHECK(worst < 1e-12);
}

TEST_CASE("quad4 cell interpolation: exact for linear fields, conservative transpose", "[mapping]") {
  std::mt19937 rng(2);
  SECTION("regular cells") { checkExactAndConservative(grid(5, 4, 0, 0.0, rng), cloud(400, 5, 4, 0, rng)); }
  SECTION("distorted cells") { checkExactAndConservative(grid(5, 4, 0, 0.2, rng), cloud(400, 5, 4, 0, rng)); }
}

TEST_CASE("points at nodes and on shared faces map to the node values", "[mapping]") {
  std::mt19937 rng(3);
  MeshData cells = grid(2, 2, 2, 0.0, rng);
  MeshData pts;
  pts.name = "pd/embedded";
  pts.points = cells.points;  // every node is also a point
  Mapping m = mappings::cellInterpolation(pts, cells);
  std::vector<double> u(cells.points.size()), v(cells.points.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = std::sin(static_cast<double>(i));
  m.apply(u, v, 3);
  for (std::size_t i = 0; i < u.size(); ++i) CHECK(v[i] == Approx(u[i]).margin(1e-14));
}

TEST_CASE("a point outside every cell is an error naming it", "[mapping]") {
  std::mt19937 rng(4);
  MeshData cells = grid(2, 2, 2, 0.0, rng);
  MeshData pts;
  pts.name = "pd/embedded";
  pts.points = {1.0, 1.0, 1.0, 5.0, 0.5, 0.5};
  CHECK_THROWS_WITH(mappings::cellInterpolation(pts, cells),
                    Catch::Contains("1 of 2 points of pd/embedded lie in no cell of fem/interface") &&
                        Catch::Contains("(5, 0.5, 0.5)"));
  MeshData nocells;
  nocells.name = "x/points";
  nocells.points = {0, 0, 0};
  CHECK_THROWS_WITH(mappings::cellInterpolation(pts, nocells), Catch::Contains("hex8, hex27 or quad4"));
}

TEST_CASE("nearest mapping: ties go to the lowest index, on a lattice and with duplicate points", "[mapping]") {
  // Source: a 6 x 5 x 3 lattice of spacing 0.5, every point listed twice (the copy after the
  // originals). Targets: the lattice points themselves, the cell centres and the edge and face
  // midpoints (equidistant from 2, 4 or 8 sources), and points outside the lattice.
  MeshData a, b;
  a.name = "a";
  b.name = "b";
  for (int copy = 0; copy < 2; ++copy)
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 6; ++i) a.points.insert(a.points.end(), {0.5 * i, 0.5 * j, 0.5 * k});
  for (int k = -1; k < 6; ++k)
    for (int j = -1; j < 10; ++j)
      for (int i = -1; i < 12; ++i) b.points.insert(b.points.end(), {0.25 * i, 0.25 * j, 0.25 * k});
  Mapping m = mappings::nearest(b, a);
  std::vector<double> ua(a.pointCount()), ub(b.pointCount());
  for (std::size_t i = 0; i < ua.size(); ++i) ua[i] = static_cast<double>(i);
  m.apply(ua, ub, 1);
  std::size_t ties = 0;
  for (std::size_t j = 0; j < b.pointCount(); ++j) {
    // brute force, the squared distance summed in x, y, z order; the first of equals wins
    double best = std::numeric_limits<double>::infinity();
    std::size_t bi = 0, equal = 0;
    for (std::size_t i = 0; i < a.pointCount(); ++i) {
      double d = 0;
      for (int c = 0; c < 3; ++c) d += (a.points[3 * i + c] - b.points[3 * j + c]) * (a.points[3 * i + c] - b.points[3 * j + c]);
      if (d < best) best = d, bi = i, equal = 1;
      else if (d == best) ++equal;
    }
    ties += equal > 1;
    INFO("target " << j);
    CHECK(ub[j] == static_cast<double>(bi));
  }
  CHECK(ties == b.pointCount());  // every target has at least the two copies at the same distance
}

TEST_CASE("nearest mapping picks the nearest point; its transpose preserves the total", "[mapping]") {
  std::mt19937 rng(5);
  MeshData a = cloud(300, 3, 2, 1, rng), b = cloud(200, 3, 2, 1, rng);
  Mapping m = mappings::nearest(b, a);
  std::vector<double> ua(a.pointCount()), ub(b.pointCount());
  for (std::size_t i = 0; i < ua.size(); ++i) ua[i] = static_cast<double>(i);
  m.apply(ua, ub, 1);
  for (std::size_t j = 0; j < b.pointCount(); ++j) {
    double best = 1e300;
    std::size_t bi = 0;
    for (std::size_t i = 0; i < a.pointCount(); ++i) {
      double d = 0;
      for (int c = 0; c < 3; ++c) d += std::pow(a.points[3 * i + c] - b.points[3 * j + c], 2);
      if (d < best) {
        best = d;
        bi = i;
      }
    }
    CHECK(ub[j] == static_cast<double>(bi));
  }
  std::vector<double> fb(b.pointCount(), 1.5), fa(a.pointCount());
  m.applyTranspose(fb, fa, 1);
  double sum = 0;
  for (double f : fa) sum += f;
  CHECK(sum == Approx(1.5 * b.pointCount()).epsilon(1e-14));
}

TEST_CASE("identity mapping copies", "[mapping]") {
  Mapping m = mappings::identity(4);
  std::vector<double> a{1, 2, 3, 4, 5, 6, 7, 8}, b(8);
  m.apply(a, b, 2);
  CHECK(a == b);
}

// ---------------------------------------------------------------------------------------------
// Projection onto the interface segment (the paper's eq. 6 as written) against the transpose of
// the eq. 9 interpolation. The beam's interface in cell units: hex8 cells x in [0, nx], 2 x 2
// in y, z, with 3 layers of embedded points at spacing 1/4 against the face x = nx (the PD
// side), as in configs/beam_pdfem.yaml (1 cell; 2 cells at the coarse dx = 0.5 mm, spacing 1/2).
namespace {

MeshData embeddedLayers(int nx, double h) {
  MeshData m;
  m.name = "pd/embedded";
  const int nyz = static_cast<int>(std::lround(2 / h));
  for (int l = 0; l < 3; ++l)
    for (int k = 0; k < nyz; ++k)
      for (int j = 0; j < nyz; ++j) {
        m.points.push_back(nx - (l + 0.5) * h);
        m.points.push_back((j + 0.5) * h);
        m.points.push_back((k + 0.5) * h);
      }
  return m;
}

struct Balance {
  double force[3], work_transpose, work_projection, work_points, moment_y_points, moment_y_transpose,
      moment_y_projection;
};

// Forces f on the points (a bending-like field: f_x ~ (z - 1), f_z = -1/n each), nodal
// displacements u of a bending mode (u_x = -(z - 1) x, u_z = x^2 / 2).
Balance compare(const MeshData& cells, const MeshData& pts) {
  Mapping t = mappings::cellInterpolation(pts, cells), p = mappings::projection(pts, cells);
  const std::size_t np = pts.pointCount(), nn = cells.pointCount();
  std::vector<double> f(3 * np), u(3 * nn), up(3 * np), ft(3 * nn), fp(3 * nn);
  for (std::size_t i = 0; i < np; ++i) {
    f[3 * i + 0] = (pts.points[3 * i + 2] - 1) / np;
    f[3 * i + 1] = 0.1 / np;
    f[3 * i + 2] = -1.0 / np;
  }
  for (std::size_t a = 0; a < nn; ++a) {
    const double* x = &cells.points[3 * a];
    u[3 * a + 0] = -(x[2] - 1) * x[0];
    u[3 * a + 1] = 0;
    u[3 * a + 2] = 0.5 * x[0] * x[0];
  }
  t.apply(u, up, 3);
  t.applyTranspose(f, ft, 3);
  p.applyTranspose(f, fp, 3);
  Balance b{};
  for (int c = 0; c < 3; ++c) {
    double s = 0, st = 0, sp = 0;
    for (std::size_t i = 0; i < np; ++i) s += f[3 * i + c];
    for (std::size_t a = 0; a < nn; ++a) {
      st += ft[3 * a + c];
      sp += fp[3 * a + c];
    }
    CHECK(std::abs(st - s) <= 1e-14);
    CHECK(std::abs(sp - s) <= 1e-14);
    b.force[c] = s;
  }
  auto my = [](const double* x, const double* fv) { return (x[2] - 1) * fv[0] - x[0] * fv[2]; };  // about (0, *, 1)
  for (std::size_t i = 0; i < np; ++i) {
    b.work_points += f[3 * i] * up[3 * i] + f[3 * i + 2] * up[3 * i + 2];
    b.moment_y_points += my(&pts.points[3 * i], &f[3 * i]);
  }
  for (std::size_t a = 0; a < nn; ++a) {
    b.work_transpose += ft[3 * a] * u[3 * a] + ft[3 * a + 2] * u[3 * a + 2];
    b.work_projection += fp[3 * a] * u[3 * a] + fp[3 * a + 2] * u[3 * a + 2];
    b.moment_y_transpose += my(&cells.points[3 * a], &ft[3 * a]);
    b.moment_y_projection += my(&cells.points[3 * a], &fp[3 * a]);
  }
  return b;
}

}  // namespace

TEST_CASE("projection: the segment is the face the embedded layers lie against", "[mapping][projection]") {
  std::mt19937 rng(8);
  for (int nx : {1, 2}) {
    MeshData cells = grid(nx, 2, 2, 0.0, rng);
    MeshData pts = embeddedLayers(nx, nx == 1 ? 0.25 : 0.5);
    auto seg = mappings::interfaceSegment(pts, cells);
    CHECK(seg.size() == 4);  // the 2 x 2 faces at x = nx, not the free faces y, z = 0, 2 nor x = 0
    for (const auto& face : seg) {
      REQUIRE(face.size() == 4);
      for (std::int64_t id : face) CHECK(cells.points[3 * id] == nx);
    }
    Mapping p = mappings::projection(pts, cells);
    // Every force lands on the segment's nodes: none on x < nx.
    std::vector<double> f(pts.pointCount(), 1.0), fn(cells.pointCount());
    p.applyTranspose(f, fn, 1);
    double on = 0;
    for (std::size_t a = 0; a < cells.pointCount(); ++a) {
      if (cells.points[3 * a] < nx) CHECK(fn[a] == 0.0);
      else on += fn[a];
    }
    CHECK(on == Approx(static_cast<double>(pts.pointCount())).epsilon(1e-14));
  }
  SECTION("points on the segment itself: projection = interpolation") {
    MeshData cells = grid(1, 2, 2, 0.0, rng), pts = embeddedLayers(1, 0.25);
    for (std::size_t i = 0; i < pts.pointCount(); ++i)
      if (pts.points[3 * i] > 0.8) pts.points[3 * i] = 1.0;  // the layer nearest the face, moved onto it
    Mapping p = mappings::projection(pts, cells), t = mappings::cellInterpolation(pts, cells);
    std::vector<double> u(cells.pointCount()), a(pts.pointCount()), b(pts.pointCount());
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = std::cos(1.0 + i);
    p.apply(u, a, 1);
    t.apply(u, b, 1);
    for (std::size_t i = 0; i < pts.pointCount(); ++i)
      if (pts.points[3 * i] == 1.0) CHECK(a[i] == Approx(b[i]).margin(1e-14));
  }
  SECTION("quad4 (the plate): the edge the layers lie against") {
    MeshData cells = grid(8, 1, 0, 0.0, rng), pts;
    pts.name = "pd/embedded";
    for (int l = 0; l < 3; ++l)
      for (int i = 0; i < 200; ++i) pts.points.insert(pts.points.end(), {(i + 0.5) * 0.04, (l + 0.5) * 0.04, 0.0});
    auto seg = mappings::interfaceSegment(pts, cells);
    CHECK(seg.size() == 8);
    for (const auto& e : seg)
      for (std::int64_t id : e) CHECK(cells.points[3 * id + 1] == 0.0);
  }
  SECTION("no segment: points spread evenly through the cells") {
    MeshData cells = grid(1, 2, 2, 0.0, rng), pts = embeddedLayers(1, 0.25);
    for (std::size_t i = 0; i < pts.pointCount(); ++i) pts.points[3 * i] = 0.5;
    CHECK_THROWS_WITH(mappings::projection(pts, cells), Catch::Contains("no interface segment in fem/interface"));
  }
}

TEST_CASE("projection vs transpose: both keep the total force; only the transpose keeps the virtual work",
          "[mapping][projection]") {
  std::mt19937 rng(9);
  for (int nx : {1, 2}) {
    MeshData cells = grid(nx, 2, 2, 0.0, rng), pts = embeddedLayers(nx, nx == 1 ? 0.25 : 0.5);
    Balance b = compare(cells, pts);
    std::printf("projection vs transpose, %d cell(s) deep: force (%.3g, %.3g, %.3g) kept by both; virtual work "
                "points %.6f, transpose %.6f, projection %.6f; moment about y points %.6f, transpose %.6f, "
                "projection %.6f\n",
                nx, b.force[0], b.force[1], b.force[2], b.work_points, b.work_transpose, b.work_projection,
                b.moment_y_points, b.moment_y_transpose, b.moment_y_projection);
    CHECK(b.work_transpose == Approx(b.work_points).epsilon(1e-13));
    CHECK(std::abs(b.work_projection - b.work_points) > 0.01 * std::abs(b.work_points));
    // The transpose keeps the moment too (rotations are linear fields, reproduced exactly);
    // the projection moves each z-force to x = nx, adding -f_z (nx - x_p) to the moment.
    CHECK(b.moment_y_transpose == Approx(b.moment_y_points).epsilon(1e-13));
    CHECK(std::abs(b.moment_y_projection - b.moment_y_points) > 0.01 * std::abs(b.moment_y_points));
  }
}

// ---------------------------------------------------------------------------------------------
// The mapping registry (mapping_registry.hpp): the names a scene may use, and every mapping's
// declared needs refused with an error naming the mapping and the mesh before anything is built.
namespace {

using floe::orch::ExchangeMap;
using floe::orch::MappingKind;
using floe::orch::MappingRequest;

MeshData points(const std::string& name, std::size_t n) {
  MeshData m;
  m.name = name;
  for (std::size_t i = 0; i < n; ++i) m.points.insert(m.points.end(), {0.1 * static_cast<double>(i), 0.5, 0.5});
  return m;
}

// A test-only mapping that declares it needs an adopted target and counts its builds.
int test_builds = 0;
MappingKind adoptingKind() {
  MappingKind k;
  k.name = "test-adopted";
  k.what = "a mapping that needs an adopted target (test only)";
  k.needs.adopted_target = true;
  k.build = [](const MeshData& rows, const MeshData&) {
    ++test_builds;
    return mappings::identity(rows.pointCount());
  };
  return k;
}

}  // namespace

TEST_CASE("the registry lists every mapping once and refuses an unknown name", "[mapping][registry]") {
  const std::vector<std::string> expected = {"identity", "nearest", "cell-interpolation", "projection"};
  CHECK(floe::orch::mappingNames() == expected);
  for (const MappingKind& k : floe::orch::mappingKinds()) {
    INFO(k.name);
    CHECK(k.build != nullptr);
    CHECK(!k.what.empty());
    CHECK(floe::orch::findMapping(k.name) == &k);
    CHECK(&floe::orch::mappingKind(k.name) == &k);
  }
  CHECK(floe::orch::findMapping(floe::orch::kDefaultMapping) != nullptr);
  CHECK(floe::orch::findMapping("bilinear") == nullptr);
  CHECK_THROWS_WITH(floe::orch::mappingKind("bilinear"),
                    Catch::Contains("unknown mapping 'bilinear'; the mappings are identity, nearest, "
                                    "cell-interpolation, projection"));
}

TEST_CASE("a scene's mapping: is checked against the registry, naming the key and the known names",
          "[mapping][registry]") {
  const auto file = std::filesystem::temp_directory_path() /
                    ("floe_mapping_registry_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream f(file);
    f << "modules:\n"
         "  a: {exec: floe-oscillator}\n"
         "  b: {exec: floe-oscillator}\n"
         "exchanges:\n"
         "  - from: a/end.displacement\n"
         "    to: b/partner.displacement\n"
         "    mapping: bilinear\n"
         "time: {dt: 1.0, steps: 1}\n";
  }
  const std::string where = file.string() + ":7: exchanges.0.mapping: ";
  CHECK_THROWS_WITH(floe::orch::SceneFile(file.string(), {}).parse(),
                    Catch::Contains(where + "must be one of identity, nearest, cell-interpolation, projection; "
                                            "got 'bilinear'"));
  // Every registered name is accepted; the default is identity.
  for (const std::string& name : floe::orch::mappingNames()) {
    INFO(name);
    floe::orch::Scene s = floe::orch::SceneFile(file.string(), {"exchanges.0.mapping=" + name}).parse();
    REQUIRE(s.exchanges.size() == 1);
    CHECK(s.exchanges[0].mapping == name);
  }
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  text.replace(text.find("    mapping: bilinear\n"), 22, "");
  std::ofstream(file) << text;
  CHECK(floe::orch::SceneFile(file.string(), {}).parse().exchanges.at(0).mapping == "identity");
  std::filesystem::remove(file);
}

TEST_CASE("identity needs equal point counts", "[mapping][registry]") {
  const MappingKind& k = floe::orch::mappingKind("identity");
  CHECK(k.needs.equal_point_counts);
  MeshData a = points("left/end", 3), b = points("right/partner", 4), c = points("right/partner", 3);
  CHECK_THROWS_WITH(ExchangeMap(k, MappingRequest{a, b, false, false}),
                    Catch::Equals("identity mapping needs equal point counts, but left/end has 3 and right/partner "
                                  "has 4"));
  CHECK_THROWS_WITH(ExchangeMap(k, MappingRequest{b, a, true, false}), Catch::Contains("equal point counts"));
  ExchangeMap m(k, MappingRequest{a, c, false, false});
  CHECK(m.sourcePoints() == 3);
  CHECK(m.targetPoints() == 3);
}

TEST_CASE("cell-interpolation needs hex8 or quad4 cells in the mesh it interpolates in", "[mapping][registry]") {
  std::mt19937 rng(10);
  const MappingKind& k = floe::orch::mappingKind("cell-interpolation");
  CHECK(k.needs.column_cells == std::vector<floe::cells::CellType>{floe::cells::CellType::Hex8, floe::cells::CellType::Hex27,
                                                                    floe::cells::CellType::Quad4});
  CHECK_FALSE(k.needs.extensive_only);
  MeshData cells = grid(2, 2, 2, 0.0, rng), pts = cloud(50, 2, 2, 2, rng), other = cloud(40, 2, 2, 2, rng);
  other.name = "pd/other";
  // A displacement interpolates in the source's cells; a force is the transpose, so in the target's.
  CHECK_THROWS_WITH(ExchangeMap(k, MappingRequest{pts, other, false, false}),
                    Catch::Equals("cell-interpolation needs a mesh with hex8, hex27 or quad4 cells; pd/embedded has "
                                  "points only"));
  CHECK_THROWS_WITH(ExchangeMap(k, MappingRequest{pts, other, true, false}),
                    Catch::Equals("cell-interpolation needs a mesh with hex8, hex27 or quad4 cells; pd/other has points "
                                  "only"));
  MeshData tri = points("hull/surface", 3);
  tri.cell_type = "tri3";
  tri.cells = {0, 1, 2};
  CHECK_THROWS_WITH(ExchangeMap(k, MappingRequest{tri, pts, false, false}),
                    Catch::Contains("hex8, hex27 or quad4 cells; hull/surface has tri3"));
  ExchangeMap u(k, MappingRequest{cells, pts, false, false}), f(k, MappingRequest{pts, cells, true, false});
  CHECK(u.sourcePoints() == cells.pointCount());
  CHECK(u.targetPoints() == pts.pointCount());
  CHECK(f.sourcePoints() == pts.pointCount());
  CHECK(f.targetPoints() == cells.pointCount());
}

TEST_CASE("projection maps forces only, in hex8 or quad4 cells", "[mapping][registry]") {
  std::mt19937 rng(11);
  const MappingKind& k = floe::orch::mappingKind("projection");
  CHECK(k.needs.extensive_only);
  CHECK(k.needs.column_cells.size() == 2);
  MeshData cells = grid(1, 2, 2, 0.0, rng), pts = embeddedLayers(1, 0.25);
  CHECK_THROWS_WITH(ExchangeMap(k, MappingRequest{cells, pts, false, false}),
                    Catch::Equals("projection distributes forces (extensive fields) to the interface segment "
                                  "(eq. 6); fem/interface -> pd/embedded is not extensive: use cell-interpolation "
                                  "(eq. 9)"));
  MeshData other = points("pd/other", 5);
  CHECK_THROWS_WITH(ExchangeMap(k, MappingRequest{pts, other, true, false}),
                    Catch::Equals("projection needs a mesh with hex8 or quad4 cells; pd/other has points only"));
  ExchangeMap f(k, MappingRequest{pts, cells, true, false});
  CHECK(f.transposed());
  CHECK(f.sourcePoints() == pts.pointCount());
}

TEST_CASE("nearest needs nothing of the meshes", "[mapping][registry]") {
  const MappingKind& k = floe::orch::mappingKind("nearest");
  CHECK_FALSE(k.needs.extensive_only);
  CHECK_FALSE(k.needs.equal_point_counts);
  CHECK_FALSE(k.needs.adopted_target);
  CHECK(k.needs.column_cells.empty());
  MeshData a = points("a/x", 7), b = points("b/y", 3);
  ExchangeMap u(k, MappingRequest{a, b, false, false}), f(k, MappingRequest{a, b, true, false});
  CHECK(u.sourcePoints() == 7);
  CHECK(u.targetPoints() == 3);
  CHECK(f.sourcePoints() == 7);
  CHECK(f.targetPoints() == 3);
}

TEST_CASE("an adopted target, where a mapping declares it, is checked before the mapping is built",
          "[mapping][registry]") {
  const MappingKind k = adoptingKind();
  MeshData a = points("hull/surface", 4), b = points("pd/hull", 4);
  test_builds = 0;
  CHECK_THROWS_WITH(ExchangeMap(k, MappingRequest{a, b, false, false}),
                    Catch::Equals("test-adopted needs an adopted target mesh (one that receives its source's mesh by "
                                  "SET_MESH); pd/hull is not adopted"));
  CHECK(test_builds == 0);
  ExchangeMap m(k, MappingRequest{a, b, false, true});
  CHECK(test_builds == 1);
  CHECK(m.targetPoints() == 4);
}

TEST_CASE("an exchange applies the consistent matrix, a force its exact transpose", "[mapping][registry]") {
  std::mt19937 rng(12);
  MeshData a = cloud(300, 3, 2, 1, rng), b = cloud(200, 3, 2, 1, rng);
  a.name = "a/x";
  b.name = "b/y";
  const MappingKind& k = floe::orch::mappingKind("nearest");
  // Consistent a -> b: rows are b's points, M = nearest(b, a).
  ExchangeMap u(k, MappingRequest{a, b, false, false});
  Mapping direct = mappings::nearest(b, a);
  std::vector<double> in(3 * a.pointCount()), out(3 * b.pointCount()), want(3 * b.pointCount());
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = std::sin(0.3 * static_cast<double>(i));
  u.apply(in, out, 3);
  direct.apply(in, want, 3);
  CHECK_FALSE(u.transposed());
  CHECK(out == want);
  // A force a -> b: the transpose of the consistent map from b to a, M = nearest(a, b).
  ExchangeMap f(k, MappingRequest{a, b, true, false});
  Mapping back = mappings::nearest(a, b);
  back.applyTranspose(in, want, 3);
  f.apply(in, out, 3);
  CHECK(f.transposed());
  CHECK(out == want);
  double sent = 0, received = 0;
  for (std::size_t i = 0; i < in.size(); i += 3) sent += in[i];
  for (std::size_t i = 0; i < out.size(); i += 3) received += out[i];
  CHECK(received == Approx(sent).margin(1e-12));
}
