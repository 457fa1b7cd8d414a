// Ship-ice physics of the PD module: gravity/buoyancy (eq. 19-21) and hull contact (eq. 22-28).
#include "contact.hpp"

#include "triangle_geometry.hpp"

#include "floe/cells.hpp"
#include "floe/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace floe::pd {

WaterOptions parseWater(const floe::Params& p) {
  WaterOptions w;
  w.on = true;
  w.density = p.number("density", w.density, floe::Range::positive());
  w.gravity = p.number("gravity", w.gravity, floe::Range::nonNegative());
  if (p.has("level")) w.level = p.number("level");
  w.drag_coefficient = p.number("drag_coefficient", w.drag_coefficient, floe::Range::closed(0.0, 10.0));
  p.finish();
  return w;
}

ContactOptions parseContact(const floe::Params& p) {
  ContactOptions c;
  c.configured = true;
  c.csh_factor = p.number("csh_factor", c.csh_factor, floe::Range::positive());
  c.friction = p.number("friction", c.friction, floe::Range::nonNegative());
  c.radius_factor = p.number("radius_factor", c.radius_factor, floe::Range::closed(0.05, 2.0));
  c.crushing_pressure = p.number("crushing_pressure", c.crushing_pressure, floe::Range::nonNegative());
  c.crushing_at_contact = p.choice("crushing_failure", "bonds", {"bonds", "contact"}) == "contact";
  if (c.crushing_at_contact && !(c.crushing_pressure > 0))
    throw floe::ConfigError(p.keyPath("crushing_failure"), "'contact' needs a crushing_pressure > 0 (the crushing "
                                                           "limit is then the only failure at the contact)");
  p.finish();
  return c;
}

void ShipIce::setup(const Model& m) {
  const Config& cfg = m.config();
  dx_ = cfg.dx;
  V_ = m.particleVolume();
  rho_ = cfg.density;
  c_ = m.micromodulus();
  if ((water.on || contact.configured) && cfg.dimension != 3)
    throw std::runtime_error("pd: water and contact need dimension 3");
  sites_.clear();
  for (int d = 0; d < 3; ++d) ref_[d].clear();
  lo_ = {kInf, kInf, kInf};
  hi_ = {-kInf, -kInf, -kInf};
  for (std::uint32_t g : m.particleSites()) {
    if (m.embedded(g)) continue;
    sites_.push_back(g);
    const auto x = m.position(g);
    for (int d = 0; d < 3; ++d) {
      ref_[d].push_back(x[d]);
      lo_[d] = std::min(lo_[d], x[d]);
      hi_[d] = std::max(hi_[d], x[d]);
    }
  }
  if (sites_.empty()) lo_ = hi_ = {0, 0, 0};
  crushing_now_.assign(contact.crushing_at_contact ? m.siteCount() : 0, 0);
  crushing_area_ = V_ / (2 * (contact.radius_factor * dx_));  // as applyContact forms it
  if (water.on) {
    zw_ = water.level;
    if (std::isnan(zw_)) {
      // Floating equilibrium of a sheet of uniform thickness h (bottom zb): rho_i/rho_w h submerged.
      if (!(rho_ < water.density))
        throw std::runtime_error("pd: water.level: ice denser than water does not float; give the level");
      const double zb = lo_[2] - 0.5 * dx_, zt = hi_[2] + 0.5 * dx_;
      zw_ = zb + rho_ / water.density * (zt - zb);
    }
  }
  // Static particle grid by reference position, cells of 2 dx.
  const std::array<double, 3> pcell{2 * dx_, 2 * dx_, 2 * dx_};
  pgrid_.setGeometry(lo_, pcell, CellGrid::cellsCovering(lo_, hi_, pcell[0]));
  pgrid_.build(sites_.size(), [&](std::size_t k, CellGrid::Extent& a, CellGrid::Extent& b) {
    for (int d = 0; d < 3; ++d) a[d] = b[d] = pgrid_.cell(d, ref_[d][k]);
  });
}

