#include "pd_model.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "floe/checkpoint.hpp"
#include "floe/vec3.hpp"

namespace floe::pd {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-9;  // relative to dx, for "on the box boundary"
}  // namespace

BondLaw bondLaw(const Config& cfg) {
  return BondLaw::make(cfg.dimension, cfg.youngs_modulus, cfg.poissons_ratio, cfg.thickness, cfg.horizon_factor * cfg.dx,
                       cfg.critical_stretch, cfg.compressive_factor, cfg.compressive_strength);
}

// ---------------------------------------------------------------------------------------------
void Model::build(const Config& cfg) {
  cfg_ = cfg;
  dim_ = cfg.dimension;
  if (dim_ != 2 && dim_ != 3) throw std::invalid_argument("dimension must be 2 or 3");
  if (!(cfg.dx > 0)) throw std::invalid_argument("dx must be > 0");
  if (!(cfg.horizon_factor >= 1.0)) throw std::invalid_argument("horizon_factor must be >= 1");
  if (dim_ == 2 && !(cfg.thickness > 0)) throw std::invalid_argument("thickness must be > 0 in 2D");
  if (!(cfg.youngs_modulus > 0) || !(cfg.density > 0))
    throw std::invalid_argument("youngs_modulus and density must be > 0");
  if (cfg.regions.empty() && cfg.embedded.empty()) throw std::invalid_argument("no particle regions");
  dx_ = cfg.dx;
  delta_ = cfg.horizon_factor * dx_;
  volume_ = dim_ == 3 ? dx_ * dx_ * dx_ : dx_ * dx_ * cfg.thickness;
  law_ = bondLaw(cfg);

  buildLattice(cfg);
  buildStencil(cfg);
  // Sites: the lattice without padding (a neighbour outside the lattice or across a row end is
  // never bonded: neighbour() checks the lattice indices), plus `slack_` = P sites before and
  // after it. The kernel visits offset k of a row only where some particle of the row has that
  // bond, i.e. the neighbour line exists; the other particles of the row then address that line
  // shifted by at most P sites along x, so P sites of slack keep every access in memory (the
  // slack and the row overhangs are never bonded; the slack stays at u = 0).
  slack_ = static_cast<std::size_t>(pad_);
  sites_ = static_cast<std::size_t>(np_[0]) * np_[1] * np_[2] + 2 * slack_;
  if (sites_ >= (1ull << 32)) throw std::invalid_argument("lattice too large (2^32 sites)");
  if (cfg.partial_volume_moments) matchMoments();
  setBondConstants();

  buildParticles(cfg);
  buildBonds(cfg);
  buildSurfaceCorrection(cfg);
  initializeState(cfg);
}

// The lattice index range covering every box, the padding P and the site counts.
void Model::buildLattice(const Config& cfg) {
  std::array<long, 3> lo{0, 0, 0}, hi{0, 0, 0};
  bool first = true;
  auto cover = [&](const Box& b) {
    for (int d = 0; d < dim_; ++d) {
      const long a = static_cast<long>(std::ceil((b.lo[d] - cfg.origin[d]) / dx_ - 0.5 - kTol));
      const long z = static_cast<long>(std::floor((b.hi[d] - cfg.origin[d]) / dx_ - 0.5 + kTol));
      if (z < a) continue;
      lo[d] = first ? a : std::min(lo[d], a);
      hi[d] = first ? z : std::max(hi[d], z);
    }
    first = false;
  };
  for (const auto& b : cfg.regions) cover(b);
  for (const auto& b : cfg.embedded) cover(b);
  pad_ = static_cast<int>(std::floor(cfg.horizon_factor + kTol));
  for (int d = 0; d < 3; ++d) {
    if (d < dim_) {
      n_[d] = static_cast<int>(hi[d] - lo[d] + 1);
      if (n_[d] <= 0) throw std::invalid_argument("a region holds no lattice site");
      np_[d] = n_[d];
      imin_[d] = static_cast<int>(lo[d]);
    } else {
      n_[d] = 1; np_[d] = 1; imin_[d] = 0;
    }
  }
}

// The stencil: every lattice offset with 0 < |xi| <= delta, in memory order, with its xi, |xi|,
// beta and n_d^2 / 2.
void Model::buildStencil(const Config& cfg) {
  off_.clear(); len_.clear(); beta_.clear(); step_.clear();
  for (int d = 0; d < 3; ++d) { xi_[d].clear(); half_n2_[d].clear(); }
  const int P = pad_;
  const double m2 = cfg.horizon_factor * cfg.horizon_factor * (1.0 + 1e-12);
  for (int c = (dim_ == 3 ? -P : 0); c <= (dim_ == 3 ? P : 0); ++c)
    for (int b = -P; b <= P; ++b)
      for (int a = -P; a <= P; ++a) {
        const double r2 = double(a) * a + double(b) * b + double(c) * c;
        if (r2 == 0 || r2 > m2) continue;
        off_.push_back(a + static_cast<std::int64_t>(np_[0]) * (b + static_cast<std::int64_t>(np_[1]) * c));
        step_.push_back({a, b, c});
        const double L = dx_ * std::sqrt(r2);
        xi_[0].push_back(a * dx_); xi_[1].push_back(b * dx_); xi_[2].push_back(c * dx_);
        len_.push_back(L);
        // Partial volume of the neighbour cell inside the horizon (Madenci & Oterkus).
        const double beta = L <= delta_ - 0.5 * dx_ + kTol * dx_ ? 1.0 : (delta_ + 0.5 * dx_ - L) / dx_;
        beta_.push_back(beta);
        half_n2_[0].push_back(0.5 * a * a / r2);
        half_n2_[1].push_back(0.5 * b * b / r2);
        half_n2_[2].push_back(0.5 * c * c / r2);
      }
  words_ = (stencilSize() + 63) / 64;
}

