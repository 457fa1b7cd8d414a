// Geometry shared by the mappings in this folder: the cell grid (floe/cell_grid.hpp) sized for
// a bounding box, the bounding box of a point list and a point for the messages.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "floe/cell_grid.hpp"

namespace floe::orch::mappings {

// The mappings' grid over a bounding box for `items` items: about cbrt(items) cells per
// direction (1 to 256), one cell across a flat direction.
inline CellGrid boxGrid(const double* bmin, const double* bmax, std::size_t items) {
  const double cells = std::max<double>(1.0, std::cbrt(static_cast<double>(items)));
  std::array<double, 3> lo{}, h{};
  CellGrid::Extent n{};
  for (int d = 0; d < 3; ++d) {
    const double ext = std::max(bmax[d] - bmin[d], 1e-300);
    n[d] = std::max(1, std::min(256, static_cast<int>(cells)));
    lo[d] = bmin[d];
    h[d] = ext / n[d];
    if (bmax[d] - bmin[d] <= 0) n[d] = 1;
  }
  CellGrid g;
  g.setGeometry(lo, h, n);
  return g;
}

inline void bbox(const std::vector<double>& p, double* bmin, double* bmax) {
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

inline std::string pointStr(const double* p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return s.str();
}

}  // namespace floe::orch::mappings