double ShipIce::stableTimeStep(const Model& m) const {
  if (!contact.configured && !hull_on_) return kInf;
  // Contact spring of one particle: k = c_sh V^2 / r, mass rho V. Central difference is stable
  // for dt < 2 sqrt(m/k); we report sqrt(m/k), which stays stable with up to 4 triangles
  // pressing on one particle at once (omega grows with the square root of their number).
  const double V = m.particleVolume();
  const double k = contact.csh_factor * m.micromodulus() * V * V / (contact.radius_factor * m.config().dx);
  return std::sqrt(m.config().density * V / k);
}

void ShipIce::adoptHull(const floe::CouplingMesh& mesh) {
  if (floe::cells::fromName(mesh.cell_type) != floe::cells::CellType::Tri3)
    throw std::runtime_error("pd: mesh hull must be fed by a triangle mesh (tri3), got cell type '" + mesh.cell_type +
                             "' (floe-hull's surface)");
  hx_ = mesh.points;
  tris_ = mesh.cells;
  const std::size_t nv = hx_.size() / 3;
  for (auto i : tris_)
    if (i < 0 || static_cast<std::size_t>(i) >= nv) throw std::runtime_error("pd: hull triangle vertex out of range");
  // Orientation: the enclosed volume is positive when the triangles are counter-clockwise seen
  // from outside; otherwise every normal is flipped.
  double vol = 0;
  for (std::size_t t = 0; t + 2 < tris_.size(); t += 3) {
    const double* a = &hx_[3 * tris_[t]];
    const double* b = &hx_[3 * tris_[t + 1]];
    const double* c = &hx_[3 * tris_[t + 2]];
    vol += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  flip_ = vol < 0;
  vowner_.assign(nv, 0xffffffffu);
  for (std::size_t t = 0; t < tris_.size() / 3; ++t)
    for (int k = 0; k < 3; ++k)
      if (vowner_[tris_[3 * t + k]] == 0xffffffffu) vowner_[tris_[3 * t + k]] = static_cast<std::uint32_t>(t);
  hprev_ = hx_;
  hvel_.assign(hx_.size(), 0.0);
  vforce_.assign(hx_.size(), 0.0);
  tn_.assign(tris_.size(), 0.0);
  have_prev_ = false;
  hull_on_ = !tris_.empty();
}

floe::CouplingMesh ShipIce::hullMesh() const {
  floe::CouplingMesh m;
  m.points = hx_;
  m.cell_type = floe::cells::name(floe::cells::CellType::Tri3);
  m.cells = tris_;
  return m;
}

void ShipIce::setHullPositions(std::span<const double> v) {
  if (v.size() != hx_.size())
    throw std::runtime_error("pd: hull.position has " + std::to_string(v.size()) + " values, expected " +
                             std::to_string(hx_.size()));
  for (double x : v)
    if (!std::isfinite(x)) throw std::runtime_error("pd: hull.position is not finite");
  hprev_.swap(hx_);
  hx_.assign(v.begin(), v.end());
  if (have_prev_ && dt_ > 0)
    for (std::size_t i = 0; i < hx_.size(); ++i) hvel_[i] = (hx_[i] - hprev_[i]) / dt_;
  have_prev_ = true;
}

void ShipIce::hullForce(std::span<double> v) const {
  if (v.size() != vforce_.size()) throw std::runtime_error("pd: hull.force size mismatch");
  std::copy(vforce_.begin(), vforce_.end(), v.begin());
}

void ShipIce::apply(const Model& m, std::array<std::vector<double>, 3>& f) {
  if (water.on) applyWater(m, f);
  if (hull_on_) applyContact(m, f);
}

// Eq. 19-21: b_z = -g rho_i + g rho_w l_w / d, l_w the immersed height of the particle (a cube of
// side d = dx centred at its current z). Optional drag (drag_coefficient > 0): a broken-off
// particle pushed by the hull is slowed by the water instead of flying on at its rebound speed.
void ShipIce::applyWater(const Model& m, std::array<std::vector<double>, 3>& f) {
  const auto& uz = m.displacement()[2];
  double* fz = f[2].data();
  if (water.drag_coefficient > 0) {
    const auto& v = m.velocity();
    const double *vx = v[0].data(), *vy = v[1].data(), *vz = v[2].data();
    double *fx = f[0].data(), *fy = f[1].data();
    const double k = 0.5 * water.density * water.drag_coefficient / dx_, d = dx_, zw = zw_;
    const std::size_t n = sites_.size();
    const double* zr = ref_[2].data();
    const std::uint32_t* s = sites_.data();
#pragma omp parallel for schedule(static)
    for (std::size_t q = 0; q < n; ++q) {
      const std::uint32_t gi = s[q];
      const double lw = std::clamp(zw - (zr[q] + uz[gi] - 0.5 * d), 0.0, d);
      const double a = vx[gi], b = vy[gi], c = vz[gi];
      const double w = k * (lw / d) * std::sqrt(a * a + b * b + c * c);
      fx[gi] -= w * a;
      fy[gi] -= w * b;
      fz[gi] -= w * c;
    }
  }
  const double g = water.gravity, ri = rho_, rw = water.density, d = dx_, zw = zw_;
  double sum = 0;
  const std::size_t n = sites_.size();
  const double* zr = ref_[2].data();
  const std::uint32_t* s = sites_.data();
#pragma omp parallel for schedule(static) reduction(+ : sum)
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t gi = s[k];
    const double z = zr[k] + uz[gi];
    const double lw = std::clamp(zw - (z - 0.5 * d), 0.0, d);
    const double b = g * (-ri + rw * lw / d);
    fz[gi] += b;
    sum += b;
  }
  buoy_z_ = sum * V_;
}

