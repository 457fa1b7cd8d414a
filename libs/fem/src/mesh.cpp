#include "floe/fem/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include "floe/cells.hpp"
#include "floe/vec3.hpp"

namespace floe::fem {

Mesh buildBoxMesh(ElementType type, const std::vector<Box>& boxes) {
  if (boxes.empty()) throw std::runtime_error("mesh: no boxes");
  Mesh m;
  m.type = type;
  m.dim = type == ElementType::Hex8 ? 3 : 2;
  m.nodes_per_element = cells::nodeCount(cellType(type));
  double min_edge = std::numeric_limits<double>::infinity();
  for (const Box& b : boxes)
    for (int a = 0; a < m.dim; ++a) min_edge = std::min(min_edge, b.size[a] / b.divisions[a]);
  m.min_edge = min_edge;
  const double tol = 1e-6 * min_edge;
  std::map<std::tuple<long long, long long, long long>, std::int64_t> index;
  auto node = [&](double x, double y, double z) {
    auto key = std::make_tuple(std::llround(x / tol), std::llround(y / tol), std::llround(z / tol));
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const std::int64_t id = static_cast<std::int64_t>(m.x.size() / 3);
    m.x.insert(m.x.end(), {x, y, z});
    index.emplace(key, id);
    return id;
  };
  for (const Box& b : boxes) {
    const int nx = b.divisions[0], ny = b.divisions[1], nz = m.dim == 3 ? b.divisions[2] : 0;
    std::vector<std::int64_t> ids(std::size_t(nx + 1) * (ny + 1) * (nz + 1));
    auto at = [&](int i, int j, int k) -> std::int64_t& {
      return ids[(std::size_t(k) * (ny + 1) + j) * (nx + 1) + i];
    };
    for (int k = 0; k <= nz; ++k)
      for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i)
          at(i, j, k) = node(b.origin[0] + b.size[0] * i / nx, b.origin[1] + b.size[1] * j / ny,
                             m.dim == 3 ? b.origin[2] + b.size[2] * k / nz : 0.0);
    if (m.dim == 3) {
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i < nx; ++i)
            m.conn.insert(m.conn.end(), {at(i, j, k), at(i + 1, j, k), at(i + 1, j + 1, k), at(i, j + 1, k),
                                         at(i, j, k + 1), at(i + 1, j, k + 1), at(i + 1, j + 1, k + 1),
                                         at(i, j + 1, k + 1)});
    } else {
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          m.conn.insert(m.conn.end(), {at(i, j, 0), at(i + 1, j, 0), at(i + 1, j + 1, 0), at(i, j + 1, 0)});
    }
  }
  for (int a = 0; a < 3; ++a) {
    m.lo[a] = std::numeric_limits<double>::infinity();
    m.hi[a] = -std::numeric_limits<double>::infinity();
  }
  for (std::size_t n = 0; n < m.nodeCount(); ++n)
    for (int a = 0; a < 3; ++a) {
      m.lo[a] = std::min(m.lo[a], m.x[3 * n + a]);
      m.hi[a] = std::max(m.hi[a], m.x[3 * n + a]);
    }
  return m;
}

