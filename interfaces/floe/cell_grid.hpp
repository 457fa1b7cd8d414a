// A uniform grid of cells over a box, with the items of each cell in compressed rows (CSR): the
// one spatial grid of the hull contact (particles by reference position, triangles per step) and
// of the cell-interpolation mapping (cells by bounding box). Header-only and inline: the contact
// loop keeps the lookups in its body.
//
// Items are listed in each cell in the order they were given, as a counting sort leaves them, so
// that every search visits candidates in the same order however the grid was sized. Its storage
// is reused from one build to the next: rebuilding it each step allocates nothing once it has
// grown to its largest size.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace floe {

class CellGrid {
 public:
  // The cell counts along x, y, z.
  using Extent = std::array<int, 3>;

  // Cells of size h[d] from lo[d], n[d] of them per direction (each at least 1).
  void setGeometry(const std::array<double, 3>& lo, const std::array<double, 3>& h, const Extent& n) {
    lo_ = lo;
    h_ = h;
    for (int d = 0; d < 3; ++d) n_[d] = std::max(1, n[d]);
  }

  // Cells of size h covering [lo, hi]: floor((hi - lo) / h) + 1 per direction.
  static Extent cellsCovering(const std::array<double, 3>& lo, const std::array<double, 3>& hi, double h) {
    Extent n{};
    for (int d = 0; d < 3; ++d) n[d] = std::max(1, static_cast<int>(std::floor((hi[d] - lo[d]) / h)) + 1);
    return n;
  }

  // The cell coordinate of x along d, clamped to the grid: points outside fall in its edge cells.
  int cell(int d, double x) const { return std::clamp(static_cast<int>(std::floor((x - lo_[d]) / h_[d])), 0, n_[d] - 1); }
  std::size_t flat(int i, int j, int k) const {
    return i + static_cast<std::size_t>(n_[0]) * (j + static_cast<std::size_t>(n_[1]) * k);
  }
  std::size_t cellOf(const double* x) const { return flat(cell(0, x[0]), cell(1, x[1]), cell(2, x[2])); }

  // Fills the grid with items 0 .. count-1; range(q, a, b) sets the cell coordinates a[d] <= b[d]
  // that item q occupies (a == b for a point). ids, where given, is what the grid lists for item
  // q (ids[q]) instead of q.
  template <class Range>
  void build(std::size_t count, Range&& range, const std::uint32_t* ids = nullptr) {
    const std::size_t cells = cellCount();
    start_.assign(cells + 1, 0);
    Extent a{}, b{};
    for (std::size_t q = 0; q < count; ++q) {
      range(q, a, b);
      forCells(a, b, [&](std::size_t id) { ++start_[id + 1]; });
    }
    for (std::size_t i = 0; i < cells; ++i) start_[i + 1] += start_[i];
    items_.resize(start_[cells]);
    fill_.assign(start_.begin(), start_.end() - 1);
    for (std::size_t q = 0; q < count; ++q) {
      range(q, a, b);
      const auto item = ids ? ids[q] : static_cast<std::uint32_t>(q);
      forCells(a, b, [&](std::size_t id) { items_[fill_[id]++] = item; });
    }
  }

  std::span<const std::uint32_t> items(std::size_t flat_cell) const {
    return {items_.data() + start_[flat_cell], items_.data() + start_[flat_cell + 1]};
  }
  std::size_t cellCount() const { return static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]; }
  double size(int d) const { return h_[d]; }

 private:
  template <class F>
  void forCells(const Extent& a, const Extent& b, F&& f) const {
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i) f(flat(i, j, k));
  }

  std::array<double, 3> lo_{0, 0, 0}, h_{1, 1, 1};
  Extent n_{1, 1, 1};
  std::vector<std::uint32_t> start_{0, 0}, items_, fill_;
};

}  // namespace floe