// Largest displacement per direction of the sites: the reference grid is searched that much wider.
std::array<double, 3> ShipIce::maxDisplacement(const Model& m) const {
  const auto& u = m.displacement();
  double a0 = 0, a1 = 0, a2 = 0;
  const std::size_t n = sites_.size();
  const std::uint32_t* s = sites_.data();
  const double *ux = u[0].data(), *uy = u[1].data(), *uz = u[2].data();
#pragma omp parallel for schedule(static) reduction(max : a0, a1, a2)
  for (std::size_t k = 0; k < n; ++k) {
    a0 = std::max(a0, std::abs(ux[s[k]]));
    a1 = std::max(a1, std::abs(uy[s[k]]));
    a2 = std::max(a2, std::abs(uz[s[k]]));
  }
  return {a0, a1, a2};
}

// Active triangles (act_): bounding box (+ r) overlaps [ilo, ihi], where particles can be now;
// their unit outward normals (tn_) and the overlap region [glo, ghi]. False: none active.
bool ShipIce::findActiveTriangles(const std::array<double, 3>& ilo, const std::array<double, 3>& ihi, double r,
                                  std::array<double, 3>& glo, std::array<double, 3>& ghi) {
  act_.clear();
  glo = {kInf, kInf, kInf};
  ghi = {-kInf, -kInf, -kInf};
  const std::size_t nt = tris_.size() / 3;
  for (std::size_t t = 0; t < nt; ++t) {
    const double* A = &hx_[3 * tris_[3 * t]];
    const double* B = &hx_[3 * tris_[3 * t + (flip_ ? 2 : 1)]];
    const double* C = &hx_[3 * tris_[3 * t + (flip_ ? 1 : 2)]];
    bool overlap = true;
    std::array<double, 3> tl, th;
    for (int d = 0; d < 3; ++d) {
      tl[d] = std::min({A[d], B[d], C[d]}) - r;
      th[d] = std::max({A[d], B[d], C[d]}) + r;
      overlap = overlap && th[d] >= ilo[d] && tl[d] <= ihi[d];
    }
    if (!overlap) continue;
    if (!triangleUnitNormal(A, B, C, &tn_[3 * t])) continue;
    act_.push_back(static_cast<std::uint32_t>(t));
    for (int d = 0; d < 3; ++d) {
      glo[d] = std::min(glo[d], std::max(tl[d], ilo[d]));
      ghi[d] = std::max(ghi[d], std::min(th[d], ihi[d]));
    }
  }
  return !act_.empty();
}

