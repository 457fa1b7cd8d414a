// Short-range forces between PD particles (short_range.hpp).
#include "short_range.hpp"

#include "floe/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace floe::pd {

ShortRangeOptions parseShortRange(const floe::Params& p) {
  ShortRangeOptions o;
  o.on = true;
  o.coefficient = p.number("coefficient", o.coefficient, floe::Range::positive());
  o.distance_factor = p.number("distance_factor", o.distance_factor, floe::Range::closed(0.1, 3.0));
  o.reference_fraction = p.number("reference_fraction", o.reference_fraction, floe::Range::closed(0.0, 0.99));
  o.skin_factor = p.number("skin_factor", o.skin_factor, floe::Range::closed(0.001, 1.0));
  o.max_contacts = static_cast<int>(p.integer("max_contacts", o.max_contacts, 1, 100));
  p.finish();
  return o;
}

namespace {
constexpr std::int64_t kCellBias = std::int64_t(1) << 20;  // 21 bits per cell coordinate
constexpr std::int64_t kCellMax = (std::int64_t(1) << 21) - 1;

std::int64_t cellCoord(double x, double h) {
  const double c = std::floor(x / h);
  if (!(c > -double(kCellBias))) return 0;  // NaN or far below: the edge cell
  if (!(c < double(kCellBias))) return kCellMax;
  return static_cast<std::int64_t>(c) + kCellBias;
}
std::uint64_t cellKey(std::int64_t i, std::int64_t j, std::int64_t k) {
  return (static_cast<std::uint64_t>(i) << 42) | (static_cast<std::uint64_t>(j) << 21) | static_cast<std::uint64_t>(k);
}
}  // namespace

void ShortRange::setup(const Model& m) {
  if (!options.on) return;
  if (m.config().dimension != 3) throw std::runtime_error("pd: short_range needs dimension 3");
  dx_ = m.config().dx;
  delta_ = m.horizon();
  V_ = m.particleVolume();
  c_ = m.micromodulus();
  skin_ = options.skin_factor * dx_;
  cell_ = options.distance_factor * dx_ + skin_;
  sites_.clear();
  for (int d = 0; d < 3; ++d) ref_[d].clear();
  for (std::uint32_t g : m.particleSites()) {
    if (m.embedded(g)) continue;  // embedded points move with the FEM
    sites_.push_back(g);
    const auto x = m.position(g);
    for (int d = 0; d < 3; ++d) ref_[d].push_back(x[d]);
  }
  built_ = false;
}

double ShortRange::stiffnessSum(const Model& m) const {
  if (!options.on) return 0;
  return options.max_contacts * options.coefficient * m.micromodulus() * m.particleVolume() / m.horizon();
}