// Which sites hold a particle (regions minus holes, plus the embedded boxes), the rows (runs of
// particles along x) and the particle order.
void Model::buildParticles(const Config& cfg) {
  exists_.assign(sites_, 0);
  embedded_.assign(sites_, 0);
  const double tol = kTol * dx_;
  for (int iz = 0; iz < (dim_ == 3 ? n_[2] : 1); ++iz)
    for (int iy = 0; iy < n_[1]; ++iy)
      for (int ix = 0; ix < n_[0]; ++ix) {
        const std::size_t g = slack_ + ix + static_cast<std::size_t>(np_[0]) * (iy + static_cast<std::size_t>(np_[1]) * iz);
        const auto x = position(g);
        bool in = false;
        for (const auto& b : cfg.regions) in = in || b.contains(x, tol);
        for (const auto& b : cfg.holes) if (b.contains(x, tol)) in = false;
        bool emb = false;
        for (const auto& b : cfg.embedded) emb = emb || b.contains(x, tol);
        exists_[g] = in || emb;
        embedded_[g] = emb;
      }

  // Rows (runs of existing sites along x) and particle order.
  rows_.clear(); particle_sites_.clear(); embedded_sites_.clear();
  for (std::size_t line = 0; line < static_cast<std::size_t>(np_[1]) * np_[2]; ++line) {
    const std::size_t base = slack_ + line * np_[0];
    int ix = 0;
    while (ix < np_[0]) {
      if (!exists_[base + ix]) { ++ix; continue; }
      int e = ix;
      while (e < np_[0] && exists_[base + e]) ++e;
      rows_.push_back({static_cast<std::uint32_t>(base + ix), static_cast<std::uint32_t>(e - ix)});
      for (int q = ix; q < e; ++q) {
        particle_sites_.push_back(static_cast<std::uint32_t>(base + q));
        if (embedded_[base + q]) embedded_sites_.push_back(static_cast<std::uint32_t>(base + q));
      }
      ix = e;
    }
  }
  n_particles_ = particle_sites_.size();
  if (n_particles_ == 0) throw std::invalid_argument("the regions hold no particle");
}

// The bond masks (the reference family minus the pre-cracks), the kernel's offset groups and the
// offsets with bonds in each row.
void Model::buildBonds(const Config& cfg) {
  const int K = stencilSize();
  // Bonds: reference family (both ends exist, not embedded-embedded), then pre-cracks.
  bits_.assign(static_cast<std::size_t>(words_) * sites_, 0);
  beta_sum0_.assign(sites_, 0.0);
  const bool cracks = !cfg.crack_segments.empty() || !cfg.crack_planes.empty();
  for (std::size_t g : particle_sites_) {
    const auto x = position(g);
    double bs = 0;
    for (int k = 0; k < K; ++k) {
      const std::size_t j = g + off_[k];
      if (!neighbour(g, k) || (embedded_[g] && embedded_[j])) continue;
      bs += beta_[k];
      if (cracks) {
        const std::array<double, 3> y{x[0] + xi_[0][k], x[1] + xi_[1][k], x[2] + xi_[2][k]};
        if (crossesPrecrack(x, y)) continue;
      }
      bits_[static_cast<std::size_t>(k >> 6) * sites_ + g] |= 1ull << (k & 63);
    }
    beta_sum0_[g] = bs;
  }

  // Groups of offsets for the kernel: same neighbour row (xi_y, xi_z), same mask word.
  groups_.clear();
  for (int k = 0; k < K;) {
    int e = k + 1;
    while (e < K && e - k < kMaxGroup && (e >> 6) == (k >> 6) && xi_[1][e] == xi_[1][k] && xi_[2][e] == xi_[2][k]) ++e;
    groups_.push_back({k, e});
    k = e;
  }

  // Offsets with at least one bond per row (bonds only ever break: a superset stays valid).
  row_active_.assign(rows_.size() * words_, 0);
  for (std::size_t r = 0; r < rows_.size(); ++r)
    for (std::uint32_t i = 0; i < rows_[r].length; ++i)
      for (int w = 0; w < words_; ++w) row_active_[r * words_ + w] |= bits_[static_cast<std::size_t>(w) * sites_ + rows_[r].start + i];
}

