// floe::CellGrid (interfaces/floe/cell_grid.hpp), the one cell grid of the hull contact and the
// mappings: against a brute-force assignment of points and boxes to cells.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "floe/cell_grid.hpp"

using floe::CellGrid;

namespace {
// The cell coordinate written out: floor((x - lo) / h), clamped to [0, n - 1].
int expectedCell(double x, double lo, double h, int n) {
  const double c = std::floor((x - lo) / h);
  return c < 0 ? 0 : c > n - 1 ? n - 1 : static_cast<int>(c);
}
}  // namespace

TEST_CASE("cell grid: geometry, clamping and cell counts") {
  CellGrid g;
  g.setGeometry({-1.0, 0.0, 2.0}, {0.5, 0.25, 1.0}, {4, 8, 0});
  CHECK(g.cellCount() == 32);  // 4 x 8 x 1: a zero count becomes one cell
  CHECK(g.cell(2, 1e9) == 0);
  CHECK(g.cell(0, -1.0) == 0);
  CHECK(g.cell(0, -0.5) == 1);
  CHECK(g.cell(0, -0.5000001) == 0);
  CHECK(g.cell(0, -7.0) == 0);   // below: the first cell
  CHECK(g.cell(0, 100.0) == 3);  // above: the last
  CHECK(g.cell(1, 1.99) == 7);
  CHECK(g.flat(3, 7, 0) == 31);
  CHECK(g.flat(1, 2, 0) == 1 + 4 * 2);
  // floor((hi - lo) / h) + 1 cells, at least one
  CHECK(CellGrid::cellsCovering({0, 0, 0}, {1.0, 0.99, 0}, 0.5) == CellGrid::Extent{3, 2, 1});
  CHECK(CellGrid::cellsCovering({0, 0, 0}, {0, 0, 0}, 0.5) == CellGrid::Extent{1, 1, 1});
}

TEST_CASE("cell grid: points land in their cell, in the order given") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 3.5);  // some points outside the grid's box
  const std::size_t n = 2000;
  std::vector<double> xyz(3 * n);
  for (double& x : xyz) x = u(rng);
  CellGrid g;
  const std::array<double, 3> lo{0, 0, 0}, h{0.4, 0.3, 0.7};
  const CellGrid::Extent ext{5, 7, 3};
  g.setGeometry(lo, h, ext);
  g.build(n, [&](std::size_t q, CellGrid::Extent& a, CellGrid::Extent& b) {
    for (int d = 0; d < 3; ++d) a[d] = b[d] = g.cell(d, xyz[3 * q + d]);
  });
  std::vector<std::vector<std::uint32_t>> expected(g.cellCount());
  for (std::size_t q = 0; q < n; ++q) {
    int c[3];
    for (int d = 0; d < 3; ++d) c[d] = expectedCell(xyz[3 * q + d], lo[d], h[d], ext[d]);
    expected[c[0] + ext[0] * (c[1] + ext[1] * c[2])].push_back(static_cast<std::uint32_t>(q));
    CHECK(g.cellOf(&xyz[3 * q]) == static_cast<std::size_t>(c[0] + ext[0] * (c[1] + ext[1] * c[2])));
  }
  std::size_t total = 0;
  for (std::size_t c = 0; c < g.cellCount(); ++c) {
    const auto items = g.items(c);
    CHECK(std::vector<std::uint32_t>(items.begin(), items.end()) == expected[c]);
    total += items.size();
  }
  CHECK(total == n);
}

TEST_CASE("cell grid: boxes are listed in every cell they cover, under their ids") {
  CellGrid g;
  g.setGeometry({0, 0, 0}, {1, 1, 1}, {4, 3, 2});
  // box q covers cells [a, b] per direction
  const std::vector<std::array<int, 6>> boxes = {{0, 0, 0, 0, 0, 0}, {1, 0, 0, 3, 2, 1}, {2, 1, 1, 2, 1, 1}, {0, 2, 0, 1, 2, 1}};
  const std::vector<std::uint32_t> ids = {40, 41, 42, 43};
  auto range = [&](std::size_t q, CellGrid::Extent& a, CellGrid::Extent& b) {
    for (int d = 0; d < 3; ++d) a[d] = boxes[q][d], b[d] = boxes[q][3 + d];
  };
  for (int rebuild = 0; rebuild < 2; ++rebuild) {  // a second build over the same storage
    g.build(boxes.size(), range, ids.data());
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) {
          std::vector<std::uint32_t> expected;
          for (std::size_t q = 0; q < boxes.size(); ++q)
            if (i >= boxes[q][0] && i <= boxes[q][3] && j >= boxes[q][1] && j <= boxes[q][4] && k >= boxes[q][2] &&
                k <= boxes[q][5])
              expected.push_back(ids[q]);
          const auto items = g.items(g.flat(i, j, k));
          INFO("cell " << i << " " << j << " " << k);
          CHECK(std::vector<std::uint32_t>(items.begin(), items.end()) == expected);
        }
  }
  // Rebuilt smaller: nothing of the first build is left.
  g.setGeometry({0, 0, 0}, {1, 1, 1}, {1, 1, 1});
  g.build(1, range);
  CHECK(g.cellCount() == 1);
  CHECK(std::vector<std::uint32_t>(g.items(0).begin(), g.items(0).end()) == std::vector<std::uint32_t>{0});
}