void ShortRange::rebuild(const Model& m) {
  const auto& u = m.displacement();
  const std::size_t n = sites_.size();
  for (int d = 0; d < 3; ++d) u_build_[d].resize(n);
  keys_.resize(n);
  const double h = cell_;
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t g = sites_[k];
    std::int64_t c[3];
    for (int d = 0; d < 3; ++d) {
      u_build_[d][k] = u[d][g];
      c[d] = cellCoord(ref_[d][k] + u[d][g], h);
    }
    keys_[k] = cellKey(c[0], c[1], c[2]);
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0u);
  std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) {
    return keys_[a] != keys_[b] ? keys_[a] < keys_[b] : a < b;
  });
  std::vector<std::uint64_t> sorted(n);
  for (std::size_t i = 0; i < n; ++i) sorted[i] = keys_[order_[i]];

  const double fr = options.reference_fraction, dmax = options.distance_factor * dx_, skin = skin_;
  const double *bx = u_build_[0].data(), *by = u_build_[1].data(), *bz = u_build_[2].data();
  const double *rx = ref_[0].data(), *ry = ref_[1].data(), *rz = ref_[2].data();
  // Visits the listed neighbours of particle k (27 cells): emit(j, d_ij). The three cells
  // (a, b, ck - 1 .. ck + 1) of a column are consecutive keys (k is the key's lowest field), so
  // one binary search per column finds them: 9 searches instead of 27.
  auto scan = [&](std::size_t k, auto&& emit) {
    const std::uint64_t key = keys_[k];
    const std::int64_t ci = static_cast<std::int64_t>(key >> 42), cj = static_cast<std::int64_t>((key >> 21) & kCellMax),
                       ck = static_cast<std::int64_t>(key & kCellMax);
    const std::int64_t c_lo = std::max<std::int64_t>(ck - 1, 0), c_hi = std::min(ck + 1, kCellMax);
    for (std::int64_t a = ci - 1; a <= ci + 1; ++a)
      for (std::int64_t b = cj - 1; b <= cj + 1; ++b) {
        if (a < 0 || b < 0 || a > kCellMax || b > kCellMax) continue;
        const std::uint64_t q_lo = cellKey(a, b, c_lo), q_hi = cellKey(a, b, c_hi);
        auto lo = std::lower_bound(sorted.begin(), sorted.end(), q_lo);
        for (auto it = lo; it != sorted.end() && *it <= q_hi; ++it) {
          const std::uint32_t j = order_[static_cast<std::size_t>(it - sorted.begin())];
          if (j == k) continue;
          const double xx = rx[k] - rx[j], xy = ry[k] - ry[j], xz = rz[k] - rz[j];
          const double ex = xx + (bx[k] - bx[j]), ey = xy + (by[k] - by[j]), ez = xz + (bz[k] - bz[j]);
          const double dij = std::min(fr * std::sqrt(xx * xx + xy * xy + xz * xz), dmax);
          const double lim = dij + skin;
          if (ex * ex + ey * ey + ez * ez < lim * lim) emit(j, dij);
        }
      }
  };
  start_.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t k = 0; k < n; ++k) {
    std::uint32_t cnt = 0;
    scan(k, [&](std::uint32_t, double) { ++cnt; });
    start_[k + 1] = cnt;
  }
  for (std::size_t k = 0; k < n; ++k) start_[k + 1] += start_[k];
  nbr_.resize(start_[n]);
  dist_.resize(start_[n]);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t k = 0; k < n; ++k) {
    std::uint32_t w = start_[k];
    scan(k, [&](std::uint32_t j, double d) {
      nbr_[w] = j;
      dist_[w] = d;
      ++w;
    });
    // Increasing neighbour order (insertion sort: rows are short): the force sum's order does not
    // depend on the cells' order, hence not on when the list was built.
    for (std::uint32_t a = start_[k] + 1; a < start_[k + 1]; ++a)
      for (std::uint32_t b = a; b > start_[k] && nbr_[b - 1] > nbr_[b]; --b) {
        std::swap(nbr_[b - 1], nbr_[b]);
        std::swap(dist_[b - 1], dist_[b]);
      }
  }
  // The particles with a non-empty list: the force loop visits only these (none in intact ice).
  active_.clear();
  for (std::size_t k = 0; k < n; ++k)
    if (start_[k + 1] > start_[k]) active_.push_back(static_cast<std::uint32_t>(k));
  built_ = true;
}

void ShortRange::apply(const Model& m, std::array<std::vector<double>, 3>& f) {
  if (!options.on) return;
  const auto& u = m.displacement();
  const std::size_t n = sites_.size();
  const std::uint32_t* s = sites_.data();
  const double *ux = u[0].data(), *uy = u[1].data(), *uz = u[2].data();
  const double *rx = ref_[0].data(), *ry = ref_[1].data(), *rz = ref_[2].data();
  bool rebuild_now = !built_;
  if (!rebuild_now) {
    // Displacement since the build (the reference positions cancel).
    const double *bx = u_build_[0].data(), *by = u_build_[1].data(), *bz = u_build_[2].data();
    double moved = 0;
#pragma omp parallel for schedule(static) reduction(max : moved)
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t g = s[k];
      const double a = ux[g] - bx[k], b = uy[g] - by[k], c = uz[g] - bz[k];
      moved = std::max(moved, a * a + b * b + c * c);
    }
    // Not (moved <= ...): a NaN displacement rebuilds too (the module's guards report it).
    rebuild_now = !(moved <= 0.25 * skin_ * skin_);
  }
  if (rebuild_now) rebuild(m);

  const double kc = options.coefficient * c_ * V_ / delta_;  // force density per metre of overlap
  double* F[3] = {f[0].data(), f[1].data(), f[2].data()};
  const std::uint32_t* st = start_.data();
  const std::uint32_t* nb = nbr_.data();
  const double* dd = dist_.data();
  std::int64_t pairs = 0, most = 0;
  double fmax = 0;
  const std::uint32_t* act = active_.data();
  const std::size_t na = active_.size();