// The surface-correction factors g_d, and the embedded bonds' weight.
void Model::buildSurfaceCorrection(const Config& cfg) {
  const int K = stencilSize();
  // Surface correction (Madenci & Oterkus energy method): under u_d = eps x_d the bond stretch
  // is eps n_d^2, so W_i(d) = c eps^2/4 * V sum_k beta n_d^4 |xi| over the reference family;
  // the continuum value is c eps^2/4 * T with T = pi delta^4/5 (3D), pi t delta^3/4 (2D).
  // g_d = T / (V sum ...) also absorbs the lattice discretisation error in the interior.
  // A bond's factor is the n_d^2-weighted mean of the two end particles' g_d.
  for (int d = 0; d < 3; ++d) gcorr_[d].clear();
  if (cfg.surface_correction) {
    const double T = dim_ == 3 ? kPi * std::pow(delta_, 4) / 5.0 : kPi * cfg.thickness * std::pow(delta_, 3) / 4.0;
    for (int d = 0; d < dim_; ++d) gcorr_[d].assign(sites_, 1.0);
    if (dim_ == 2) gcorr_[2].assign(sites_, 1.0);
    // Fixed-point iterations make it self-consistent: the bond factors are means of the two
    // ends' g, so each g is rescaled until every particle's energy under u_d = eps x_d, with
    // the bond-averaged factors, equals the continuum value (iteration 1 is M&O's method).
    std::array<std::vector<double>, 3> next;
    for (int it = 0; it < cfg.surface_correction_iterations; ++it) {
      for (int d = 0; d < 3; ++d) next[d] = gcorr_[d];
      for (std::size_t g : particle_sites_) {
        for (int d = 0; d < dim_; ++d) {
          double S = 0;
          for (int k = 0; k < K; ++k) {
            const std::size_t j = g + off_[k];
            if (!neighbour(g, k)) continue;
            const double n2 = 2.0 * half_n2_[d][k];
            double G = 0;
            for (int e = 0; e < 3; ++e) G += half_n2_[e][k] * (gcorr_[e][g] + gcorr_[e][j]);
            S += beta_[k] * n2 * n2 * len_[k] * (it == 0 ? 1.0 : G);
          }
          if (!(S > 0))  // no bond along d: one particle layer along that axis (T / 0)
            throw std::invalid_argument(std::string("surface correction: particles without a bond along ") + "xyz"[d] +
                                        " (a single particle layer along " + "xyz"[d] +
                                        "?): use at least 2 layers (dx at most half the extent) or "
                                        "surface_correction: false");
          next[d][g] = (it == 0 ? 1.0 : gcorr_[d][g]) * T / (volume_ * S);
        }
      }
      for (int d = 0; d < 3; ++d) gcorr_[d].swap(next[d]);
    }
  }
  // Real-embedded bonds at embedded_bond_weight w: a bond's factor is sum_d n_d^2 (g_i + g_j)/2,
  // so scaling the embedded end's g by (2w - 1) scales it by w (exactly for g_i = g_j; the
  // correction factors vary slowly, so to within their variation). Needs the factor path: with
  // the correction off, g = 1 everywhere first.
  if (cfg.embedded_bond_weight != 1.0 && !embedded_sites_.empty()) {
    if (gcorr_[0].empty())
      for (int d = 0; d < 3; ++d) gcorr_[d].assign(sites_, 1.0);
    const double s = 2.0 * cfg.embedded_bond_weight - 1.0;
    for (std::uint32_t g : embedded_sites_)
      for (int d = 0; d < 3; ++d) gcorr_[d][g] *= s;
  }
}

// u, v, f at rest, then the initial velocities, body forces and prescribed boundaries; the per-row
// buffers and the sums.
void Model::initializeState(const Config& cfg) {
  const double tol = kTol * dx_;
  // Fields.
  for (int d = 0; d < 3; ++d) {
    u_[d].assign(sites_, 0.0);
    v_[d].assign(sites_, 0.0);
    f_[d].assign(sites_, 0.0);
    fprev_[d].clear();
  }
  for (std::size_t g : particle_sites_) {
    const auto x = position(g);
    for (const auto& r : cfg.initial_velocity)
      if (r.box.contains(x, tol) && !embedded_[g])
        for (int d = 0; d < dim_; ++d) v_[d][g] = r.value[d];
  }
  body_.clear();
  for (std::size_t g : particle_sites_) {
    if (embedded_[g]) continue;
    const auto x = position(g);
    std::array<double, 3> b{0, 0, 0};
    bool any = false;
    for (const auto& r : cfg.body_force)
      if (r.box.contains(x, tol)) { for (int d = 0; d < 3; ++d) b[d] += r.value[d]; any = true; }
    if (any) body_.push_back({static_cast<std::uint32_t>(g), b});
  }
  free_mask_.assign(sites_, 0);
  prescribed_.clear();
  const std::uint8_t all = dim_ == 3 ? 7 : 3;
  for (std::size_t g : particle_sites_) {
    if (embedded_[g]) continue;  // moved by the coupling input
    free_mask_[g] = all;
    const auto x = position(g);
    for (const auto& r : cfg.boundary) {
      if (!r.box.contains(x, tol)) continue;
      const std::uint8_t m = static_cast<std::uint8_t>(r.components & all);
      free_mask_[g] &= static_cast<std::uint8_t>(~m);
      prescribed_.push_back({static_cast<std::uint32_t>(g), m, r.type, r.value});
      for (int d = 0; d < 3; ++d)
        if (m & (1u << d)) {
          v_[d][g] = r.type == BcType::Velocity ? r.value[d] : 0.0;
          u_[d][g] = r.type == BcType::Displacement ? r.value[d] : 0.0;
        }
    }
  }
  row_e_.assign(rows_.size(), 0.0);
  row_k_.assign(rows_.size(), 0.0);
  row_num_.assign(rows_.size(), 0.0);
  row_den_.assign(rows_.size(), 0.0);
  row_broken_.assign(rows_.size(), 0);
  row_w_.assign(rows_.size(), 0.0);
  prescribed_f_.assign(3 * prescribed_.size(), 0.0);
  prescribed_du_.assign(3 * prescribed_.size(), 0.0);
  emb_du_.assign(3 * embedded_sites_.size(), 0.0);
  for (int d = 0; d < 3; ++d) fb_[d].clear();
  pending_work_ = bc_work_a_ = bc_work_b_ = 0;
  initial_intact_ = intactBonds();
  first_step_ = true;
  adr_have_prev_ = false;
  adr_c_ = 0;
  sums_ = {};
}

