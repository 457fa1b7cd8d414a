#include "mappings/nearest.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <nanoflann.hpp>

namespace floe::orch::mappings {

namespace {
// The column points as nanoflann's dataset (flat x y z).
struct PointCloud {
  const std::vector<double>& xyz;
  std::size_t kdtree_get_point_count() const { return xyz.size() / 3; }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return xyz[3 * i + d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud, 3,
                                                 std::uint32_t>;

// nanoflann's result set for the one nearest point, ties to the lower index. worstDist is a
// little above the best distance so that the tree also visits the leaves and branches that hold
// a point at exactly that distance (its leaf test and its branch bound are strict or rounded);
// addPoint alone decides which point wins.
class NearestLowestIndex {
 public:
  bool addPoint(double dist, std::uint32_t index) {
    if (dist < best_ || (dist == best_ && index < index_)) {
      best_ = dist;
      index_ = index;
    }
    return true;
  }
  double worstDist() const {
    return best_ == std::numeric_limits<double>::infinity() ? best_
                                                           : best_ * (1 + 1e-9) + std::numeric_limits<double>::denorm_min();
  }
  bool full() const { return index_ != kNone; }
  std::size_t size() const { return full() ? 1 : 0; }
  std::uint32_t index() const { return index_; }

 private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  double best_ = std::numeric_limits<double>::infinity();
  std::uint32_t index_ = kNone;
};
}  // namespace

Mapping nearest(const MeshData& rows, const MeshData& cols) {
  std::size_t nr = rows.pointCount(), nc = cols.pointCount();
  Mapping m(nc);
  if (nr > 0 && nc == 0)
    throw std::runtime_error("nearest mapping onto " + rows.name + ": mesh " + cols.name + " has no points");
  if (nr == 0) return m;
  if (nc >= std::numeric_limits<std::uint32_t>::max())
    throw std::runtime_error("nearest mapping: mesh " + cols.name + " has more than 2^32 - 1 points");
  const PointCloud cloud{cols.points};
  const Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  for (std::size_t i = 0; i < nr; ++i) {
    NearestLowestIndex best;
    tree.findNeighbors(best, &rows.points[3 * i], nanoflann::SearchParams());
    m.addRow(best.index(), 1.0);
  }
  return m;
}

MappingKind nearestKind() {
  MappingKind k;
  k.name = "nearest";
  k.what = "each target point takes the value of the nearest source point";
  k.build = nearest;
  return k;
}

}  // namespace floe::orch::mappings
