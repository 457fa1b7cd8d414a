#include "mapping.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace floe::orch {

using cells::CellType;

namespace {

// A uniform bucket grid over a bounding box.
struct Grid {
  double lo[3], h[3];
  int n[3];
  std::vector<std::vector<std::uint32_t>> buckets;

  Grid(const double* bmin, const double* bmax, std::size_t items) {
    double cells = std::max<double>(1.0, std::cbrt(static_cast<double>(items)));
    for (int d = 0; d < 3; ++d) {
      double ext = std::max(bmax[d] - bmin[d], 1e-300);
      n[d] = std::max(1, std::min(256, static_cast<int>(cells)));
      lo[d] = bmin[d];
      h[d] = ext / n[d];
      if (bmax[d] - bmin[d] <= 0) n[d] = 1;
    }
    buckets.resize(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  }
  int cell(int d, double x) const {
    int i = static_cast<int>(std::floor((x - lo[d]) / h[d]));
    return std::clamp(i, 0, n[d] - 1);
  }
  std::size_t flat(int i, int j, int k) const { return (static_cast<std::size_t>(k) * n[1] + j) * n[0] + i; }
};

void bbox(const std::vector<double>& p, double* bmin, double* bmax) {
  for (int d = 0; d < 3; ++d) {
    bmin[d] = std::numeric_limits<double>::infinity();
    bmax[d] = -std::numeric_limits<double>::infinity();
  }
  for (std::size_t i = 0; i < p.size(); i += 3)
    for (int d = 0; d < 3; ++d) {
      bmin[d] = std::min(bmin[d], p[i + d]);
      bmax[d] = std::max(bmax[d], p[i + d]);
    }
}

std::string pointStr(const double* p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return s.str();
}

}  // namespace

Mapping Mapping::identity(std::size_t n) {
  Mapping m;
  m.cols_ = n;
  m.offsets_.resize(n + 1);
  m.index_.resize(n);
  m.weight_.assign(n, 1.0);
  for (std::size_t i = 0; i <= n; ++i) m.offsets_[i] = static_cast<std::uint32_t>(i);
  for (std::size_t i = 0; i < n; ++i) m.index_[i] = static_cast<std::uint32_t>(i);
  return m;
}

Mapping Mapping::nearest(const MeshData& rows, const MeshData& cols) {
  Mapping m;
  std::size_t nr = rows.pointCount(), nc = cols.pointCount();
  m.cols_ = nc;
  m.offsets_.resize(nr + 1, 0);
  if (nr > 0 && nc == 0)
    throw std::runtime_error("nearest mapping onto " + rows.name + ": mesh " + cols.name + " has no points");
  double bmin[3], bmax[3];
  bbox(cols.points, bmin, bmax);
  Grid g(bmin, bmax, nc);
  for (std::size_t j = 0; j < nc; ++j) {
    const double* p = &cols.points[3 * j];
    g.buckets[g.flat(g.cell(0, p[0]), g.cell(1, p[1]), g.cell(2, p[2]))].push_back(static_cast<std::uint32_t>(j));
  }
  for (std::size_t i = 0; i < nr; ++i) {
    const double* p = &rows.points[3 * i];
    int c[3] = {g.cell(0, p[0]), g.cell(1, p[1]), g.cell(2, p[2])};
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t best_j = 0;
    int maxr = std::max({g.n[0], g.n[1], g.n[2]});
    for (int r = 0; r <= maxr; ++r) {
      for (int k = c[2] - r; k <= c[2] + r; ++k)
        for (int jj = c[1] - r; jj <= c[1] + r; ++jj)
          for (int ii = c[0] - r; ii <= c[0] + r; ++ii) {
            if (ii < 0 || jj < 0 || k < 0 || ii >= g.n[0] || jj >= g.n[1] || k >= g.n[2]) continue;
            if (std::max({std::abs(ii - c[0]), std::abs(jj - c[1]), std::abs(k - c[2])}) != r) continue;
            for (std::uint32_t j : g.buckets[g.flat(ii, jj, k)]) {
              const double* q = &cols.points[3 * j];
              double d = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
              if (d < best || (d == best && j < best_j)) {
                best = d;
                best_j = j;
              }
            }
          }
      // Anything in ring r+1 is at least r * min(h) away.
      double hmin = std::min({g.h[0], g.h[1], g.h[2]});
      if (best < std::numeric_limits<double>::infinity() && r * hmin >= std::sqrt(best)) break;
    }
    m.index_.push_back(best_j);
    m.weight_.push_back(1.0);
    m.offsets_[i + 1] = static_cast<std::uint32_t>(m.index_.size());
  }
  return m;
}

namespace {

struct Located {
  CellType type = CellType::Point;
  int nodes_per_cell = 0;
  std::vector<std::uint32_t> cell;        // host cell of each row point
  std::vector<std::array<double, 3>> xi;  // its natural coordinates there
};

// The host cell and natural coordinates of every row point in the cells of `cols`.
// `what` names the mapping in the messages. Throws naming the first point outside every cell.
Located locate(const MeshData& rows, const MeshData& cols, const char* what) {
  const CellType type = cols.cellType();
  if (type != CellType::Hex8 && type != CellType::Quad4)
    throw std::runtime_error(std::string(what) + " needs a mesh with hex8 or quad4 cells; " + cols.name + " has " +
                             (cols.cell_type.empty() ? std::string("points only") : cols.cell_type));
  const int k = cells::nodeCount(type);
  const bool hex = type == CellType::Hex8;
  std::size_t ncell = cols.cells.size() / k, nr = rows.pointCount();
  for (std::int64_t id : cols.cells)
    if (id < 0 || static_cast<std::size_t>(id) >= cols.pointCount())
      throw std::runtime_error("mesh " + cols.name + ": cell node index " + std::to_string(id) + " out of range");
  Located L;
  L.type = type;
  L.nodes_per_cell = k;
  L.cell.assign(nr, 0);
  L.xi.assign(nr, {0, 0, 0});
  if (nr == 0) return L;
  if (ncell == 0)
    throw std::runtime_error(std::string(what) + " onto " + rows.name + ": mesh " + cols.name + " has no cells but " +
                             rows.name + " has " + std::to_string(nr) + " points");

  // Bucket the cells by their bounding boxes.
  double bmin[3], bmax[3];
  bbox(cols.points, bmin, bmax);
  Grid g(bmin, bmax, ncell);
  std::vector<double> cmin(3 * ncell), cmax(3 * ncell);
  double size = 0;
  for (std::size_t c = 0; c < ncell; ++c) {
    for (int d = 0; d < 3; ++d) {
      cmin[3 * c + d] = std::numeric_limits<double>::infinity();
      cmax[3 * c + d] = -std::numeric_limits<double>::infinity();
    }
    for (int a = 0; a < k; ++a) {
      const double* p = &cols.points[3 * cols.cells[c * k + a]];
      for (int d = 0; d < 3; ++d) {
        cmin[3 * c + d] = std::min(cmin[3 * c + d], p[d]);
        cmax[3 * c + d] = std::max(cmax[3 * c + d], p[d]);
      }
    }
    for (int d = 0; d < 3; ++d) size = std::max(size, cmax[3 * c + d] - cmin[3 * c + d]);
    int lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      lo[d] = g.cell(d, cmin[3 * c + d]);
      hi[d] = g.cell(d, cmax[3 * c + d]);
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x) g.buckets[g.flat(x, y, z)].push_back(static_cast<std::uint32_t>(c));
  }
  const double tol = 1e-9 * size;
  const double xi_tol = 1e-9;