// Partial volumes at the horizon edge by moment matching: the PMB energy of any homogeneous
// deformation depends on the family only through the 4th moments sum beta |xi| n_i n_j n_k n_l,
// which on a cubic (square) lattice have two independent components (n_x^4, n_x^2 n_y^2).
// Madenci & Oterkus' linear beta leaves both ~13 % low at delta = 3 dx (and unequal in 3D: the
// lattice material is anisotropic). We keep their beta and re-weight two orbits of the edge
// zone (|xi| > delta - dx/2) so that both moments equal their continuum values
// (3D: pi delta^4/5 and pi delta^4/15; 2D: pi delta^3/4 and pi delta^3/12, per unit thickness):
// the interior then has exactly E for every homogeneous strain. Falls back to linear beta if
// no pair gives weights in [0.25, 2].
void Model::matchMoments() {
  const int K = stencilSize();
  auto orbitOf = [&](int k) {
    std::array<long, 3> a{std::lround(std::abs(xi_[0][k]) / dx_), std::lround(std::abs(xi_[1][k]) / dx_),
                          std::lround(std::abs(xi_[2][k]) / dx_)};
    std::sort(a.begin(), a.end());
    return a[0] + 100 * a[1] + 10000 * a[2];
  };
  std::vector<long> orbits;
  for (int k = 0; k < K; ++k)
    if (len_[k] > delta_ - 0.5 * dx_ + kTol * dx_ && std::find(orbits.begin(), orbits.end(), orbitOf(k)) == orbits.end())
      orbits.push_back(orbitOf(k));
  const double T4 = dim_ == 3 ? kPi * std::pow(delta_, 4) / 5.0 : kPi * std::pow(delta_, 3) / 4.0;
  const double T22 = T4 / 3.0;
  // Moments in units of the lattice (volume dx^dim per site is common to both sides).
  const double cell = dim_ == 3 ? dx_ * dx_ * dx_ : dx_ * dx_;
  double best = kInf, w1b = 0, w2b = 0;
  long o1b = -1, o2b = -1;
  for (std::size_t p = 0; p < orbits.size(); ++p)
    for (std::size_t q = p + 1; q < orbits.size(); ++q) {
      double a4[2] = {0, 0}, a22[2] = {0, 0}, r4 = 0, r22 = 0, b1 = 0, b2 = 0;
      for (int k = 0; k < K; ++k) {
        const double nx2 = 2 * half_n2_[0][k], ny2 = 2 * half_n2_[1][k];
        const double m4 = nx2 * nx2 * len_[k] * cell, m22 = nx2 * ny2 * len_[k] * cell;
        const long o = orbitOf(k);
        if (o == orbits[p]) { a4[0] += m4; a22[0] += m22; b1 = beta_[k]; }
        else if (o == orbits[q]) { a4[1] += m4; a22[1] += m22; b2 = beta_[k]; }
        else { r4 += beta_[k] * m4; r22 += beta_[k] * m22; }
      }
      const double det = a4[0] * a22[1] - a4[1] * a22[0];
      if (std::abs(det) < 1e-14 * (std::abs(a4[0] * a22[1]) + std::abs(a4[1] * a22[0]))) continue;
      const double w1 = ((T4 - r4) * a22[1] - a4[1] * (T22 - r22)) / det;
      const double w2 = (a4[0] * (T22 - r22) - a22[0] * (T4 - r4)) / det;
      if (w1 < 0.25 || w1 > 2 || w2 < 0.25 || w2 > 2) continue;
      const double dist = (w1 - b1) * (w1 - b1) + (w2 - b2) * (w2 - b2);
      if (dist < best) { best = dist; w1b = w1; w2b = w2; o1b = orbits[p]; o2b = orbits[q]; }
    }
  if (o1b < 0) return;
  for (int k = 0; k < K; ++k) {
    if (orbitOf(k) == o1b) beta_[k] = w1b;
    if (orbitOf(k) == o2b) beta_[k] = w2b;
  }
}

