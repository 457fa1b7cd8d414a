// The PD time step: bond forces (eq. 2-4, 10) and central-difference / ADR integration (eq. 12-13).
#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

#include "pd_model.hpp"

namespace floe::pd {

// f_i = sum_k mu_k c G_k beta_k V s_k (xi_k + eta_k)/|xi_k + eta_k|  (eq. 2, 10)
// with eta = u_j - u_i, s = (|xi+eta|^2 - |xi|^2) / (|xi| (|xi+eta| + |xi|)) (eq. 3 without
// cancellation: |xi+eta|^2 - |xi|^2 = eta.(2 xi + eta) is formed from eta alone), and the
// failure test s >= s0 (eq. 4) done as num >= s0 |xi| (r + |xi|), no division. The law (force,
// energy, failure test and their constants) is BondLaw's (bond_law.hpp: Pmb); this file does the loops.
// Loop order: rows of consecutive particles; for each stencil offset k the inner loop over the
// row is unit-stride in every array (u_i, u_{i+off}, bits, f), which the compiler vectorises.
namespace {

// The per-offset constants of one bond direction k, as the kernel uses them, in the precision R
// of the bond arithmetic (double; float with `precision: mixed`).
template <class R>
struct BondConst {
  std::int64_t o;                 // site offset
  R xx, xy, xz, tx, ty, tz;       // xi and 2 xi
  R L;                            // |xi|
  BondLaw::BondConstants<R> law;  // the bond law's constants of the offset (bond_law.hpp)
  double hx, hy, hz;              // n_d^2 / 2 (surface-correction weights; G stays double)
  std::uint64_t bit;              // the offset's bit in its mask word
};

// One bond's arithmetic in precision R (eq. 2-4), shared by both kernel loops and precisions:
// eta = u_j - u_i is formed in double (the state) and rounded to R; then p = xi + eta,
// num = eta.(2 xi + eta) = |xi+eta|^2 - |xi|^2, r = |p|, rl = r + |xi|, the correction factor
// G (in double, from the two particles' weights gs = G_i + G_j per direction); the bond law
// (BondLaw::BondConstants) gives out = its failure test (eq. 4 and the compressive limit) and
// fs = c G beta V s / r (eq. 2) before the bond mask. For R = double every expression is the one
// of the exact kernel (bitwise the same results). Every product that is added is an explicit
// std::fma (the ones GCC's -ffp-contract=fast formed before they were written out), so the bits
// do not depend on how the compiler contracts or if-converts the loop (pd_kernel.cpp is compiled
// with -fno-trapping-math, modules/pd/CMakeLists.txt).
template <class R, bool k3D, bool kCorrection>
struct Bond {
  R px, py, pz, num, rl;
  double G, fs;
  bool out;
  [[gnu::always_inline]] inline Bond(const BondConst<R>& b, double exd, double eyd, double ezd, double gsx, double gsy,
                                     double gsz) {
    const R ex = static_cast<R>(exd), ey = static_cast<R>(eyd), ez = k3D ? static_cast<R>(ezd) : R(0);
    px = b.xx + ex;
    py = b.xy + ey;
    pz = b.xz + ez;
    const R r2 = k3D ? std::fma(pz, pz, std::fma(px, px, py * py)) : std::fma(px, px, py * py);
    num = k3D ? std::fma(ez, b.tz + ez, std::fma(ex, b.tx + ex, ey * (b.ty + ey))) : std::fma(ex, b.tx + ex, ey * (b.ty + ey));
    const R rr = std::sqrt(r2);
    rl = rr + b.L;
    out = b.law.broken(num, rl);  // eq. 4 (+ compressive limit)
    G = 1.0;
    if constexpr (kCorrection) {
      G = std::fma(b.hy, gsy, b.hx * gsx);
      if constexpr (k3D) G = std::fma(b.hz, gsz, G);
    }
    fs = b.law.forceScale(G, num, rr, rl);  // c G beta V s / r (eq. 2)
  }
};

// alive ? x : 0.0 for the bond force. Double: the select of the exact kernel. Float: the same
// value as a bit mask on x's 64 bits, so that x (converted from float) is formed outside any
// branch: GCC 12 does not if-convert a conversion sunk into the `alive` branch (it may trap),
// and the loop would not vectorise ("control flow in loop").
template <class R>
[[gnu::always_inline]] inline double ifAlive(bool alive, double x) {
  if constexpr (std::is_same_v<R, double>) return alive ? x : 0.0;
  else return std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) & (std::uint64_t{0} - std::uint64_t{alive}));
}