// Grid of the active triangles, each widened by r, over [glo, ghi]: cells of max(dx, 0.5 m),
// widened by 1.5 until there are at most 2e6 of them.
void ShipIce::buildTriangleGrid(const std::array<double, 3>& glo, const std::array<double, 3>& ghi, double r) {
  double h = std::max(dx_, 0.5);
  auto count = [&] {
    const auto n = CellGrid::cellsCovering(glo, ghi, h);
    return static_cast<std::size_t>(n[0]) * n[1] * n[2];
  };
  while (count() > 2000000) h *= 1.5;
  tgrid_.setGeometry(glo, {h, h, h}, CellGrid::cellsCovering(glo, ghi, h));
  tgrid_.build(
      act_.size(),
      [&](std::size_t q, CellGrid::Extent& a, CellGrid::Extent& b) {
        const std::uint32_t t = act_[q];
        for (int d = 0; d < 3; ++d) {
          const double x0 = hx_[3 * tris_[3 * t] + d], x1 = hx_[3 * tris_[3 * t + 1] + d], x2 = hx_[3 * tris_[3 * t + 2] + d];
          a[d] = tgrid_.cell(d, std::min({x0, x1, x2}) - r);
          b[d] = tgrid_.cell(d, std::max({x0, x1, x2}) + r);
        }
      },
      act_.data());
}

// The contact point of particle P with triangle t (eq. 22-27 and the edge/vertex extension):
// false if there is none; else the force direction, the distance and the hull weights.
bool ShipIce::contactPoint(const double* p, std::uint32_t t, double r, ContactPoint& c) const {
  c.v[0] = tris_[3 * t];
  c.v[1] = tris_[3 * t + (flip_ ? 2 : 1)];
  c.v[2] = tris_[3 * t + (flip_ ? 1 : 2)];
  const double* A = &hx_[3 * c.v[0]];
  const double* B = &hx_[3 * c.v[1]];
  const double* C = &hx_[3 * c.v[2]];
  const double* n = &tn_[3 * t];
  // Stage 1 (eq. 22-23): signed distance from the plane, outward positive.
  const double s = signedPlaneDistance(p, A, n);
  if (!(s < r && s > -r)) return false;
  // Stage 2 (eq. 24-27): the projection Q inside the triangle.
  double Q[3];
  bool inside = false;
  if (!projectOntoTriangle(p, A, B, C, n, s, Q, c.w, inside)) return false;
  if (inside) {
    for (int d = 0; d < 3; ++d) c.dir[d] = n[d];
    c.dist = s;
    return true;
  }
  // Extension (not in the paper): outside the hull (s > 0), the particle may be in the region of
  // an edge or vertex, where no face's two-stage test holds (the gap above a convex edge such as
  // the stem, through which particles would enter the hull). There the force acts along P - X,
  // X the closest point of the triangle, with the same law in |P - X|; each edge is handled by
  // one of its two triangles (the one that runs it from the lower to the higher vertex index),
  // each vertex by one triangle: the force is continuous and counted once on a convex hull.
  if (!(s > 0)) return false;
  TriangleClosest h;
  closestPointOnTriangleBoundary(p, A, B, C, h);
  if (h.feature == TriangleFeature::none) return false;  // no finite distance
  const bool owned = h.feature == TriangleFeature::vertex ? vowner_[c.v[h.index]] == t
                                                          : c.v[h.index] < c.v[(h.index + 1) % 3];
  if (!owned) return false;
  c.dist = std::sqrt(h.dist2);
  if (!(c.dist < r) || !(c.dist > 0)) return false;
  for (int d = 0; d < 3; ++d) {
    c.dir[d] = (p[d] - h.x[d]) / c.dist;
    c.w[d] = h.w[d];
  }
  return true;
}