std::array<long, 3> Model::latticeIndex(std::size_t g) const {
  const std::size_t h = g - slack_;
  return {static_cast<long>(h % np_[0]), static_cast<long>((h / np_[0]) % np_[1]),
          static_cast<long>(h / (static_cast<std::size_t>(np_[0]) * np_[1]))};
}

bool Model::neighbour(std::size_t g, int k) const {
  const auto i = latticeIndex(g);
  for (int d = 0; d < 3; ++d) {
    const long j = i[d] + step_[k][d];
    if (j < 0 || j >= np_[d]) return false;
  }
  return exists_[g + off_[k]] != 0;
}

std::array<double, 3> Model::position(std::size_t g) const {
  const auto idx = latticeIndex(g);
  std::array<double, 3> x{cfg_.origin[0], cfg_.origin[1], cfg_.origin[2]};
  for (int d = 0; d < dim_; ++d) x[d] = cfg_.origin[d] + (imin_[d] + static_cast<double>(idx[d]) + 0.5) * dx_;
  return x;
}

bool Model::crossesPrecrack(const std::array<double, 3>& a, const std::array<double, 3>& b) const {
  for (const auto& s : cfg_.crack_segments) {
    // Proper intersection of segments a-b and p-q (2D).
    const double px = s.x0, py = s.y0, qx = s.x1, qy = s.y1;
    auto orient = [](double ax, double ay, double bx, double by, double cx, double cy) {
      return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    };
    const double o1 = orient(a[0], a[1], b[0], b[1], px, py);
    const double o2 = orient(a[0], a[1], b[0], b[1], qx, qy);
    const double o3 = orient(px, py, qx, qy, a[0], a[1]);
    const double o4 = orient(px, py, qx, qy, b[0], b[1]);
    if (((o1 > 0) != (o2 > 0)) && ((o3 > 0) != (o4 > 0)) && o3 != 0 && o4 != 0) return true;
  }
  for (const auto& p : cfg_.crack_planes) {
    // Solve a + t (b - a) = o + u A + v B.
    const Vec3 A = toVec3(p.a), B = toVec3(p.b);
    const Vec3 d = toVec3(b) - toVec3(a), r = toVec3(a) - toVec3(p.origin);
    const Vec3 nrm = A.cross(B);
    const double den = d.dot(nrm);
    if (den == 0) continue;
    const double t = -r.dot(nrm) / den;
    if (t <= 0 || t >= 1) continue;
    const Vec3 h = r + t * d;
    // h = u A + v B: solve with the 2x2 Gram system.
    const double aa = A.squaredNorm(), ab = A.dot(B), bb = B.squaredNorm();
    const double ha = h.dot(A), hb = h.dot(B);
    const double det = aa * bb - ab * ab;
    const double u = (ha * bb - hb * ab) / det, v = (hb * aa - ha * ab) / det;
    if (u >= 0 && u <= 1 && v >= 0 && v <= 1) return true;
  }
  return false;
}

void Model::setBondConstants() {
  bond_.clear();
  for (int k = 0; k < stencilSize(); ++k) bond_.push_back(law_.constants(beta_[k], volume_, len_[k]));
}

double Model::bondFactor(std::size_t g, int k) const {
  if (gcorr_[0].empty()) return 1.0;
  const std::size_t j = g + off_[k];
  double G = 0;
  for (int d = 0; d < 3; ++d) G += half_n2_[d][k] * (gcorr_[d][g] + gcorr_[d][j]);
  return G;
}

Model::BondGeometry Model::bondGeometry(std::size_t g, int k) const {
  const std::size_t j = g + off_[k];
  const double e[3] = {u_[0][j] - u_[0][g], u_[1][j] - u_[1][g], u_[2][j] - u_[2][g]};
  return bondGeometry(g, k, e);
}

Model::BondGeometry Model::bondGeometry(std::size_t g, int k, const double e[3]) const {
  BondGeometry b;
  for (int d = 0; d < 3; ++d) b.p[d] = xi_[d][k] + e[d];
  b.L = len_[k];
  b.num = e[0] * (2 * xi_[0][k] + e[0]) + e[1] * (2 * xi_[1][k] + e[1]) + e[2] * (2 * xi_[2][k] + e[2]);
  b.r = std::sqrt(b.p[0] * b.p[0] + b.p[1] * b.p[1] + b.p[2] * b.p[2]);
  b.G = bondFactor(g, k);
  return b;
}

double Model::bondStiffnessSum(std::size_t g) const {
  double s = 0;
  for (int k = 0; k < stencilSize(); ++k)
    if (bondIntact(g, k)) s += bond_[k].bondStiffness(bondFactor(g, k));  // c G beta V / |xi| (eq. 14)
  return s;
}

double Model::stableTimeStep() const {
  double smax = 0;
  for (std::size_t g : particle_sites_)
    if (!embedded_[g]) smax = std::max(smax, bondStiffnessSum(g));
  if (smax <= 0) return kInf;
  return std::sqrt(2.0 * cfg_.density / smax);  // eq. 14
}