// The bonds of NK offsets of one neighbour row (one OffsetGroup), for the n particles of a row
// starting at g0, in one pass: u_i, G_i and the mask word are loaded once per particle, f_i is
// accumulated (in double) in registers in offset order (the order of the per-offset loop, so the
// sums are bitwise those of one pass per offset), and the mask word is stored once. No energy.
// The mask logic is done on 64-bit values (the broken bit, a double select) so that the float
// variant vectorises with its double loads and accumulators (GCC 12 does not if-convert a mix
// of float compares and 64-bit selects written with bools).
template <int NK, bool k3D, bool kCorrection, class R>
inline std::int64_t bondGroup(const BondConst<R>* bc, int n, const double* __restrict uxi, const double* __restrict uyi,
                              const double* __restrict uzi, const double* __restrict gxi, const double* __restrict gyi,
                              const double* __restrict gzi, std::uint64_t* __restrict bw, double* __restrict fxr,
                              double* __restrict fyr, double* __restrict fzr) {
  std::int64_t nb = 0;
  // The neighbours' arrays as pointers shifted by each offset (unit-stride loads, no gathers).
  const double* uxj[NK];
  const double* uyj[NK];
  const double* uzj[NK];
  const double* gxj[NK];
  const double* gyj[NK];
  const double* gzj[NK];
  for (int j = 0; j < NK; ++j) {
    uxj[j] = uxi + bc[j].o; uyj[j] = uyi + bc[j].o; uzj[j] = uzi + bc[j].o;
    gxj[j] = kCorrection ? gxi + bc[j].o : nullptr;
    gyj[j] = kCorrection ? gyi + bc[j].o : nullptr;
    gzj[j] = kCorrection ? gzi + bc[j].o : nullptr;
  }
#pragma omp simd reduction(+ : nb)
  for (int i = 0; i < n; ++i) {
    const double ui = uxi[i], vi = uyi[i], wi = k3D ? uzi[i] : 0.0;
    double ax = fxr[i], ay = fyr[i], az = k3D ? fzr[i] : 0.0;
    // Each bond tests its own bit in the mask word as loaded (no bond waits for the failure
    // test of the one before it); the bits of the bonds that break now are cleared at the end.
    const std::uint64_t m0 = bw[i];
    std::uint64_t cleared = 0;
#pragma GCC unroll 8
    for (int j = 0; j < NK; ++j) {
      const BondConst<R>& b = bc[j];
      const Bond<R, k3D, kCorrection> d(b, uxj[j][i] - ui, uyj[j][i] - vi, k3D ? uzj[j][i] - wi : 0.0,
                                        kCorrection ? gxi[i] + gxj[j][i] : 0.0, kCorrection ? gyi[i] + gyj[j][i] : 0.0,
                                        kCorrection && k3D ? gzi[i] + gzj[j][i] : 0.0);
      const bool had = (m0 & b.bit) != 0;
      const bool brk = had & d.out;
      const bool alive = had & !brk;
      cleared |= brk ? b.bit : 0;
      const double fs = ifAlive<R>(alive, d.fs);
      ax = std::fma(fs, static_cast<double>(d.px), ax);
      ay = std::fma(fs, static_cast<double>(d.py), ay);
      if constexpr (k3D) az = std::fma(fs, static_cast<double>(d.pz), az);
      nb += brk ? 1 : 0;
    }
    bw[i] = m0 & ~cleared;
    fxr[i] = ax;
    fyr[i] = ay;
    if constexpr (k3D) fzr[i] = az;
  }
  return nb;
}