Selection parseSelection(const Params& p, bool required) {
  Selection s;
  if (p.has("face")) {
    const std::string f = p.choice("face", {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"});
    s.face_axis = f[0] - 'x';
    s.face_max = f.substr(1) == "max";
  }
  if (p.has("box")) {
    const AxisBox b = readAxisBox(p.child("box"), 3);
    s.box_min = b.min;
    s.box_max = b.max;
    s.has_box = true;
  }
  s.all = p.boolean("all", false);
  if (required && s.empty()) p.fail("", "needs a selection: face: xmin|..|zmax, box: {min, max} or all: true");
  return s;
}

bool onSelectionFace(const Mesh& m, const Selection& s, const double* x) {
  if (s.face_axis < 0) return true;
  const double plane = s.face_max ? m.hi[s.face_axis] : m.lo[s.face_axis];
  return std::abs(x[s.face_axis] - plane) <= m.tolerance();
}

bool inSelectionBox(const Mesh& m, const Selection& s, const double* x) {
  if (!s.has_box) return true;
  const double tol = m.tolerance();
  for (int a = 0; a < 3; ++a)
    if (x[a] < s.box_min[a] - tol || x[a] > s.box_max[a] + tol) return false;
  return true;
}


std::vector<std::int64_t> selectNodes(const Mesh& m, const Selection& s) {
  std::vector<std::int64_t> out;
  if (s.empty()) return out;
  if (s.face_axis >= m.dim) throw std::runtime_error("face selection along z in a 2D mesh");
  for (std::size_t n = 0; n < m.nodeCount(); ++n) {
    const double* x = &m.x[3 * n];
    if (onSelectionFace(m, s, x) && inSelectionBox(m, s, x)) out.push_back(static_cast<std::int64_t>(n));
  }
  return out;
}

std::vector<std::int64_t> selectElements(const Mesh& m, const Selection& s) {
  std::vector<std::int64_t> out;
  if (s.empty()) return out;
  const int npe = m.nodes_per_element;
  for (std::size_t e = 0; e < m.elementCount(); ++e) {
    double c[3] = {0, 0, 0};
    bool touches_face = s.face_axis < 0;
    for (int i = 0; i < npe; ++i) {
      const double* x = &m.x[3 * m.conn[e * npe + i]];
      for (int a = 0; a < 3; ++a) c[a] += x[a] / npe;
      if (s.face_axis >= 0 && onSelectionFace(m, s, x)) touches_face = true;
    }
    if (touches_face && inSelectionBox(m, s, c)) out.push_back(static_cast<std::int64_t>(e));
  }
  return out;
}

std::vector<double> faceNodeAreas(const Mesh& m, const Selection& s, double thickness) {
  if (s.face_axis < 0) throw std::runtime_error("a surface load or foundation needs a face");
  if (s.face_axis >= m.dim) throw std::runtime_error("face selection along z in a 2D mesh");
  std::vector<double> area(m.nodeCount(), 0.0);
  const int npe = m.nodes_per_element;
  const double g = 1.0 / std::sqrt(3.0);
  // The faces of the reference cell (floe/cells.hpp). A face of a hex8 is a quad4 in its own
  // right, a face of a quad4 a 2-node edge. For a node of a box mesh only one face of each
  // element lies on the selection's plane, so the order of the faces does not matter here.
  const cells::Reference& ref = cells::reference(m.dim == 3 ? cells::CellType::Hex8 : cells::CellType::Quad4);
  for (std::size_t e = 0; e < m.elementCount(); ++e) {
    const std::int64_t* en = &m.conn[e * npe];
    if (m.dim == 3) {
      for (int fi = 0; fi < ref.faces; ++fi) {
        const auto& f = ref.face[fi].node;
        const double* p[4];
        double c[3] = {0, 0, 0};
        bool on = true;
        for (int i = 0; i < 4; ++i) {
          p[i] = &m.x[3 * en[f[i]]];
          on = on && onSelectionFace(m, s, p[i]);
          for (int a = 0; a < 3; ++a) c[a] += p[i][a] / 4;
        }
        if (!on || !inSelectionBox(m, s, c)) continue;
        // Bilinear face, 2x2 Gauss points: area_i = integral N_i |x_s x x_t| ds dt.
        for (int q = 0; q < 4; ++q) {
          const double st[3] = {q & 1 ? g : -g, q & 2 ? g : -g, 0};
          double N[cells::kMaxNodes], dN[cells::kMaxNodes][3];
          cells::shape(cells::CellType::Quad4, st, N, dN);
          Vec3 xs = Vec3::Zero(), xt = Vec3::Zero();
          for (int i = 0; i < 4; ++i)
            for (int a = 0; a < 3; ++a) {
              xs[a] += dN[i][0] * p[i][a];
              xt[a] += dN[i][1] * p[i][a];
            }
          const double dA = xs.cross(xt).norm();
          for (int i = 0; i < 4; ++i) area[en[f[i]]] += N[i] * dA;
        }
      }
    } else {
      for (int fi = 0; fi < ref.faces; ++fi) {
        const auto& ed = ref.face[fi].node;
        const double* a = &m.x[3 * en[ed[0]]];
        const double* b = &m.x[3 * en[ed[1]]];
        const double c[3] = {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, 0};
        if (!onSelectionFace(m, s, a) || !onSelectionFace(m, s, b) || !inSelectionBox(m, s, c)) continue;
        const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
        area[en[ed[0]]] += 0.5 * len * thickness;
        area[en[ed[1]]] += 0.5 * len * thickness;
      }
    }
  }
  return area;
}

}  // namespace floe::fem