  std::size_t outside = 0;
  std::string first_outside;
  for (std::size_t i = 0; i < nr; ++i) {
    const double* p = &rows.points[3 * i];
    bool found = false;
    bool in_box = true;
    for (int d = 0; d < 3; ++d) in_box &= p[d] >= bmin[d] - tol && p[d] <= bmax[d] + tol;
    if (in_box) {
      const auto& cand = g.buckets[g.flat(g.cell(0, p[0]), g.cell(1, p[1]), g.cell(2, p[2]))];
      for (std::uint32_t c : cand) {
        bool inside = true;
        int dims = hex ? 3 : 2;
        for (int d = 0; d < dims; ++d) inside &= p[d] >= cmin[3 * c + d] - tol && p[d] <= cmax[3 * c + d] + tol;
        if (!inside) continue;
        // Newton iteration for the natural coordinates of p in cell c.
        double xi[3] = {0, 0, 0};
        double n[cells::kMaxNodes], dn[cells::kMaxNodes][3];
        bool converged = false;
        for (int it = 0; it < 30; ++it) {
          double x[3] = {0, 0, 0};
          Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
          cells::shape(type, xi, n, dn);
          if (hex) {
            for (int a = 0; a < 8; ++a) {
              const double* q = &cols.points[3 * cols.cells[c * 8 + a]];
              for (int d = 0; d < 3; ++d) {
                x[d] += n[a] * q[d];
                for (int e = 0; e < 3; ++e) J(d, e) += dn[a][e] * q[d];
              }
            }
          } else {
            J(2, 2) = 1;
            for (int a = 0; a < 4; ++a) {
              const double* q = &cols.points[3 * cols.cells[c * 4 + a]];
              for (int d = 0; d < 2; ++d) {
                x[d] += n[a] * q[d];
                for (int e = 0; e < 2; ++e) J(d, e) += dn[a][e] * q[d];
              }
            }
            x[2] = p[2];
          }
          Eigen::Vector3d r(x[0] - p[0], x[1] - p[1], x[2] - p[2]);
          Eigen::Vector3d dxi = J.partialPivLu().solve(r);
          for (int d = 0; d < 3; ++d) xi[d] -= dxi[d];
          if (!hex) xi[2] = 0;
          if (dxi.norm() < 1e-13) {
            converged = true;
            break;
          }
        }
        if (!converged) continue;
        int dims2 = hex ? 3 : 2;
        bool within = true;
        for (int d = 0; d < dims2; ++d) within &= std::abs(xi[d]) <= 1 + xi_tol;
        if (!within) continue;
        L.cell[i] = c;
        for (int d = 0; d < 3; ++d) L.xi[i][d] = xi[d];
        found = true;
        break;
      }
    }
    if (!found) {
      if (outside++ == 0) first_outside = pointStr(p);
    }
  }
  if (outside)
    throw std::runtime_error(std::to_string(outside) + " of " + std::to_string(nr) + " points of " + rows.name +
                             " lie in no cell of " + cols.name + " (the first at " + first_outside + ")");
  return L;
}

}  // namespace