// The contact law on one pair: eq. 28 (capped at the crushing force), Coulomb friction; adds the
// force density to particle g and the reaction to the triangle's vertices.
void ShipIce::applyContactLaw(const ContactLaw& law, const std::array<std::vector<double>, 3>& vel, std::uint32_t g,
                              std::uint32_t t, const ContactPoint& c, double* const F[3]) {
  // Eq. 28: repulsive short-range force along the outward normal [N].
  double fn = law.csh * (1 - c.dist / law.r) * V_ * V_;
  if (law.crushing_force > 0 && fn > law.crushing_force) {  // the ice at the contact crushes
    fn = law.crushing_force;
    ++crushing_;
  }
  if (contact.crushing_at_contact && !crushing_now_[g]) {  // its bonds hold until it is overrun
    crushing_now_[g] = 1;
    crush_sites_.push_back(g);
    crush_tris_.push_back(t);
  }
  double Fc[3] = {fn * c.dir[0], fn * c.dir[1], fn * c.dir[2]};
  // Coulomb friction against the tangential velocity relative to the hull at Q.
  if (law.mu > 0 && dt_ > 0) {
    double vr[3];
    for (int d = 0; d < 3; ++d)
      vr[d] = vel[d][g] - (c.w[0] * hvel_[3 * c.v[0] + d] + c.w[1] * hvel_[3 * c.v[1] + d] + c.w[2] * hvel_[3 * c.v[2] + d]);
    const double vn = vr[0] * c.dir[0] + vr[1] * c.dir[1] + vr[2] * c.dir[2];
    const double vt[3] = {vr[0] - vn * c.dir[0], vr[1] - vn * c.dir[1], vr[2] - vn * c.dir[2]};
    const double vtn = std::sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
    if (vtn > 0) {
      // At most the force that stops the sliding within one step (no reversal).
      const double ft = std::min(law.mu * fn, law.mass * vtn / dt_);
      for (int d = 0; d < 3; ++d) Fc[d] -= ft * vt[d] / vtn;
    }
  }
  for (int d = 0; d < 3; ++d) {
    F[d][g] += Fc[d] / V_;
    fsum_[d] += Fc[d];
    vforce_[3 * c.v[0] + d] -= c.w[0] * Fc[d];
    vforce_[3 * c.v[1] + d] -= c.w[1] * Fc[d];
    vforce_[3 * c.v[2] + d] -= c.w[2] * Fc[d];
  }
  max_force_ = std::max(max_force_, std::sqrt(Fc[0] * Fc[0] + Fc[1] * Fc[1] + Fc[2] * Fc[2]));
  ++contacts_;
}

// Every particle whose reference position lies within the grid box [glo, ghi] widened by the
// displacement um, against the triangles of its cell. Flattened: the pair steps are inlined, so
// that the FMA contraction of floe_pd_core (CMakeLists.txt) is that of the one loop they came
// from, and its results bitwise those of before the split (without it they differ in the last bit).
[[gnu::flatten]]
void ShipIce::contactParticles(const Model& m, std::array<std::vector<double>, 3>& f, const ContactLaw& law,
                               const std::array<double, 3>& um, const std::array<double, 3>& glo,
                               const std::array<double, 3>& ghi) {
  const auto& u = m.displacement();
  const auto& vel = m.velocity();
  const double pcell = pgrid_.size(0);
  std::array<int, 3> pa, pb;
  for (int d = 0; d < 3; ++d) {
    pa[d] = pgrid_.cell(d, glo[d] - um[d]);
    pb[d] = pgrid_.cell(d, ghi[d] + um[d]);
    if (ghi[d] + um[d] < lo_[d] - pcell || glo[d] - um[d] > hi_[d] + pcell) return;
  }
  double* const F[3] = {f[0].data(), f[1].data(), f[2].data()};
  ContactPoint c;
  for (int k = pa[2]; k <= pb[2]; ++k)
    for (int j = pa[1]; j <= pb[1]; ++j)
      for (int i = pa[0]; i <= pb[0]; ++i)
        for (const std::uint32_t kk : pgrid_.items(pgrid_.flat(i, j, k))) {
          const std::uint32_t g = sites_[kk];
          const double p[3] = {ref_[0][kk] + u[0][g], ref_[1][kk] + u[1][g], ref_[2][kk] + u[2][g]};
          bool inside = true;
          for (int d = 0; d < 3; ++d) inside = inside && p[d] >= glo[d] && p[d] <= ghi[d];
          if (!inside) continue;
          ++candidates_;
          for (const std::uint32_t t : tgrid_.items(tgrid_.cellOf(p)))
            if (contactPoint(p, t, law.r, c)) applyContactLaw(law, vel, g, t, c, F);
        }
}