void Model::initialize(double dt) {
  dt_ = dt;
  if (cfg_.adr) {
    // Fictitious density lambda_i = dt^2 sum_j c G beta V/|xi| (4x Kilic & Madenci's bound
    // 1/4 dt^2 sum |K_ij|; eq. 14 with rho = lambda gives dt_crit = sqrt(2) dt).
    lambda_.assign(sites_, 1.0);
    for (std::size_t g : particle_sites_) lambda_[g] = std::max(dt * dt * bondStiffnessSum(g), 1e-300);
    for (int d = 0; d < 3; ++d) fprev_[d].assign(sites_, 0.0);
  }
}

std::size_t Model::bytesAllocated() const {
  std::size_t b = bits_.size() * 8 + exists_.size() + embedded_.size() + free_mask_.size();
  b += beta_sum0_.size() * 8 + lambda_.size() * 8;
  for (int d = 0; d < 3; ++d)
    b += (u_[d].size() + v_[d].size() + f_[d].size() + gcorr_[d].size() + fprev_[d].size()) * 8;
  b += rows_.size() * (sizeof(Row) + 40) + particle_sites_.size() * 4;
  return b;
}

std::int64_t Model::intactBonds() const {
  std::int64_t n = 0;
  for (int w = 0; w < words_; ++w)
    for (std::size_t g : particle_sites_) n += std::popcount(bits_[static_cast<std::size_t>(w) * sites_ + g]);
  return n;
}

double Model::bondsPerParticle() const {
  return static_cast<double>(intactBonds()) / static_cast<double>(n_particles_);
}

double Model::damage(std::size_t g) const {
  if (beta_sum0_[g] <= 0) return 0;
  double s = 0;
  for (int k = 0; k < stencilSize(); ++k)
    if (bits_[static_cast<std::size_t>(k >> 6) * sites_ + g] >> (k & 63) & 1) s += beta_[k];
  return 1.0 - s / beta_sum0_[g];  // eq. 5
}

std::vector<double> Model::damageField() const {
  std::vector<double> out(n_particles_);
  for (std::size_t p = 0; p < n_particles_; ++p) out[p] = damage(particle_sites_[p]);
  return out;
}

double Model::strainEnergyDensity(std::size_t g) const {
  double W = 0;
  for (int k = 0; k < stencilSize(); ++k) {
    if (!bondIntact(g, k)) continue;
    const BondGeometry b = bondGeometry(g, k);
    W += BondLaw::energyDensity(bond_[k], b.G, b.stretch());  // 1/2 sum_j (1/2 c s^2 |xi|) V_j
  }
  return W;
}

double Model::sectionForce(int axis, double coordinate) const {
  double F = 0;
  for (std::size_t g : particle_sites_) {
    const auto x = position(g);
    if (!(x[axis] < coordinate)) continue;
    for (int k = 0; k < stencilSize(); ++k) {
      if (!(x[axis] + xi_[axis][k] > coordinate)) continue;
      if (!bondIntact(g, k)) continue;
      const BondGeometry b = bondGeometry(g, k);
      // Force on the low-side particle from j (eq. 2), times V_i: tension pulls it toward +axis.
      F += bond_[k].forceScale(b.G, b.num, b.r, b.r + b.L) * b.p[axis] * volume_;
    }
  }
  return F;
}

double Model::kineticEnergy() const { return sums_.kinetic; }

double Model::strainEnergy() {
  computeForces(true);
  return sums_.strain;
}

void Model::setEmbeddedDisplacement(const double* values) {
  // Work of the coupling: the embedded particles move by du against the bond force density f
  // (the real particles' pull on them), -f . du V; here the half with f of the last step, the
  // other half with the next step's f (Model::step).
  double w = 0;
  for (std::size_t p = 0; p < embedded_sites_.size(); ++p)
    for (int d = 0; d < 3; ++d) {
      const std::uint32_t g = embedded_sites_[p];
      const double nu = d < dim_ ? values[3 * p + d] : 0.0;
      const double du = nu - u_[d][g];
      w -= f_[d][g] * du;
      emb_du_[3 * p + d] = du;
      u_[d][g] = nu;
    }
  pending_work_ += 0.5 * w * volume_;
}

double Model::currentEnergy() const {
  double k = 0, e = 0;
  for (std::size_t g : particle_sites_) {
    for (int d = 0; d < 3; ++d) {
      const double v = v_[d][g];
      if (cfg_.adr) k += (free_mask_[g] & (1u << d)) ? lambda_[g] * v * v : 0.0;
      else k += cfg_.density * v * v;
    }
    e += strainEnergyDensity(g);
  }
  return 0.5 * volume_ * k + e * volume_;
}

// ---------------------------------------------------------------------------------------------
// Restart.
// The names of latticeDescriptor()'s values, in its order: each is a named checkpoint entry,
// and, in this order, the positional array "pd_lattice" of the floe before issue 14.
static const std::vector<std::string> kLatticeEntries = {
    "pd_lattice_dim", "pd_lattice_sites_x", "pd_lattice_sites_y", "pd_lattice_sites_z", "pd_lattice_imin_x",
    "pd_lattice_imin_y", "pd_lattice_imin_z", "pd_particles", "pd_embedded_particles", "pd_stencil_offsets",
    "pd_prescribed_components", "pd_adr", "pd_lattice_slack"};