Mapping Mapping::cellInterpolation(const MeshData& rows, const MeshData& cols) {
  Located L = locate(rows, cols, "cell-interpolation");
  const int k = L.nodes_per_cell;
  const std::size_t nr = rows.pointCount();
  Mapping m;
  m.cols_ = cols.pointCount();
  m.offsets_.resize(nr + 1, 0);
  double n[cells::kMaxNodes];
  for (std::size_t i = 0; i < nr; ++i) {
    cells::shape(L.type, L.xi[i].data(), n);
    for (int a = 0; a < k; ++a) {
      m.index_.push_back(static_cast<std::uint32_t>(cols.cells[L.cell[i] * k + a]));
      m.weight_.push_back(n[a]);
    }
    m.offsets_[i + 1] = static_cast<std::uint32_t>(m.index_.size());
  }
  return m;
}

std::vector<std::vector<std::int64_t>> Mapping::interfaceSegment(const MeshData& rows, const MeshData& cols) {
  Located L = locate(rows, cols, "projection");
  const int k = L.nodes_per_cell;
  // The faces of floe/cells.hpp: face 2d is the side xi_d = -1, face 2d + 1 the side xi_d = +1.
  const cells::Reference& ref = cells::reference(L.type);
  const int nfaces = ref.faces;
  const std::size_t ncell = cols.cells.size() / k;
  auto faceNodes = [&](std::size_t c, int f) {
    const cells::Face& face = ref.face[f];
    std::vector<std::int64_t> v(face.nodes);
    for (int a = 0; a < face.nodes; ++a) v[a] = cols.cells[c * k + face.node[a]];
    return v;
  };
  auto faceKey = [&](std::size_t c, int f) {
    auto v = faceNodes(c, f);
    std::sort(v.begin(), v.end());
    return v;
  };
  std::map<std::vector<std::int64_t>, std::vector<std::pair<std::size_t, int>>> faces;
  for (std::size_t c = 0; c < ncell; ++c)
    for (int f = 0; f < nfaces; ++f) faces[faceKey(c, f)].push_back({c, f});
  std::vector<std::vector<std::uint32_t>> in_cell(ncell);
  for (std::size_t i = 0; i < L.cell.size(); ++i) in_cell[L.cell[i]].push_back(static_cast<std::uint32_t>(i));

  // A boundary face F of the interface cells (a face of one cell only) is on the segment when
  // the embedded points lie against it: in the column of cells from F straight through to the
  // opposite boundary face (crossing each cell from a face to the opposite one), the gap
  // between F and the nearest point is smaller than the gap at the other end. A free surface
  // (points spread evenly from side to side) and the face towards the FEM interior (the far
  // end of the embedded layers) are not.
  std::vector<std::vector<std::int64_t>> segment;
  for (const auto& [key, owners] : faces) {
    if (owners.size() != 1) continue;
    std::size_t c = owners[0].first;
    int f = owners[0].second;
    double tmin = std::numeric_limits<double>::infinity(), tmax = -tmin;
    std::size_t len = 0;
    for (std::size_t guard = 0; guard <= ncell; ++guard) {
      const int d = cells::faceAxis(f);
      const double s = cells::faceSide(f);  // side of the entry face
      for (std::uint32_t i : in_cell[c]) {
        const double t = static_cast<double>(len) + 0.5 * (1.0 - s * L.xi[i][d]);
        tmin = std::min(tmin, t);
        tmax = std::max(tmax, t);
      }
      ++len;
      const int exit = cells::opposite(f);
      const auto& across = faces.at(faceKey(c, exit));
      if (across.size() < 2) break;
      const auto& next = across[0].first == c ? across[1] : across[0];
      c = next.first;
      f = next.second;
    }
    if (!(tmin <= tmax)) continue;  // no point in this column
    const double gap_here = tmin, gap_far = static_cast<double>(len) - tmax;
    if (gap_here < gap_far - 1e-6) segment.push_back(faceNodes(owners[0].first, owners[0].second));
  }
  if (segment.empty())
    throw std::runtime_error("no interface segment in " + cols.name + ": the points of " + rows.name +
                             " lie against no boundary face of its cells (in every direction they are as far from"
                             " one side of the cells as from the other, e.g. embedded layers that fill the"
                             " interface elements); the segment is the side the embedded layers start from, so"
                             " the interface elements must reach deeper into the FEM than the layers");
  return segment;
}