template <bool k3D, bool kCorrection, class R>
using GroupFn = std::int64_t (*)(const BondConst<R>*, int, const double*, const double*, const double*, const double*,
                                 const double*, const double*, std::uint64_t*, double*, double*, double*);

template <bool k3D, bool kCorrection, class R, int... NK>
constexpr std::array<GroupFn<k3D, kCorrection, R>, sizeof...(NK) + 1> groupTable(std::integer_sequence<int, NK...>) {
  return {nullptr, &bondGroup<NK + 1, k3D, kCorrection, R>...};
}

}  // namespace

// f_i = sum_k mu_k c G_k beta_k V s_k (xi_k + eta_k)/|xi_k + eta_k|  (eq. 2, 10)
// with eta = u_j - u_i, s = (|xi+eta|^2 - |xi|^2) / (|xi| (|xi+eta| + |xi|)) (eq. 3 without
// cancellation: |xi+eta|^2 - |xi|^2 = eta.(2 xi + eta) is formed from eta alone), and the
// failure test s >= s0 (eq. 4) done as num >= s0 |xi| (r + |xi|), no division.
// Loop order: rows of consecutive particles; for each stencil offset k the inner loop over the
// row is unit-stride in every array (u_i, u_{i+off}, bits, f), which the compiler vectorises.
// Without energy, the offsets of one neighbour row (groups_) are done in one pass (bondGroup)
// where every offset of the group has bonds in the row; the sums are the same either way.
// R: the precision of the bond arithmetic (Bond): double, or float with `precision: mixed`;
// u, f, the sums over the bonds, the energy sum and the integration stay double.
template <bool k3D, bool kEnergy, bool kCorrection, class R>
void Model::forceKernel() {
  const int K = stencilSize();
  const std::size_t S = sites_;
  const double* __restrict ux = u_[0].data();
  const double* __restrict uy = u_[1].data();
  const double* __restrict uz = u_[2].data();
  double* __restrict fx = f_[0].data();
  double* __restrict fy = f_[1].data();
  double* __restrict fz = f_[2].data();
  std::uint64_t* __restrict bits = bits_.data();
  const double* __restrict gx = kCorrection ? gcorr_[0].data() : nullptr;
  const double* __restrict gy = kCorrection ? gcorr_[1].data() : nullptr;
  const double* __restrict gz = kCorrection ? gcorr_[2].data() : nullptr;
  // Formed every step (K entries, a few microseconds) in a buffer kept between steps: no
  // allocation in the step.
  static thread_local std::vector<BondConst<R>> bconst;
  bconst.resize(static_cast<std::size_t>(K));
  auto r = [](double v) { return static_cast<R>(v); };  // each constant formed in double, then rounded
  for (int k = 0; k < K; ++k) {
    const double L = len_[k];
    bconst[k] = {off_[k], r(xi_[0][k]), r(xi_[1][k]), r(xi_[2][k]), r(2 * xi_[0][k]), r(2 * xi_[1][k]),
                 r(2 * xi_[2][k]), r(L), bond_[k].as<R>(), half_n2_[0][k], half_n2_[1][k], half_n2_[2][k],
                 1ull << (k & 63)};
  }
  const BondConst<R>* bcs = bconst.data();
  static constexpr auto table = groupTable<k3D, kCorrection, R>(std::make_integer_sequence<int, kMaxGroup>{});
  const OffsetGroup* groups = groups_.data();
  const int ngroups = static_cast<int>(groups_.size());
  const Row* rows = rows_.data();
  double* row_e = row_e_.data();
  std::int64_t* row_broken = row_broken_.data();
  const int nrows = static_cast<int>(rows_.size());
  const std::uint64_t* row_active = row_active_.data();
  const int words = words_;
  // Crushing at the contact (setUnbreakable): rows with a bond to an unbreakable site take the
  // checked path; every other row the unchanged one.
  const std::uint8_t* row_unbreakable = unbreakable_sites_.empty() ? nullptr : row_unbreakable_.data();
  const std::uint8_t* unbreakable = row_unbreakable ? unbreakable_.data() : nullptr;

#pragma omp parallel for schedule(static)
  for (int r = 0; r < nrows; ++r) {
    const std::size_t g0 = rows[r].start;
    const int n = static_cast<int>(rows[r].length);
    double* __restrict fxr = fx + g0;
    double* __restrict fyr = fy + g0;
    double* __restrict fzr = fz + g0;
    for (int i = 0; i < n; ++i) { fxr[i] = 0; fyr[i] = 0; fzr[i] = 0; }
    const double* __restrict uxi = ux + g0;
    const double* __restrict uyi = uy + g0;
    const double* __restrict uzi = uz + g0;
    const double* __restrict gxi = kCorrection ? gx + g0 : nullptr;
    const double* __restrict gyi = kCorrection ? gy + g0 : nullptr;
    const double* __restrict gzi = kCorrection ? gz + g0 : nullptr;
    double e = 0;
    std::int64_t nb = 0;
    const std::uint64_t* active = row_active + static_cast<std::size_t>(r) * words;
    // One offset k over the row (the general path). kUnbreakable: a bond with an unbreakable end
    // (either) does not fail.
    auto single = [&](int k, auto checked) __attribute__((always_inline)) {
      constexpr bool kUnbreakable = decltype(checked)::value;
      const BondConst<R>& b = bcs[k];
      std::uint64_t* __restrict bw = bits + static_cast<std::size_t>(k >> 6) * S + g0;
      const std::int64_t o = b.o;
      const std::uint8_t* __restrict ub = kUnbreakable ? unbreakable + g0 : nullptr;
#pragma omp simd reduction(+ : e, nb)
      for (int i = 0; i < n; ++i) {
        const Bond<R, k3D, kCorrection> d(b, uxi[i + o] - uxi[i], uyi[i + o] - uyi[i], k3D ? uzi[i + o] - uzi[i] : 0.0,
                                          kCorrection ? gxi[i] + gxi[i + o] : 0.0,
                                          kCorrection ? gyi[i] + gyi[i + o] : 0.0,
                                          kCorrection && k3D ? gzi[i] + gzi[i + o] : 0.0);
        const std::uint64_t m = bw[i];
        const bool had = (m & b.bit) != 0;
        bool out = d.out;
        if constexpr (kUnbreakable) out = out & ((ub[i] | ub[i + o]) == 0);
        const bool brk = had & out;
        const bool alive = had & !brk;
        bw[i] = brk ? (m & ~b.bit) : m;
        const double fs = ifAlive<R>(alive, d.fs);
        fxr[i] = std::fma(fs, static_cast<double>(d.px), fxr[i]);
        fyr[i] = std::fma(fs, static_cast<double>(d.py), fyr[i]);
        if constexpr (k3D) fzr[i] = std::fma(fs, static_cast<double>(d.pz), fzr[i]);
        if constexpr (kEnergy) {
          const double s = static_cast<double>(d.num) / (static_cast<double>(b.L) * static_cast<double>(d.rl));  // eq. 3
          // 1/2 sum_j (1/2 c s^2 |xi|) V_j. Double: the select of the exact kernel, since GCC's
          // choice of which product to fuse (FMA) depends on the form, and the results stay bitwise.
          if constexpr (std::is_same_v<R, double>) e += alive ? BondLaw::energyDensity(b.law, d.G, s) : 0.0;
          else e += ifAlive<R>(alive, BondLaw::energyDensity(b.law, d.G, s));
        }
        nb += brk ? 1 : 0;
      }
    };
    if (row_unbreakable && row_unbreakable[r]) {
      for (int q = 0; q < ngroups; ++q) {
        const std::uint64_t word = active[groups[q].begin >> 6];
        for (int k = groups[q].begin; k < groups[q].end; ++k)
          if (word >> (k & 63) & 1) single(k, std::true_type{});
      }
      row_e[r] = e;
      row_broken[r] = nb;
      continue;
    }
    for (int q = 0; q < ngroups; ++q) {
      const int kb = groups[q].begin, ke = groups[q].end;
      const std::uint64_t word = active[kb >> 6];
      const int nk = ke - kb;
      const std::uint64_t want = (nk == 64 ? ~0ull : ((1ull << nk) - 1)) << (kb & 63);
      const std::uint64_t have = word & want;
      if (have == 0) continue;  // no bond of these offsets in the row
      if (!kEnergy && have == want) {
        nb += table[nk](bcs + kb, n, uxi, uyi, uzi, gxi, gyi, gzi, bits + static_cast<std::size_t>(kb >> 6) * S + g0,
                        fxr, fyr, fzr);
        continue;
      }
      for (int k = kb; k < ke; ++k)
        if (word >> (k & 63) & 1) single(k, std::false_type{});
    }
    row_e[r] = e;
    row_broken[r] = nb;
  }
}