void ShipIce::applyContact(const Model& m, std::array<std::vector<double>, 3>& f) {
  std::fill(vforce_.begin(), vforce_.end(), 0.0);
  fsum_ = {0, 0, 0};
  contacts_ = 0;
  candidates_ = 0;
  crushing_ = 0;
  ContactLaw law;
  law.r = contact.radius_factor * dx_;
  law.csh = contact.csh_factor * c_;
  law.mu = contact.friction;
  law.mass = rho_ * V_;
  // The crushing limit per particle: the pressure over its share V / (2r) of the hull surface.
  crushing_area_ = V_ / (2 * law.r);
  law.crushing_force = contact.crushing_pressure * crushing_area_;

  if (contact.crushing_at_contact) {
    for (std::uint32_t g : crush_sites_) crushing_now_[g] = 0;
    prev_crush_sites_.swap(crush_sites_);
    prev_crush_tris_.swap(crush_tris_);
    crush_sites_.clear();
    crush_tris_.clear();
  }
  const std::array<double, 3> um = maxDisplacement(m);
  std::array<double, 3> ilo, ihi;  // where particles can be now (+ r)
  for (int d = 0; d < 3; ++d) {
    ilo[d] = lo_[d] - um[d] - law.r;
    ihi[d] = hi_[d] + um[d] + law.r;
  }
  std::array<double, 3> glo, ghi;
  if (findActiveTriangles(ilo, ihi, law.r, glo, ghi)) {
    buildTriangleGrid(glo, ghi, law.r);
    contactParticles(m, f, law, um, glo, ghi);
  }
  max_candidates_ = std::max(max_candidates_, candidates_);
  max_crushing_area_ = std::max(max_crushing_area_, static_cast<double>(crushing_) * crushing_area_);
  if (contact.crushing_at_contact) findOverrun(m, law.r);
}

void ShipIce::findOverrun(const Model& m, double r) {
  overrun_sites_.clear();
  const auto& u = m.displacement();
  for (std::size_t i = 0; i < prev_crush_sites_.size(); ++i) {
    const std::uint32_t g = prev_crush_sites_[i];
    if (crushing_now_[g]) continue;  // still in contact: its bonds stay
    const std::uint32_t t = prev_crush_tris_[i];
    const double* A = &hx_[3 * tris_[3 * t]];
    const double* B = &hx_[3 * tris_[3 * t + (flip_ ? 2 : 1)]];
    const double* C = &hx_[3 * tris_[3 * t + (flip_ ? 1 : 2)]];
    double n[3], Q[3], w[3];
    if (!triangleUnitNormal(A, B, C, n)) continue;
    const auto x = m.position(g);
    const double p[3] = {x[0] + u[0][g], x[1] + u[1][g], x[2] + u[2][g]};
    const double s = signedPlaneDistance(p, A, n);
    bool inside = false;
    if (!(s <= -r) || !projectOntoTriangle(p, A, B, C, n, s, Q, w, inside) || !inside) continue;  // released
    overrun_sites_.push_back(g);
  }
  overrun_total_ += static_cast<std::int64_t>(overrun_sites_.size());
}

void ShipIce::scalars(floe::Scalars& out) const {
  if (water.on) out.set("buoyancy_force_z_N", buoy_z_);
  if (hull_on_) {
    out.set("contact_force_x_N", fsum_[0]);
    out.set("contact_force_y_N", fsum_[1]);
    out.set("contact_force_z_N", fsum_[2]);
    out.set("contact_pairs", static_cast<double>(contacts_));
    out.set("contact_candidates", static_cast<double>(candidates_));
    if (contact.crushing_pressure > 0)
      out.set("contact_crushing_area_m2", static_cast<double>(crushing_) * crushing_area_);
  }
}

void ShipIce::results(std::map<std::string, double>& r) const {
  if (water.on) r["water_level_m"] = zw_;
  if (hull_on_) {
    r["contact_max_candidates"] = static_cast<double>(max_candidates_);
    r["contact_max_pair_force_N"] = max_force_;
    r["contact_particles_total"] = static_cast<double>(sites_.size());
    if (contact.crushing_pressure > 0) r["contact_max_crushing_area_m2"] = max_crushing_area_;
    if (contact.crushing_at_contact) r["contact_crushed_particles"] = static_cast<double>(overrun_total_);
  }
}