Mapping Mapping::projection(const MeshData& rows, const MeshData& cols) {
  const auto segment = interfaceSegment(rows, cols);
  const bool hex = cols.cellType() == CellType::Hex8;
  const std::size_t nr = rows.pointCount();
  Mapping m;
  m.cols_ = cols.pointCount();
  m.offsets_.resize(nr + 1, 0);
  // Bounding boxes of the faces, to skip those that cannot be nearer than the best so far.
  std::vector<std::array<double, 6>> fbox(segment.size());
  for (std::size_t f = 0; f < segment.size(); ++f) {
    auto& b = fbox[f];
    b = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
         std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
         -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (std::int64_t id : segment[f])
      for (int d = 0; d < 3; ++d) {
        b[d] = std::min(b[d], cols.points[3 * id + d]);
        b[3 + d] = std::max(b[3 + d], cols.points[3 * id + d]);
      }
  }
  for (std::size_t i = 0; i < nr; ++i) {
    const double* p = &rows.points[3 * i];
    double best = std::numeric_limits<double>::infinity();
    double best_w[cells::kMaxNodes] = {0, 0, 0, 0, 0, 0, 0, 0};
    std::size_t best_f = 0;
    for (std::size_t f = 0; f < segment.size(); ++f) {
      double lb = 0;
      for (int d = 0; d < 3; ++d) {
        const double e = std::max({fbox[f][d] - p[d], p[d] - fbox[f][3 + d], 0.0});
        lb += e * e;
      }
      if (lb > best) continue;
      const double* X[4];
      for (std::size_t a = 0; a < segment[f].size(); ++a) X[a] = &cols.points[3 * segment[f][a]];
      double w[cells::kMaxNodes] = {0, 0, 0, 0, 0, 0, 0, 0}, x[3] = {0, 0, 0};
      if (!hex) {  // edge X0-X1: the closest point, clamped to the edge
        double num = 0, den = 0;
        for (int d = 0; d < 3; ++d) {
          num += (p[d] - X[0][d]) * (X[1][d] - X[0][d]);
          den += (X[1][d] - X[0][d]) * (X[1][d] - X[0][d]);
        }
        const double t = std::clamp(den > 0 ? num / den : 0.0, 0.0, 1.0);
        w[0] = 1 - t;
        w[1] = t;
      } else {  // bilinear face: Gauss-Newton for the closest point, clamped to [-1, 1]^2
        double a[3] = {0, 0, 0}, dn[cells::kMaxNodes][3];
        for (int it = 0; it < 50; ++it) {
          cells::shape(CellType::Quad4, a, w, dn);
          double r[3] = {0, 0, 0}, J[3][2] = {{0, 0}, {0, 0}, {0, 0}};
          for (int q = 0; q < 4; ++q)
            for (int d = 0; d < 3; ++d) {
              r[d] += w[q] * X[q][d];
              J[d][0] += dn[q][0] * X[q][d];
              J[d][1] += dn[q][1] * X[q][d];
            }
          for (int d = 0; d < 3; ++d) r[d] -= p[d];
          double A00 = 0, A01 = 0, A11 = 0, b0 = 0, b1 = 0;
          for (int d = 0; d < 3; ++d) {
            A00 += J[d][0] * J[d][0];
            A01 += J[d][0] * J[d][1];
            A11 += J[d][1] * J[d][1];
            b0 += J[d][0] * r[d];
            b1 += J[d][1] * r[d];
          }
          const double det = A00 * A11 - A01 * A01;
          if (!(std::abs(det) > 0)) break;
          const double da0 = (A11 * b0 - A01 * b1) / det, da1 = (A00 * b1 - A01 * b0) / det;
          const double n0 = std::clamp(a[0] - da0, -1.0, 1.0), n1 = std::clamp(a[1] - da1, -1.0, 1.0);
          const bool done = std::abs(n0 - a[0]) + std::abs(n1 - a[1]) < 1e-14;
          a[0] = n0;
          a[1] = n1;
          if (done) break;
        }
        cells::shape(CellType::Quad4, a, w, dn);
      }
      for (std::size_t q = 0; q < segment[f].size(); ++q)
        for (int d = 0; d < 3; ++d) x[d] += w[q] * X[q][d];
      const double dist = (x[0] - p[0]) * (x[0] - p[0]) + (x[1] - p[1]) * (x[1] - p[1]) + (x[2] - p[2]) * (x[2] - p[2]);
      if (dist < best) {
        best = dist;
        best_f = f;
        std::copy(w, w + cells::kMaxNodes, best_w);
      }
    }
    for (std::size_t q = 0; q < segment[best_f].size(); ++q) {
      m.index_.push_back(static_cast<std::uint32_t>(segment[best_f][q]));
      m.weight_.push_back(best_w[q]);
    }
    m.offsets_[i + 1] = static_cast<std::uint32_t>(m.index_.size());
  }
  return m;
}

void Mapping::apply(std::span<const double> in, std::span<double> out, int c) const {
  std::size_t nr = rows();
  for (std::size_t r = 0; r < nr; ++r) {
    double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (std::uint32_t e = offsets_[r]; e < offsets_[r + 1]; ++e) {
      const double w = weight_[e];
      const double* src = &in[static_cast<std::size_t>(index_[e]) * c];
      for (int d = 0; d < c && d < 8; ++d) acc[d] += w * src[d];
    }
    for (int d = 0; d < c && d < 8; ++d) out[r * c + d] = acc[d];
  }
}

void Mapping::applyTranspose(std::span<const double> in, std::span<double> out, int c) const {
  std::fill(out.begin(), out.end(), 0.0);
  std::size_t nr = rows();
  for (std::size_t r = 0; r < nr; ++r) {
    const double* src = &in[r * c];
    for (std::uint32_t e = offsets_[r]; e < offsets_[r + 1]; ++e) {
      const double w = weight_[e];
      double* dst = &out[static_cast<std::size_t>(index_[e]) * c];
      for (int d = 0; d < c; ++d) dst[d] += w * src[d];
    }
  }
}

}  // namespace floe::orch