std::vector<std::int64_t> Model::latticeDescriptor() const {
  return {dim_, np_[0], np_[1], np_[2], imin_[0], imin_[1], imin_[2], static_cast<std::int64_t>(n_particles_),
          static_cast<std::int64_t>(embedded_sites_.size()), stencilSize(), static_cast<std::int64_t>(prescribed_.size()),
          cfg_.adr ? 1 : 0, static_cast<std::int64_t>(slack_)};
}

void Model::saveState(floe::CheckpointWriter& w) const {
  const auto lattice = latticeDescriptor();
  for (std::size_t i = 0; i < kLatticeEntries.size(); ++i) w.integer(kLatticeEntries[i], lattice[i]);
  w.scalar("pd_dx_m", dx_);
  w.scalar("pd_horizon_m", delta_);
  w.scalar("pd_dt_s", dt_);
  static const char* axis[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    w.put(std::string("pd_u_") + axis[d], u_[d]);
    w.put(std::string("pd_v_") + axis[d], v_[d]);
    w.put(std::string("pd_f_") + axis[d], f_[d]);
    if (cfg_.adr) w.put(std::string("pd_adr_fprev_") + axis[d], fprev_[d]);
  }
  // The bond bits (uint64 words, stored as their int64 bit patterns).
  w.put("pd_work_prescribed_du", prescribed_du_);
  w.put("pd_work_embedded_du", emb_du_);
  w.put("pd_bonds", std::span<const std::int64_t>(reinterpret_cast<const std::int64_t*>(bits_.data()), bits_.size()));
  w.scalar("pd_adr_damping", adr_c_);
  w.scalar("pd_adr_prev_num", adr_prev_num_);
  w.scalar("pd_adr_prev_den", adr_prev_den_);
  w.flag("pd_adr_have_prev", adr_have_prev_);
  w.flag("pd_first_step", first_step_);
  w.scalar("pd_pending_work_J", pending_work_);
  w.scalar("pd_kinetic_J", sums_.kinetic);
  w.scalar("pd_strain_J", sums_.strain);
  w.scalar("pd_kinetic_mass_J", sums_.kinetic_mass);
  w.scalar("pd_work_J", sums_.work);
  w.scalar("pd_adr_num", sums_.adr_num);
  w.scalar("pd_adr_den", sums_.adr_den);
  w.scalar("pd_boundary_force_x_N", sums_.boundary_force[0]);
  w.scalar("pd_boundary_force_y_N", sums_.boundary_force[1]);
  w.scalar("pd_boundary_force_z_N", sums_.boundary_force[2]);
  w.integer("pd_broken_directed_bonds", sums_.broken);
  w.scalar("pd_impulse_J", sums_.impulse);
  w.scalar("pd_bc_work_a_J", bc_work_a_);
  w.scalar("pd_bc_work_b_J", bc_work_b_);
}

void Model::restoreState(const floe::CheckpointReader& r, const std::string& path) {
  const auto mine = latticeDescriptor();
  // The layouts of the positional arrays written before issue 14.
  const floe::CheckpointLegacy lattice(r, "pd_lattice", kLatticeEntries);
  const floe::CheckpointLegacy geometry(r, "pd_geometry", {"pd_dx_m", "pd_horizon_m", "pd_dt_s"});
  const floe::CheckpointLegacy state(
      r, "pd_state",
      {"pd_adr_damping", "pd_adr_prev_num", "pd_adr_prev_den", "pd_adr_have_prev", "pd_first_step", "pd_pending_work_J",
       "pd_kinetic_J", "pd_strain_J", "pd_kinetic_mass_J", "pd_work_J", "pd_adr_num", "pd_adr_den",
       "pd_boundary_force_x_N", "pd_boundary_force_y_N", "pd_boundary_force_z_N", "pd_broken_directed_bonds",
       "pd_impulse_J", "pd_bc_work_a_J", "pd_bc_work_b_J"});
  const double dx = geometry.scalar("pd_dx_m"), delta = geometry.scalar("pd_horizon_m");
  const double dt = geometry.scalar("pd_dt_s");
  std::vector<std::int64_t> lat;
  for (const std::string& name : kLatticeEntries) lat.push_back(lattice.integer(name));
  auto describe = [](const std::vector<std::int64_t>& l, double dx) {
    if (l.size() < 12) return std::string("an unknown lattice");
    return fmt::format(
        "a {}D lattice of {} x {} x {} sites with {} particles ({} embedded), {} "
        "stencil offsets, {} prescribed components, solver {}, dx = {:.6g} m",
        (long long)l[0], (long long)l[1], (long long)l[2], (long long)l[3], (long long)l[7], (long long)l[8],
        (long long)l[9], (long long)l[10], l[11] ? "adr" : "explicit", dx);
  };
  if (lat != mine || dx != dx_ || delta != delta_)
    throw std::runtime_error("pd: checkpoint " + path + " does not fit this model: it holds " + describe(lat, dx) +
                             "; this scene has " + describe(mine, dx_) +
                             " (another resolution or geometry): restart with the scene that wrote it");
  if (dt != dt_) {
    const std::string buf = fmt::format(
        "pd: checkpoint {} was written with dt = {:.17g} s, this run has dt = {:.17g} s: restart "
        "with the same time step",
        path.c_str(), dt, dt_);
    throw std::runtime_error(buf);
  }
  static const char* axis[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    r.get(std::string("pd_u_") + axis[d], u_[d]);
    r.get(std::string("pd_v_") + axis[d], v_[d]);
    r.get(std::string("pd_f_") + axis[d], f_[d]);
    if (cfg_.adr) r.get(std::string("pd_adr_fprev_") + axis[d], fprev_[d]);
  }
  r.get("pd_work_prescribed_du", prescribed_du_);
  r.get("pd_work_embedded_du", emb_du_);
  r.get("pd_bonds", std::span<std::int64_t>(reinterpret_cast<std::int64_t*>(bits_.data()), bits_.size()));
  adr_c_ = state.scalar("pd_adr_damping");
  adr_prev_num_ = state.scalar("pd_adr_prev_num");
  adr_prev_den_ = state.scalar("pd_adr_prev_den");
  adr_have_prev_ = state.flag("pd_adr_have_prev");
  first_step_ = state.flag("pd_first_step");
  pending_work_ = state.scalar("pd_pending_work_J");
  sums_.kinetic = state.scalar("pd_kinetic_J");
  sums_.strain = state.scalar("pd_strain_J");
  sums_.kinetic_mass = state.scalar("pd_kinetic_mass_J");
  sums_.work = state.scalar("pd_work_J");
  sums_.adr_num = state.scalar("pd_adr_num");
  sums_.adr_den = state.scalar("pd_adr_den");
  sums_.boundary_force = {state.scalar("pd_boundary_force_x_N"), state.scalar("pd_boundary_force_y_N"),
                          state.scalar("pd_boundary_force_z_N")};
  sums_.broken = state.integer("pd_broken_directed_bonds");
  sums_.impulse = state.scalar("pd_impulse_J");
  bc_work_a_ = state.scalar("pd_bc_work_a_J");
  bc_work_b_ = state.scalar("pd_bc_work_b_J");
}

