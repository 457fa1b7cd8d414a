#include "mappings/projection.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

#include "floe/vec3.hpp"
#include "mappings/cell_interpolation.hpp"

namespace floe::orch::mappings {

using cells::CellType;

std::vector<std::vector<std::int64_t>> interfaceSegment(const MeshData& rows, const MeshData& cols) {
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

Mapping projection(const MeshData& rows, const MeshData& cols) {
  const auto segment = interfaceSegment(rows, cols);
  const bool hex = cols.cellType() == CellType::Hex8;
  const std::size_t nr = rows.pointCount();
  Mapping m(cols.pointCount());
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
        const auto x0 = vec3At(X[0]);
        const Vec3 e = vec3At(X[1]) - x0;
        const double num = (vec3At(p) - x0).dot(e), den = e.squaredNorm();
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
      const double dist = (vec3At(x) - vec3At(p)).squaredNorm();
      if (dist < best) {
        best = dist;
        best_f = f;
        std::copy(w, w + cells::kMaxNodes, best_w);
      }
    }
    std::uint32_t index[cells::kMaxFaceNodes];
    const std::size_t nf = segment[best_f].size();
    for (std::size_t q = 0; q < nf; ++q) index[q] = static_cast<std::uint32_t>(segment[best_f][q]);
    m.addRow({index, nf}, {best_w, nf});
  }
  return m;
}

MappingKind projectionKind() {
  MappingKind k;
  k.name = "projection";
  k.what = "each source force goes to the nearest face of the interface segment (eq. 6 as written)";
  k.needs.extensive_only = true;
  k.needs.extensive_because = "distributes forces (extensive fields) to the interface segment (eq. 6)";
  k.needs.otherwise = "use cell-interpolation (eq. 9)";
  k.needs.column_cells = kLocatedCells;
  k.build = projection;
  return k;
}

}  // namespace floe::orch::mappings