#pragma omp parallel for schedule(dynamic, 64) reduction(+ : pairs) reduction(max : fmax, most)
  for (std::size_t q = 0; q < na; ++q) {
    const std::uint32_t k = act[q];
    const std::uint32_t g = s[k];
    const double xi = rx[k] + ux[g], yi = ry[k] + uy[g], zi = rz[k] + uz[g];
    double fx = 0, fy = 0, fz = 0;
    std::int64_t touching = 0;
    for (std::uint32_t e = st[k]; e < st[k + 1]; ++e) {
      const std::uint32_t j = nb[e], gj = s[j];
      const double ex = xi - (rx[j] + ux[gj]), ey = yi - (ry[j] + uy[gj]), ez = zi - (rz[j] + uz[gj]);
      const double r2 = ex * ex + ey * ey + ez * ez, d = dd[e];
      if (!(r2 < d * d) || !(r2 > 0)) continue;
      const double r = std::sqrt(r2);
      const double w = kc * (d - r) / r;  // repulsive, along y_i - y_j
      ++touching;
      fx += w * ex;
      fy += w * ey;
      fz += w * ez;
      if (j > k) {
        ++pairs;
        fmax = std::max(fmax, kc * (d - r) * V_);
      }
    }
    F[0][g] += fx;
    F[1][g] += fy;
    F[2][g] += fz;
    most = std::max(most, touching);
  }
  pairs_ = pairs;
  max_contacts_ = std::max(max_contacts_, most);
  max_pairs_ = std::max(max_pairs_, pairs);
  max_force_ = std::max(max_force_, fmax);
}

void ShortRange::scalars(floe::Scalars& out) const {
  if (options.on) out.set("short_range_pairs", static_cast<double>(pairs_));
}

void ShortRange::results(std::map<std::string, double>& r) const {
  if (!options.on) return;
  r["short_range_max_pairs"] = static_cast<double>(max_pairs_);
  r["short_range_max_pair_force_N"] = max_force_;
  // Most contacts one particle had at once: the stable dt assumed options.max_contacts.
  r["short_range_max_contacts_per_particle"] = static_cast<double>(max_contacts_);
}

void ShortRange::saveState(floe::CheckpointWriter& w) const {
  if (!options.on) return;
  w.integer("short_range_pairs", pairs_);
  w.integer("short_range_max_pairs", max_pairs_);
  w.scalar("short_range_max_pair_force_N", max_force_);
  w.integer("short_range_max_contacts_per_particle", max_contacts_);
}

void ShortRange::restoreState(const floe::CheckpointReader& r) {
  if (!options.on) return;
  // The layout of the positional array written before issue 14.
  const floe::CheckpointLegacy state(r, "short_range_state",
                                     {"short_range_pairs", "short_range_max_pairs", "short_range_max_pair_force_N",
                                      "short_range_max_contacts_per_particle"});
  if (!state.has("short_range_pairs"))
    throw std::runtime_error("pd: checkpoint has no short-range state, this scene has short_range");
  max_contacts_ = state.integer("short_range_max_contacts_per_particle");
  pairs_ = state.integer("short_range_pairs");
  max_pairs_ = state.integer("short_range_max_pairs");
  max_force_ = state.scalar("short_range_max_pair_force_N");
  built_ = false;  // rebuilt at the next step: the forces do not depend on when (header)
}

}  // namespace floe::pd
