#include "mappings/cell_interpolation.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mappings/grid.hpp"

namespace floe::orch::mappings {

using cells::CellType;

Located locate(const MeshData& rows, const MeshData& cols, const std::string& what) {
  requireCells(what, kInterpolatedCells, cols);
  const CellType type = cols.cellType();
  const int k = cells::nodeCount(type);
  const bool hex = type == CellType::Hex8 || type == CellType::Hex27;
  // The geometry: a hex27 is located by its 8 corners (hex8's shape functions).
  const CellType geometry = hex ? CellType::Hex8 : type;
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
  CellGrid g = boxGrid(bmin, bmax, ncell);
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
  }
  g.build(ncell, [&](std::size_t c, CellGrid::Extent& lo, CellGrid::Extent& hi) {
    for (int d = 0; d < 3; ++d) {
      lo[d] = g.cell(d, cmin[3 * c + d]);
      hi[d] = g.cell(d, cmax[3 * c + d]);
    }
  });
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
      for (const std::uint32_t c : g.items(g.cellOf(p))) {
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
          cells::shape(geometry, xi, n, dn);
          if (hex) {
            for (int a = 0; a < 8; ++a) {
              const double* q = &cols.points[3 * cols.cells[c * k + a]];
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

Mapping cellInterpolation(const MeshData& rows, const MeshData& cols) {
  Located L = locate(rows, cols, "cell-interpolation");
  const int k = L.nodes_per_cell;
  const std::size_t nr = rows.pointCount();
  Mapping m(cols.pointCount());
  double n[cells::kMaxNodes];
  std::uint32_t index[cells::kMaxNodes];
  for (std::size_t i = 0; i < nr; ++i) {
    cells::shape(L.type, L.xi[i].data(), n);
    for (int a = 0; a < k; ++a) index[a] = static_cast<std::uint32_t>(cols.cells[L.cell[i] * k + a]);
    m.addRow({index, static_cast<std::size_t>(k)}, {n, static_cast<std::size_t>(k)});
  }
  return m;
}

MappingKind cellInterpolationKind() {
  MappingKind k;
  k.name = "cell-interpolation";
  k.what = "each target point takes the shape-function interpolation (eq. 9) of the source cell that holds it";
  k.needs.column_cells = kInterpolatedCells;
  k.build = cellInterpolation;
  return k;
}

}  // namespace floe::orch::mappings
