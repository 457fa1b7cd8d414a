// Linear potential flow of finite depth under the PD ice sheet (docs/water.md).
#include "water_flow.hpp"

#include <fmt/format.h>
#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "contact.hpp"
#include "floe/checkpoint.hpp"

namespace floe::pd {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Smallest m >= n whose prime factors are 2, 3, 5 (and a multiple of 4 above 8: kissfft's fast
// real transform).
int fftSize(int n) {
  for (int m = std::max(n, 1);; ++m) {
    if (m > 8 && m % 4 != 0) continue;
    int r = m;
    for (int p : {2, 3, 5})
      while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
}

double norm2(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

}  // namespace

FlowOptions parseFlow(const floe::Params& p) {
  FlowOptions o;
  o.on = true;
  o.depth = p.number("depth", floe::Range::positive());
  if (p.has("margin")) {
    if (p.node()["margin"].IsSequence()) {
      const auto m = p.numbers("margin", 2, floe::Range::nonNegative());
      o.margin[0] = m[0];
      o.margin[1] = m[1];
    } else {
      o.margin[0] = o.margin[1] = p.number("margin", floe::Range::nonNegative());
    }
  }
  if (p.has("sponge")) o.sponge = p.number("sponge", floe::Range::positive());
  o.damping = p.number("damping", o.damping, floe::Range::nonNegative());
  o.tolerance = p.number("tolerance", o.tolerance, floe::Range{1e-15, 1e-2, false, false});
  o.max_iterations = static_cast<int>(p.integer("max_iterations", o.max_iterations, 1, 100000));
  o.fourier_preconditioner = p.choice("preconditioner", "fourier", {"fourier", "none"}) == "fourier";
  p.finish();
  return o;
}

std::vector<double> spongeRamp(int n, int first, int count, double dx, double margin, double width) {
  std::vector<double> s(n, 0.0);
  if (!(width > 0)) return s;
  for (int i = 0; i < n; ++i) {
    long best = 1L << 40;
    for (long sh : {-static_cast<long>(n), 0L, static_cast<long>(n)}) {
      const long j = i + sh, a = first, b = first + count - 1;
      best = std::min(best, j < a ? a - j : j > b ? j - b : 0L);
    }
    s[i] = std::clamp((static_cast<double>(best) * dx - (margin - width)) / width, 0.0, 1.0);
  }
  return s;
}

// ---------------------------------------------------------------- SpectralOperator

struct SpectralOperator::Impl {
  Eigen::FFT<double> fx, fy;
  std::vector<std::complex<double>> spec, col, col2;
};

SpectralOperator::SpectralOperator() = default;
SpectralOperator::~SpectralOperator() = default;
SpectralOperator::SpectralOperator(SpectralOperator&&) noexcept = default;
SpectralOperator& SpectralOperator::operator=(SpectralOperator&&) noexcept = default;

void SpectralOperator::setup(int nx, int ny) {
  nx_ = nx;
  ny_ = ny;
  nh_ = nx / 2 + 1;
  impl_ = std::make_unique<Impl>();
  impl_->fx.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  impl_->spec.assign(static_cast<std::size_t>(nh_) * ny_, 0.0);
  impl_->col.assign(ny_, 0.0);
  impl_->col2.assign(ny_, 0.0);
  count_ = 0;
}

void SpectralOperator::apply(const double* in, const std::vector<double>& symbol, double* out) {
  auto& I = *impl_;
  const int nx = nx_, ny = ny_, nh = nh_;
  for (int j = 0; j < ny; ++j) I.fx.fwd(&I.spec[static_cast<std::size_t>(j) * nh], in + static_cast<std::size_t>(j) * nx, nx);
  if (ny > 1) {
    for (int i = 0; i < nh; ++i) {
      for (int j = 0; j < ny; ++j) I.col[j] = I.spec[static_cast<std::size_t>(j) * nh + i];
      I.fy.fwd(I.col2.data(), I.col.data(), ny);
      for (int j = 0; j < ny; ++j) I.col2[j] *= symbol[static_cast<std::size_t>(j) * nh + i];
      I.fy.inv(I.col.data(), I.col2.data(), ny);
      for (int j = 0; j < ny; ++j) I.spec[static_cast<std::size_t>(j) * nh + i] = I.col[j];
    }
  } else {
    for (int i = 0; i < nh; ++i) I.spec[i] *= symbol[i];
  }
  for (int j = 0; j < ny; ++j) I.fx.inv(out + static_cast<std::size_t>(j) * nx, &I.spec[static_cast<std::size_t>(j) * nh], nx);
  ++count_;
}

// ---------------------------------------------------------------- SurfaceFlow

double SurfaceFlow::dtn(double k) const { return k * std::tanh(k * H_); }

void SurfaceFlow::setup(int nx, int ny, double dx, double depth, double rho_w, double g, std::vector<double> gamma,
                        double tolerance, int max_iterations, bool fourier_preconditioner) {
  fourier_pc_ = fourier_preconditioner;
  if (nx < 1 || ny < 1) throw std::runtime_error("pd: water.flow: empty surface grid");
  nx_ = nx;
  ny_ = ny;
  n_ = static_cast<std::size_t>(nx) * ny;
  dx_ = dx;
  H_ = depth;
  rho_w_ = rho_w;
  g_ = g;
  tol_ = tolerance;
  max_it_ = max_iterations;
  op_.setup(nx, ny);
  const int nh = op_.halfWidth();
  symbol_.assign(static_cast<std::size_t>(nh) * ny, 0.0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nh; ++i) {
      const int jj = j <= ny / 2 ? j : j - ny;
      const double kx = 2 * kPi * i / (nx * dx), ky = 2 * kPi * jj / (ny * dx);
      symbol_[static_cast<std::size_t>(j) * nh + i] = dtn(std::hypot(kx, ky));  // G(k) = k tanh(k H)
    }
  precond_.clear();
  c_ref_ = -1;
  gamma_ = gamma.empty() ? std::vector<double>(n_, 0.0) : std::move(gamma);
  if (gamma_.size() != n_) throw std::runtime_error("pd: water.flow: sponge size mismatch");
  for (auto* v : {&phi_, &eta_, &q_, &psi1_, &psi2_, &aprev_, &psi_, &buf_, &gbuf_, &gpsi_}) v->assign(n_, 0.0);
  covered_.assign(n_, 0);
  have_psi_ = 0;
  first_ = true;
  iterations_ = 0;
  residual_ = 0;
}

void SurfaceFlow::applyDtN(const std::vector<double>& in, std::vector<double>& out) {
  out.resize(n_);
  op_.apply(in.data(), symbol_, out.data());
}

void SurfaceFlow::step(double dt, const Ice& ice, std::vector<double>& psi, bool explicit_coupling) {
  const double kick = first_ ? 0.5 * dt : dt;  // the first step's half kick, as PD's leapfrog
  if (first_) applyDtN(phi_, q_);               // q = G phi at t_0
  std::fill(covered_.begin(), covered_.end(), 0);
  for (std::size_t m = 0; m < ice.cell.size(); ++m) {
    covered_[ice.cell[m]] = 1;
    eta_[ice.cell[m]] = ice.w[m];  // eta = w under the ice
  }
  // Open water: d phi/dt = -g eta - gamma phi (the damping centred: phi^{n+-1/2} averaged).
  for (std::size_t c = 0; c < n_; ++c) {
    if (covered_[c]) { psi_[c] = 0; continue; }
    const double gh = 0.5 * gamma_[c] * kick;
    const double pn = ((1 - gh) * phi_[c] - kick * g_ * eta_[c]) / (1 + gh);
    psi_[c] = (pn - phi_[c]) / kick;
  }
  solve(ice, psi, explicit_coupling);  // psi_ on the ice cells, gpsi_ = G psi_
  for (std::size_t c = 0; c < n_; ++c) {
    phi_[c] += kick * psi_[c];
    q_[c] += kick * gpsi_[c];  // G phi^{n+1/2} = G phi^{n-1/2} + kick G psi^n
    // Kinematic condition d eta/dt = G phi - gamma eta (gamma = 0 under the ice, where eta is
    // reset to w at the next step).
    const double ge = 0.5 * gamma_[c] * dt;
    eta_[c] = ((1 - ge) * eta_[c] + dt * q_[c]) / (1 + ge);
  }
  psi2_.swap(psi1_);
  psi1_ = psi_;
  have_psi_ = std::min(2, have_psi_ + 1);
  first_ = false;
}

// Preconditioned CG on the ice cells: (G_II + diag(c)) x = a0 - (G psi_O)_I (implicit), or
// G_II x = a_prev - (G psi_O)_I (explicit staggered). Preconditioner: P (G + c_ref)^{-1} P^T.
void SurfaceFlow::solve(const Ice& ice, std::vector<double>& x, bool explicit_coupling) {
  const std::size_t m = ice.cell.size();
  x.assign(m, 0.0);
  iterations_ = 0;
  residual_ = 0;
  // Reference c for the preconditioner: the mean over the free ice cells.
  double cs = 0;
  std::size_t cn = 0;
  for (std::size_t i = 0; i < m; ++i)
    if (ice.c[i] > 0) { cs += ice.c[i]; ++cn; }
  const double cref = explicit_coupling || cn == 0 ? 0.0 : cs / static_cast<double>(cn);
  if (precond_.empty() || cref != c_ref_) {
    c_ref_ = cref;
    const double k1 = 2 * kPi / (std::max(nx_, ny_) * dx_);
    precond_.resize(symbol_.size());
    for (std::size_t s = 0; s < symbol_.size(); ++s) precond_[s] = 1.0 / (std::max(symbol_[s], dtn(k1)) + cref);
  }
  std::vector<double> cop(m), rhs(m), r(m), z(m), p(m), ap(m);
  for (std::size_t i = 0; i < m; ++i) {
    cop[i] = explicit_coupling ? 0.0 : ice.c[i];
    rhs[i] = explicit_coupling ? aprev_[ice.cell[i]] : ice.a0[i];
    x[i] = have_psi_ >= 2 ? 2 * psi1_[ice.cell[i]] - psi2_[ice.cell[i]] : have_psi_ == 1 ? psi1_[ice.cell[i]] : 0.0;
  }
  if (explicit_coupling && m == n_) {
    // Ice everywhere on the periodic grid: the water cannot heave as a whole (G(0) = 0), the
    // mean of the given acceleration is not the water's.
    double mean = 0;
    for (double v : rhs) mean += v;
    mean /= static_cast<double>(m);
    for (double& v : rhs) v -= mean;
  }
  // G (psi_O + x0) in one transform: the open-water part of the right-hand side and A x0.
  buf_ = psi_;
  for (std::size_t i = 0; i < m; ++i) buf_[ice.cell[i]] = x[i];
  op_.apply(buf_.data(), symbol_, gpsi_.data());
  double scale = 0, g2 = 0, c2 = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const double gi = gpsi_[ice.cell[i]];
    r[i] = rhs[i] - gi - cop[i] * x[i];
    scale += rhs[i] * rhs[i];
    g2 += gi * gi;
    c2 += cop[i] * x[i] * cop[i] * x[i];
  }
  scale = std::sqrt(std::max({scale, g2, c2}));
  auto precondition = [&](const std::vector<double>& in, std::vector<double>& out) {
    if (!fourier_pc_) { out = in; return; }
    std::fill(buf_.begin(), buf_.end(), 0.0);
    for (std::size_t i = 0; i < m; ++i) buf_[ice.cell[i]] = in[i];
    op_.apply(buf_.data(), precond_, gbuf_.data());
    for (std::size_t i = 0; i < m; ++i) out[i] = gbuf_[ice.cell[i]];
  };
  auto dot = [](const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
    return s;
  };
  if (m > 0 && scale > 0) {
    const double tol = tol_ * scale;
    double rn = norm2(r);
    if (rn > tol) {
      precondition(r, z);
      p = z;
      double rz = dot(r, z);
      while (true) {
        std::fill(buf_.begin(), buf_.end(), 0.0);
        for (std::size_t i = 0; i < m; ++i) buf_[ice.cell[i]] = p[i];
        op_.apply(buf_.data(), symbol_, gbuf_.data());  // G p on the whole grid
        for (std::size_t i = 0; i < m; ++i) ap[i] = gbuf_[ice.cell[i]] + cop[i] * p[i];
        const double alpha = rz / dot(p, ap);
        for (std::size_t i = 0; i < m; ++i) {
          x[i] += alpha * p[i];
          r[i] -= alpha * ap[i];
        }
        for (std::size_t c = 0; c < n_; ++c) gpsi_[c] += alpha * gbuf_[c];
        ++iterations_;
        rn = norm2(r);
        if (rn <= tol) break;
        if (iterations_ >= max_it_ || !std::isfinite(rn)) {
          const std::string buf = fmt::format(
              "pd: water.flow: the pressure solve did not converge in {} iterations (relative residual {:.3g}, "
              "tolerance {:.3g}): raise water.flow.max_iterations or the tolerance",
              iterations_, rn / scale, tol_);
          throw std::runtime_error(buf);
        }
        precondition(r, z);
        const double rz1 = dot(r, z);
        const double beta = rz1 / rz;
        rz = rz1;
        for (std::size_t i = 0; i < m; ++i) p[i] = z[i] + beta * p[i];
      }
    }
    residual_ = rn / scale;
  }
  for (std::size_t i = 0; i < m; ++i) {
    psi_[ice.cell[i]] = x[i];
    if (explicit_coupling) aprev_[ice.cell[i]] = ice.a0[i] - ice.c[i] * x[i];  // the ice's acceleration now
  }
}

double SurfaceFlow::energy(const std::vector<std::uint8_t>& mask) const {
  double e = 0;
  for (std::size_t c = 0; c < n_; ++c)
    if (mask.empty() || mask[c]) e += phi_[c] * q_[c] + g_ * eta_[c] * eta_[c];
  return 0.5 * rho_w_ * e * dx_ * dx_;
}

void SurfaceFlow::saveState(floe::CheckpointWriter& w, const std::string& prefix) const {
  w.put(prefix + "_phi", phi_);
  w.put(prefix + "_eta", eta_);
  w.put(prefix + "_q", q_);
  w.put(prefix + "_psi1", psi1_);
  w.put(prefix + "_psi2", psi2_);
  w.put(prefix + "_aprev", aprev_);
  w.flag(prefix + "_first", first_);
  w.integer(prefix + "_previous_psi", have_psi_);
  w.integer(prefix + "_cg_iterations", iterations_);
  w.scalar(prefix + "_cg_residual", residual_);
  w.integer(prefix + "_grid_nx", nx_);
  w.integer(prefix + "_grid_ny", ny_);
}

void SurfaceFlow::restoreState(const floe::CheckpointReader& r, const std::string& prefix) {
  if (!r.has(prefix + "_phi"))
    throw std::runtime_error("pd: checkpoint has no water.flow state (written without water.flow)");
  // The layout of the positional array written before issue 14.
  const floe::CheckpointLegacy s(r, prefix + "_state",
                                 {prefix + "_first", prefix + "_previous_psi", prefix + "_cg_iterations",
                                  prefix + "_cg_residual", prefix + "_grid_nx", prefix + "_grid_ny"});
  const std::int64_t nx = s.integer(prefix + "_grid_nx"), ny = s.integer(prefix + "_grid_ny");
  if (nx != nx_ || ny != ny_) {
    const std::string buf = fmt::format("pd: checkpoint's water.flow grid is {} x {} cells, this scene's {} x {}",
                                        (long long)nx, (long long)ny, nx_, ny_);
    throw std::runtime_error(buf);
  }
  r.get(prefix + "_phi", phi_);
  r.get(prefix + "_eta", eta_);
  r.get(prefix + "_q", q_);
  r.get(prefix + "_psi1", psi1_);
  r.get(prefix + "_psi2", psi2_);
  r.get(prefix + "_aprev", aprev_);
  first_ = s.flag(prefix + "_first");
  have_psi_ = static_cast<int>(s.integer(prefix + "_previous_psi"));
  iterations_ = static_cast<int>(s.integer(prefix + "_cg_iterations"));
  residual_ = s.scalar(prefix + "_cg_residual");
}

// ---------------------------------------------------------------- WaterFlow

void WaterFlow::setup(const Model& m, const WaterOptions& water) {
  if (!options.on) return;
  const Config& cfg = m.config();
  if (cfg.dimension != 3) throw std::runtime_error("pd: water.flow needs dimension 3");
  if (cfg.adr) throw std::runtime_error("pd: water.flow needs the explicit solver (solver: adr has no water inertia)");
  if (!m.embeddedSites().empty())
    throw std::runtime_error("pd: water.flow with embedded (PD-FEM) points is not supported: the water grid covers the PD "
                             "particles only");
  if (!(water.gravity > 0)) throw std::runtime_error("pd: water.flow needs water.gravity > 0");
  dx_ = cfg.dx;
  rho_i_ = cfg.density;
  rho_w_ = water.density;
  g_ = water.gravity;
  // Bottom layer: per lattice column (reference x, y), the real particle with the lowest z.
  struct Col { long ix, iy, iz; std::uint32_t g; };
  std::map<std::pair<long, long>, Col> cols;
  for (std::uint32_t g : m.particleSites()) {
    if (m.embedded(g)) continue;
    const auto x = m.position(g);
    long i[3];
    for (int d = 0; d < 3; ++d) i[d] = std::lround((x[d] - cfg.origin[d]) / dx_ - 0.5);
    auto it = cols.find({i[0], i[1]});
    if (it == cols.end()) cols[{i[0], i[1]}] = {i[0], i[1], i[2], g};
    else if (i[2] < it->second.iz) it->second = {i[0], i[1], i[2], g};
  }
  if (cols.empty()) throw std::runtime_error("pd: water.flow: no particle");
  long lo[2] = {cols.begin()->second.ix, cols.begin()->second.iy}, hi[2] = {lo[0], lo[1]};
  for (const auto& [key, c] : cols) {
    lo[0] = std::min(lo[0], c.ix); hi[0] = std::max(hi[0], c.ix);
    lo[1] = std::min(lo[1], c.iy); hi[1] = std::max(hi[1], c.iy);
  }
  int n[2], mc[2], ni[2];
  for (int d = 0; d < 2; ++d) {
    ni[d] = static_cast<int>(hi[d] - lo[d] + 1);
    mc[d] = static_cast<int>(std::ceil(options.margin[d] / dx_ - 1e-9));
    n[d] = options.cells[d] > 0 ? options.cells[d] : mc[d] > 0 ? fftSize(ni[d] + 2 * mc[d]) : ni[d];
    if (static_cast<double>(n[d]) > 1e5)
      throw std::runtime_error("pd: water.flow.margin: the surface grid would have more than 1e5 cells along an axis");
  }
  if (static_cast<double>(n[0]) * n[1] > 5e7)
    throw std::runtime_error("pd: water.flow: the surface grid would have " + std::to_string(n[0]) + " x " +
                             std::to_string(n[1]) + " cells: use a smaller margin");
  // Sponge: gamma = gamma_max s^2, s the distance beyond the ice's box along x or y (periodic),
  // over the outer `sponge` metres of the margin.
  std::vector<double> gamma(static_cast<std::size_t>(n[0]) * n[1], 0.0);
  std::vector<double> ramp[2];
  for (int d = 0; d < 2; ++d) {
    const double W = options.sponge > 0 ? std::min(options.sponge, options.margin[d]) : options.margin[d];
    ramp[d] = mc[d] > 0 && options.damping > 0 ? spongeRamp(n[d], mc[d], ni[d], dx_, options.margin[d], W)
                                               : std::vector<double>(n[d], 0.0);
  }
  for (int j = 0; j < n[1]; ++j)
    for (int i = 0; i < n[0]; ++i) {
      const double s = std::max(ramp[0][i], ramp[1][j]);
      gamma[static_cast<std::size_t>(j) * n[0] + i] = options.damping * s * s;
    }
  flow_.setup(n[0], n[1], dx_, options.depth, rho_w_, g_, std::move(gamma), options.tolerance, options.max_iterations,
              options.fourier_preconditioner);
  // Bottom sites and their cells (a wrapped column may share a cell only if both are held in z).
  bottom_.clear();
  cell_.clear();
  free_z_.clear();
  std::vector<std::int64_t> owner(static_cast<std::size_t>(n[0]) * n[1], -1);
  for (const auto& [key, c] : cols) {
    const long cx = ((c.ix - lo[0] + mc[0]) % n[0] + n[0]) % n[0];
    const long cy = ((c.iy - lo[1] + mc[1]) % n[1] + n[1]) % n[1];
    const std::size_t cell = static_cast<std::size_t>(cy) * n[0] + static_cast<std::size_t>(cx);
    const bool fz = m.integrated(c.g, 2);
    if (owner[cell] >= 0) {
      if (fz || free_z_[owner[cell]])
        throw std::runtime_error("pd: water.flow: two particle columns share a water cell (the grid wraps onto the sheet)");
      continue;
    }
    owner[cell] = static_cast<std::int64_t>(bottom_.size());
    bottom_.push_back(c.g);
    cell_.push_back(static_cast<std::uint32_t>(cell));
    free_z_.push_back(fz ? 1 : 0);
  }
}

double WaterFlow::stableTimeStep() const {
  if (!options.on) return kInf;
  const double kmax = kPi * std::sqrt(2.0) / dx_;
  return 2.0 / std::sqrt(g_ * kmax * std::tanh(kmax * options.depth));
}

void WaterFlow::apply(const Model& m, std::array<std::vector<double>, 3>& f) {
  if (!options.on) return;
  const auto& u = m.displacement();
  ice_.clear();
  ice_site_.clear();
  const double half = 0.5 * dx_, c = rho_w_ / (rho_i_ * dx_);  // c = rho_w A / m, m = rho_i dx^3, A = dx^2
  for (std::size_t k = 0; k < bottom_.size(); ++k) {
    const std::uint32_t g = bottom_[k];
    if (std::abs(u[0][g]) >= half || std::abs(u[1][g]) >= half) continue;  // left its column: open water
    ice_.cell.push_back(cell_[k]);
    ice_.c.push_back(free_z_[k] ? c : 0.0);
    ice_.a0.push_back(free_z_[k] ? f[2][g] / rho_i_ : 0.0);
    ice_.w.push_back(u[2][g]);
    ice_site_.push_back(g);
  }
  flow_.step(dt_, ice_, psi_);
  force_z_ = 0;
  for (std::size_t i = 0; i < ice_site_.size(); ++i) {
    const double p = -rho_w_ * psi_[i];  // dynamic pressure on the ice bottom [Pa], upward
    f[2][ice_site_[i]] += p / dx_;       // force density p A / V
    force_z_ += p * dx_ * dx_;
    max_pressure_ = std::max(max_pressure_, std::abs(p));
  }
  covered_ = static_cast<std::int64_t>(ice_site_.size());
  max_iterations_ = std::max<std::int64_t>(max_iterations_, flow_.iterations());
}

void WaterFlow::scalars(floe::Scalars& out) const {
  if (!options.on) return;
  out.set("water_flow_force_z_N", force_z_);
  out.set("water_flow_iterations", flow_.iterations());
  out.set("water_flow_energy_J", flow_.energy());
}

void WaterFlow::results(std::map<std::string, double>& r) const {
  if (!options.on) return;
  r["water_flow_max_iterations"] = static_cast<double>(max_iterations_);
  r["water_flow_max_pressure_Pa"] = max_pressure_;
  r["water_flow_grid_cells"] = static_cast<double>(flow_.nx()) * flow_.ny();
}

void WaterFlow::saveState(floe::CheckpointWriter& w) const {
  if (!options.on) return;
  flow_.saveState(w, "water_flow");
  w.scalar("water_flow_force_z_N", force_z_);
  w.scalar("water_flow_max_pressure_Pa", max_pressure_);
  w.integer("water_flow_max_iterations", max_iterations_);
  w.integer("water_flow_covered_cells", covered_);
}

void WaterFlow::restoreState(const floe::CheckpointReader& r) {
  if (!options.on) {
    if (r.has("water_flow_phi"))
      throw std::runtime_error("pd: checkpoint has water.flow state, this scene has no water.flow");
    return;
  }
  flow_.restoreState(r, "water_flow");
  // The layout of the positional array written before issue 14.
  const floe::CheckpointLegacy s(r, "water_flow_diagnostics",
                                 {"water_flow_force_z_N", "water_flow_max_pressure_Pa", "water_flow_max_iterations",
                                  "water_flow_covered_cells"});
  force_z_ = s.scalar("water_flow_force_z_N");
  max_pressure_ = s.scalar("water_flow_max_pressure_Pa");
  max_iterations_ = s.integer("water_flow_max_iterations");
  covered_ = s.integer("water_flow_covered_cells");
}

}  // namespace floe::pd
