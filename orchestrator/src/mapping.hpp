// Mappings between coupling meshes (built once, applied every step without allocation).
//
// A Mapping is a sparse matrix M whose rows are the points of one mesh and whose columns are
// the points of another: values_row = M values_col (consistent, for displacements). Its exact
// transpose carries extensive data (forces) back: f_col = M^T f_row, which preserves the total
// force and the virtual work (f_col . u_col = f_row . (M u_col)) because every row of M sums
// to one.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "floe/cells.hpp"

namespace floe::orch {

struct MeshData {
  std::string name;                 // "fem/interface"
  std::vector<double> points;       // 3 per point
  std::string cell_type;            // a floe/cells.hpp name: "" (points only), "tri3", "quad4", "hex8"
  std::vector<std::int64_t> cells;  // node indices (VTK order)
  std::size_t pointCount() const { return points.size() / 3; }
  // Throws std::runtime_error naming the mesh for an unknown cell type.
  cells::CellType cellType() const { return cells::parseName(cell_type, "mesh " + name); }
  int nodesPerCell() const { return cells::nodeCount(cellType()); }
};

class Mapping {
 public:
  // rows == cols, the unit matrix.
  static Mapping identity(std::size_t n);
  // Each row point takes the value of the nearest column point.
  static Mapping nearest(const MeshData& rows, const MeshData& cols);
  // Each row point takes the shape-function interpolation (eq. 9) of the column mesh's cell
  // that contains it. Throws std::runtime_error naming the first point outside every cell.
  static Mapping cellInterpolation(const MeshData& rows, const MeshData& cols);
  // The paper's eq. 6 as written: each row point (embedded PD point) is projected onto the
  // nearest face of the interface segment (edge for quad4) and takes that face's shape
  // functions at the projection, N_i(xi', eta', psi'); nodes off the segment get nothing.
  // Rows sum to one, so the transpose preserves the total force, but not the virtual work
  // (nor the moment) of the embedded points' forces. Meant for forces (applyTranspose).
  // Throws like cellInterpolation for points outside every cell, and if no segment is found.
  static Mapping projection(const MeshData& rows, const MeshData& cols);
  // The interface segment of projection(): the boundary faces of the cells of `cols` (faces of
  // one cell only) that the row points lie against (see mapping.cpp), as node lists in the
  // order of floe/cells.hpp's faces (4 for a hex8 face, 2 for a quad4 edge).
  static std::vector<std::vector<std::int64_t>> interfaceSegment(const MeshData& rows, const MeshData& cols);

  std::size_t rows() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::size_t cols() const { return cols_; }
  // out (rows x c) = M in (cols x c)
  void apply(std::span<const double> in, std::span<double> out, int components) const;
  // out (cols x c) = M^T in (rows x c)
  void applyTranspose(std::span<const double> in, std::span<double> out, int components) const;

 private:
  std::size_t cols_ = 0;
  std::vector<std::uint32_t> offsets_;  // CSR
  std::vector<std::uint32_t> index_;
  std::vector<double> weight_;
};

}  // namespace floe::orch