void Model::computeForces(bool energy) {
  const bool corr = !gcorr_[0].empty();
  auto run = [&](auto real) {
    using R = decltype(real);
    if (dim_ == 3) {
      if (energy) corr ? forceKernel<true, true, true, R>() : forceKernel<true, true, false, R>();
      else corr ? forceKernel<true, false, true, R>() : forceKernel<true, false, false, R>();
    } else {
      if (energy) corr ? forceKernel<false, true, true, R>() : forceKernel<false, true, false, R>();
      else corr ? forceKernel<false, false, true, R>() : forceKernel<false, false, false, R>();
    }
  };
  if (cfg_.mixed_precision) run(float{});
  else run(double{});
  double e = 0;
  std::int64_t nb = 0;
  for (std::size_t r = 0; r < rows_.size(); ++r) { e += row_e_[r]; nb += row_broken_[r]; }
  if (energy) sums_.strain = e * volume_;
  sums_.strain_computed = energy;
  sums_.broken = nb;
}

// Energy-balance work (StepSums::work): trapezoidal, consistent with the energy at t_n: the
// interval [t_{n-1}, t_n] gets 1/2 (f^{n-1} + f^n) . (u^n - u^{n-1}) for every non-bond force.
// Step n adds the f^n half of the past interval (A, with u^n - u^{n-1} = dt v^{n-1/2}, the
// velocity before the integration) and keeps the f^n half of the coming one (B, with
// u^{n+1} - u^n = dt v^{n+1/2}) in pending_work_ for step n + 1.
void Model::step(std::uint64_t n, double dt, const double* adr_global, bool want_energy) {
  using Clock = std::chrono::steady_clock;
  const auto t_begin = Clock::now();
  computeForces(cfg_.energy && want_energy);
  const auto t_force = Clock::now();
  double external = 0;
  const bool past = !first_step_;  // no interval before t_0
  double wa = 0;                   // A: f^n . du^{n-1} (x 1/2 dt V below where it is a velocity)
  // Coupling: the embedded particles moved by emb_du_ before this step, against f^n now
  // (at step 0 too: a displacement that reaches them before t_0 is work, as at any step).
  double we = 0;
  for (std::size_t p = 0; p < embedded_sites_.size(); ++p)
    for (int d = 0; d < 3; ++d) we -= f_[d][embedded_sites_[p]] * emb_du_[3 * p + d];
  // Bond forces on the prescribed components (their motion's work, in integrate()).
  for (std::size_t i = 0; i < prescribed_.size(); ++i)
    for (int d = 0; d < 3; ++d) prescribed_f_[3 * i + d] = f_[d][prescribed_[i].site];
  for (const auto& b : body_)
    for (int d = 0; d < 3; ++d) f_[d][b.site] += b.value[d];
  const Row* rows = rows_.data();
  const int nrows = static_cast<int>(rows_.size());
  const std::uint8_t* fm = free_mask_.data();
  double* row_w = row_w_.data();
  double impulse = 0;  // sum f_ext^2 / mass density
  // External force densities f_ext = f - fb on the free components, dotted with v (rows).
  auto externalPower = [&]() {
    double w = 0;
#pragma omp parallel for schedule(static)
    for (int r = 0; r < nrows; ++r) {
      double s = 0;
      for (std::uint32_t i = 0; i < rows[r].length; ++i) {
        const std::size_t g = rows[r].start + i;
        for (int d = 0; d < 3; ++d)
          if (fm[g] & (1u << d)) s += fb_[d][g] * v_[d][g];
      }
      row_w[r] = s;
    }
    for (int r = 0; r < nrows; ++r) w += row_w[r];
    return w;
  };
  auto bodyPower = [&]() {
    double w = 0;
    for (const auto& b : body_)
      for (int d = 0; d < 3; ++d)
        if (fm[b.site] & (1u << d)) w += b.value[d] * v_[d][b.site];
    return w;
  };
  if (external_forces) {
    for (int d = 0; d < 3; ++d)
      if (fb_[d].size() != sites_) fb_[d].assign(sites_, 0.0);
    for (const auto& row : rows_)
      for (int d = 0; d < 3; ++d)
        std::copy(f_[d].begin() + row.start, f_[d].begin() + row.start + row.length, fb_[d].begin() + row.start);
    const auto t_ext = Clock::now();
    external_forces(f_);
    external = std::chrono::duration<double>(Clock::now() - t_ext).count();
    // fb_ <- f_ext (rows), sum |f_ext|^2 / mass density on the free components, and (past
    // steps) the power f_ext . v of A in the same pass (each sum in the order of externalPower).
    const double* lam = cfg_.adr ? lambda_.data() : nullptr;
    const double rho = cfg_.density;
    double* row_p = row_num_.data();  // scratch: the ADR sums are written in integrate()
#pragma omp parallel for schedule(static)
    for (int r = 0; r < nrows; ++r) {
      double q = 0, w = 0;
      for (std::uint32_t i = 0; i < rows[r].length; ++i) {
        const std::size_t g = rows[r].start + i;
        for (int d = 0; d < 3; ++d) {
          const double fe = f_[d][g] - fb_[d][g];
          fb_[d][g] = fe;
          if (fm[g] & (1u << d)) {
            q += fe * fe / (lam ? lam[g] : rho);
            w += fe * v_[d][g];
          }
        }
      }
      row_w[r] = q;
      row_p[r] = w;
    }
    for (int r = 0; r < nrows; ++r) impulse += row_w[r];
    if (past) {
      double w = 0;
      for (int r = 0; r < nrows; ++r) w += row_p[r];
      wa += w;
    }
  }
  for (const auto& b : body_)
    for (int d = 0; d < 3; ++d)
      if (fm[b.site] & (1u << d)) impulse += b.value[d] * b.value[d] / (cfg_.adr ? lambda_[b.site] : cfg_.density);
  sums_.impulse = 0.5 * dt * dt * impulse * volume_;
  if (past) wa += bodyPower();
  integrate(n, dt, adr_global);  // + the prescribed components' work (bc_work_a_, bc_work_b_)
  double wb = bodyPower();
  if (external_forces) wb += externalPower();
  sums_.work = pending_work_ + 0.5 * (wa * dt + we) * volume_ + bc_work_a_;
  pending_work_ = 0.5 * wb * dt * volume_ + bc_work_b_;
  const auto t_end = Clock::now();
  phase_.force_s += std::chrono::duration<double>(t_force - t_begin).count();
  phase_.external_s += external;
  phase_.update_s += std::chrono::duration<double>(t_end - t_force).count() - external;
  ++phase_.steps;
}