void Model::embeddedForce(double* values) const {
  for (std::size_t p = 0; p < embedded_sites_.size(); ++p)
    for (int d = 0; d < 3; ++d) values[3 * p + d] = f_[d][embedded_sites_[p]] * volume_;
}

// Crushing at the contact (contact.hpp, `crushing_failure: contact`). The kernel takes the
// checked path (forceKernel, `unbreakable`) only in rows flagged here: a row holding an
// unbreakable site, or a site whose bond k reaches one (g - off_k).
void Model::setUnbreakable(const std::vector<std::uint32_t>& sites) {
  if (unbreakable_.empty() && sites.empty()) return;
  if (unbreakable_.empty()) {
    unbreakable_.assign(sites_, 0);
    row_unbreakable_.assign(rows_.size(), 0);
    site_row_.assign(sites_, ~std::uint32_t{0});
    for (std::size_t r = 0; r < rows_.size(); ++r)
      for (std::uint32_t i = 0; i < rows_[r].length; ++i) site_row_[rows_[r].start + i] = static_cast<std::uint32_t>(r);
  }
  for (std::uint32_t g : unbreakable_sites_) unbreakable_[g] = 0;
  for (std::uint32_t r : unbreakable_rows_) row_unbreakable_[r] = 0;
  unbreakable_sites_.clear();
  unbreakable_rows_.clear();
  auto flagRow = [&](std::size_t g) {
    const std::uint32_t r = site_row_[g];
    if (r == ~std::uint32_t{0} || row_unbreakable_[r]) return;
    row_unbreakable_[r] = 1;
    unbreakable_rows_.push_back(r);
  };
  const int K = stencilSize();
  for (std::uint32_t g : sites) {
    if (g >= sites_ || !exists_[g] || unbreakable_[g]) continue;
    unbreakable_[g] = 1;
    unbreakable_sites_.push_back(g);
    flagRow(g);
    for (int k = 0; k < K; ++k) {
      const std::int64_t h = static_cast<std::int64_t>(g) - off_[k];
      if (h >= 0 && static_cast<std::size_t>(h) < sites_ && exists_[h]) flagRow(static_cast<std::size_t>(h));
    }
  }
}

std::int64_t Model::crushParticles(const std::vector<std::uint32_t>& sites) {
  if (sites.empty()) return 0;
  const int K = stencilSize();
  if (opposite_.empty()) {
    opposite_.assign(K, -1);
    for (int k = 0; k < K; ++k)
      for (int j = 0; j < K; ++j)
        if (off_[j] == -off_[k]) opposite_[k] = j;
  }
  std::int64_t n = 0;
  for (std::uint32_t g : sites) {
    if (g >= sites_) continue;
    for (int k = 0; k < K; ++k) {
      if (!bondIntact(g, k)) continue;
      bits_[static_cast<std::size_t>(k >> 6) * sites_ + g] &= ~(std::uint64_t{1} << (k & 63));
      ++n;
      const int j = opposite_[k];
      const std::size_t h = g + off_[k];
      if (j >= 0 && bondIntact(h, j)) {
        bits_[static_cast<std::size_t>(j >> 6) * sites_ + h] &= ~(std::uint64_t{1} << (j & 63));
        ++n;
      }
    }
  }
  sums_.broken += n;
  return n;
}

}  // namespace floe::pd