void ShipIce::saveState(floe::CheckpointWriter& w) const {
  w.flag("ship_hull_on", hull_on_);
  w.flag("ship_have_prev", have_prev_);
  w.scalar("ship_buoyancy_z_N", buoy_z_);
  w.scalar("ship_contact_force_sum_x_N", fsum_[0]);
  w.scalar("ship_contact_force_sum_y_N", fsum_[1]);
  w.scalar("ship_contact_force_sum_z_N", fsum_[2]);
  w.integer("ship_contact_pairs", contacts_);
  w.integer("ship_contact_candidates", candidates_);
  w.integer("ship_contact_max_candidates", max_candidates_);
  w.scalar("ship_contact_max_pair_force_N", max_force_);
  w.put("ship_hull_x", hx_);
  w.put("ship_hull_prev", hprev_);
  w.put("ship_hull_v", hvel_);
  w.put("ship_hull_force", vforce_);
  w.put("ship_hull_normals", tn_);
  w.integer("ship_crushing_pairs", crushing_);
  w.scalar("ship_max_crushing_area_m2", max_crushing_area_);
  if (contact.crushing_at_contact) {
    const std::vector<std::int64_t> sites(crush_sites_.begin(), crush_sites_.end());
    const std::vector<std::int64_t> tris(crush_tris_.begin(), crush_tris_.end());
    w.integer("ship_crushing_sites_count", static_cast<std::int64_t>(sites.size()));
    if (!sites.empty()) {
      w.put("ship_crushing_sites", sites);
      w.put("ship_crushing_triangles", tris);
    }
    w.integer("ship_crushed_particles", overrun_total_);
  }
}

void ShipIce::restoreState(const floe::CheckpointReader& r) {
  // The layouts of the positional arrays written before issue 14.
  const floe::CheckpointLegacy state(r, "ship_state",
                                     {"ship_have_prev", "ship_buoyancy_z_N", "ship_contact_force_sum_x_N",
                                      "ship_contact_force_sum_y_N", "ship_contact_force_sum_z_N", "ship_contact_pairs",
                                      "ship_contact_candidates", "ship_contact_max_candidates",
                                      "ship_contact_max_pair_force_N", "ship_hull_on"});
  const floe::CheckpointLegacy crushing(r, "ship_crushing", {"ship_crushing_pairs", "ship_max_crushing_area_m2"});
  if (state.flag("ship_hull_on") != hull_on_)
    throw std::runtime_error(std::string("pd: checkpoint ") + (hull_on_ ? "has no hull contact, this scene has one"
                                                                        : "has hull contact, this scene has none"));
  have_prev_ = state.flag("ship_have_prev");
  buoy_z_ = state.scalar("ship_buoyancy_z_N");
  fsum_ = {state.scalar("ship_contact_force_sum_x_N"), state.scalar("ship_contact_force_sum_y_N"),
           state.scalar("ship_contact_force_sum_z_N")};
  contacts_ = state.integer("ship_contact_pairs");
  candidates_ = state.integer("ship_contact_candidates");
  max_candidates_ = state.integer("ship_contact_max_candidates");
  max_force_ = state.scalar("ship_contact_max_pair_force_N");
  r.get("ship_hull_x", hx_);
  r.get("ship_hull_prev", hprev_);
  r.get("ship_hull_v", hvel_);
  r.get("ship_hull_force", vforce_);
  r.get("ship_hull_normals", tn_);
  crushing_ = 0;
  max_crushing_area_ = 0;
  if (crushing.has("ship_crushing_pairs")) {  // checkpoints written before the crushing limit have none
    crushing_ = crushing.integer("ship_crushing_pairs");
    max_crushing_area_ = crushing.scalar("ship_max_crushing_area_m2");
  }
  crush_sites_.clear();
  crush_tris_.clear();
  overrun_total_ = 0;
  if (contact.crushing_at_contact) {
    if (!r.has("ship_crushing_sites_count"))
      throw std::runtime_error("pd: the checkpoint was written without crushing_failure: contact, this scene has it");
    const auto n = static_cast<std::size_t>(r.integer("ship_crushing_sites_count"));
    if (n > 0) {
      for (std::int64_t g : r.ints("ship_crushing_sites")) crush_sites_.push_back(static_cast<std::uint32_t>(g));
      for (std::int64_t t : r.ints("ship_crushing_triangles")) crush_tris_.push_back(static_cast<std::uint32_t>(t));
    }
    if (crush_sites_.size() != n || crush_tris_.size() != n)
      throw std::runtime_error("pd: checkpoint's crushing sites are inconsistent");
    overrun_total_ = r.integer("ship_crushed_particles");
    std::fill(crushing_now_.begin(), crushing_now_.end(), 0);
    for (std::uint32_t g : crush_sites_) crushing_now_.at(g) = 1;
  }
}

}  // namespace floe::pd