void Model::integrate(std::uint64_t n, double dt, const double* adr_global) {
  // Force on the prescribed layers from the body (reaction), before they are overwritten.
  std::array<double, 3> bf{0, 0, 0};
  for (const auto& p : prescribed_)
    for (int d = 0; d < 3; ++d)
      if (p.mask & (1u << d)) bf[d] += f_[d][p.site] * volume_;
  sums_.boundary_force = bf;

  double* __restrict ux = u_[0].data();
  double* __restrict uy = u_[1].data();
  double* __restrict uz = u_[2].data();
  double* __restrict vx = v_[0].data();
  double* __restrict vy = v_[1].data();
  double* __restrict vz = v_[2].data();
  const double* __restrict fx = f_[0].data();
  const double* __restrict fy = f_[1].data();
  const double* __restrict fz = f_[2].data();
  const std::uint8_t* __restrict fm = free_mask_.data();
  const Row* rows = rows_.data();
  const int nrows = static_cast<int>(rows_.size());
  double* row_k = row_k_.data();

  if (!cfg_.adr) {
    // Central difference (eq. 12-13) as leapfrog: v^{n+1/2} = v^{n-1/2} + dt f^n/rho,
    // u^{n+1} = u^n + dt v^{n+1/2}; the first step starts from v^0 with a half kick.
    const double kick = (first_step_ ? 0.5 : 1.0) * dt / cfg_.density;
    const double wk = first_step_ ? 0.0 : 0.5;  // v^n = (v^{n-1/2} + v^{n+1/2})/2
#pragma omp parallel for schedule(static)
    for (int r = 0; r < nrows; ++r) {
      const std::size_t g0 = rows[r].start;
      const int len = static_cast<int>(rows[r].length);
      double k = 0;
#pragma omp simd reduction(+ : k)
      for (int i = 0; i < len; ++i) {
        const std::size_t g = g0 + i;
        const unsigned m = fm[g];
        const double ax = (m & 1u) ? kick * fx[g] : 0.0;
        const double ay = (m & 2u) ? kick * fy[g] : 0.0;
        const double az = (m & 4u) ? kick * fz[g] : 0.0;
        const double nvx = vx[g] + ax, nvy = vy[g] + ay, nvz = vz[g] + az;
        const double cx = vx[g] + wk * ax, cy = vy[g] + wk * ay, cz = vz[g] + wk * az;
        k += cx * cx + cy * cy + cz * cz;
        vx[g] = nvx; vy[g] = nvy; vz[g] = nvz;
        ux[g] = (m & 1u) ? ux[g] + dt * nvx : ux[g];
        uy[g] = (m & 2u) ? uy[g] + dt * nvy : uy[g];
        uz[g] = (m & 4u) ? uz[g] + dt * nvz : uz[g];
      }
      row_k[r] = k;
    }
    double k = 0;
    for (int r = 0; r < nrows; ++r) k += row_k[r];
    sums_.kinetic = 0.5 * cfg_.density * volume_ * k;
    sums_.kinetic_mass = sums_.kinetic;
  } else {
    // Adaptive dynamic relaxation (Kilic & Madenci 2010): damping c_n = 2 sqrt(num/den) from
    // the Rayleigh-quotient sums of the previous step (global over modules when given).
    double num = adr_prev_num_, den = adr_prev_den_;
    bool have = adr_have_prev_;
    if (adr_global) { num = adr_global[0]; den = adr_global[1]; have = true; }
    adr_c_ = (have && den > 0 && num > 0) ? 2.0 * std::sqrt(num / den) : 0.0;
    const double cdt = adr_c_ * dt;
    const double a1 = first_step_ ? 0.0 : (2.0 - cdt) / (2.0 + cdt);
    const double a2 = first_step_ ? 0.5 * dt : 2.0 * dt / (2.0 + cdt);
    const double* __restrict lam = lambda_.data();
    double* __restrict px = fprev_[0].data();
    double* __restrict py = fprev_[1].data();
    double* __restrict pz = fprev_[2].data();
    double* row_num = row_num_.data();
    double* row_den = row_den_.data();
    double* row_w = row_w_.data();
#pragma omp parallel for schedule(static)
    for (int r = 0; r < nrows; ++r) {
      const std::size_t g0 = rows[r].start;
      const int len = static_cast<int>(rows[r].length);
      double sn = 0, sd = 0, k = 0, km = 0;
#pragma omp simd reduction(+ : sn, sd, k, km)
      for (int i = 0; i < len; ++i) {
        const std::size_t g = g0 + i;
        const unsigned m = fm[g];
        const double il = 1.0 / lam[g];
        double* uu[3] = {ux, uy, uz};
        double* vv[3] = {vx, vy, vz};
        const double* ff[3] = {fx, fy, fz};
        double* pp[3] = {px, py, pz};
        for (int d = 0; d < 3; ++d) {
          if (!(m & (1u << d))) continue;
          const double a = ff[d][g] * il;
          const double vo = vv[d][g];
          const double k1 = vo != 0.0 ? -(a - pp[d][g]) / (dt * vo) : 0.0;  // local stiffness 1K_ii
          const double uo = uu[d][g];
          sn += uo * k1 * uo;
          sd += uo * uo;
          pp[d][g] = a;
          const double vn = a1 * vo + a2 * a;
          k += vn * vn;
          km += lam[g] * vn * vn;
          vv[d][g] = vn;
          uu[d][g] = uo + dt * vn;
        }
      }
      row_num[r] = sn; row_den[r] = sd; row_k[r] = k; row_w[r] = km;
    }
    double sn = 0, sd = 0, k = 0, km = 0;
    for (int r = 0; r < nrows; ++r) { sn += row_num_[r]; sd += row_den_[r]; k += row_k_[r]; km += row_w_[r]; }
    sums_.adr_num = sn; sums_.adr_den = sd;
    adr_prev_num_ = sn; adr_prev_den_ = sd; adr_have_prev_ = true;
    sums_.kinetic = 0.5 * cfg_.density * volume_ * k;  // fictitious, for monitoring
    sums_.kinetic_mass = 0.5 * volume_ * km;
  }

  // Prescribed components at t_{n+1} = (n+1) dt (never accumulated); their motion does the
  // work -f_bond . du V on the body.
  const double t1 = static_cast<double>(n + 1) * dt;
  double wpa = 0, wpb = 0;
  for (std::size_t i = 0; i < prescribed_.size(); ++i) {
    const auto& p = prescribed_[i];
    for (int d = 0; d < 3; ++d) {
      if (!(p.mask & (1u << d))) continue;
      const double u0 = u_[d][p.site];
      switch (p.type) {
        case BcType::Fixed: u_[d][p.site] = 0; v_[d][p.site] = 0; break;
        case BcType::Displacement: u_[d][p.site] = p.value[d]; v_[d][p.site] = 0; break;
        case BcType::Velocity: u_[d][p.site] = p.value[d] * t1; v_[d][p.site] = p.value[d]; break;
      }
      const double du = u_[d][p.site] - u0;
      wpa -= prescribed_f_[3 * i + d] * prescribed_du_[3 * i + d];  // [t_{n-1}, t_n], f^n half
      wpb -= prescribed_f_[3 * i + d] * du;                         // [t_n, t_{n+1}], f^n half
      prescribed_du_[3 * i + d] = du;
    }
  }
  bc_work_a_ = 0.5 * wpa * volume_;
  bc_work_b_ = 0.5 * wpb * volume_;
  first_step_ = false;
}

}  // namespace floe::pd
