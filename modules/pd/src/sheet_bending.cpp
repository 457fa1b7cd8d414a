// The lattice sheet in pure cylindrical bending: its bending stiffness and flexural strength
// (docs/pd.md, "A thin sheet in bending").
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "pd_model.hpp"

namespace floe::pd {

namespace {
constexpr double kCurvature = 1e-6;  // [1/m]: linear (stretches ~1e-7), far above round-off
}

SheetBending Model::sheetBending() const {
  if (dim_ != 3) throw std::runtime_error("the sheet bending measure needs a 3D model");
  if (particle_sites_.empty()) throw std::runtime_error("the model has no particles");
  // The sheet: the z range of all particles; the column nearest the sheet's plan centre whose
  // every particle has its whole in-sheet family (no edge, precrack or embedded point within a
  // horizon in plan).
  long izmin = np_[2], izmax = -1;
  double xlo = kInf, xhi = -kInf, ylo = kInf, yhi = -kInf;
  for (std::size_t g : particle_sites_) {
    if (embedded_[g]) continue;
    const long iz = latticeIndex(g)[2];
    izmin = std::min(izmin, iz);
    izmax = std::max(izmax, iz);
    const auto x = position(g);
    xlo = std::min(xlo, x[0]); xhi = std::max(xhi, x[0]);
    ylo = std::min(ylo, x[1]); yhi = std::max(yhi, x[1]);
  }
  const long layers = izmax - izmin + 1;
  const std::size_t layer_sites = static_cast<std::size_t>(np_[0]) * static_cast<std::size_t>(np_[1]);
  auto complete = [&](std::size_t g0) {  // g0: the column's lowest site
    for (long l = 0; l < layers; ++l) {
      const std::size_t g = g0 + static_cast<std::size_t>(l) * layer_sites;
      if (!exists_[g] || embedded_[g]) return false;
      for (int k = 0; k < stencilSize(); ++k) {
        const long jz = izmin + l + step_[k][2];
        if (jz < izmin || jz > izmax) continue;
        if (!neighbour(g, k) || embedded_[g + off_[k]] || !bondIntact(g, k)) return false;
      }
    }
    return true;
  };
  std::vector<std::pair<double, std::size_t>> candidates;
  const double xc = 0.5 * (xlo + xhi), yc = 0.5 * (ylo + yhi);
  for (std::size_t g : particle_sites_) {
    if (latticeIndex(g)[2] != izmin) continue;
    const auto x = position(g);
    candidates.push_back({std::hypot(x[0] - xc, x[1] - yc), g});
  }
  std::sort(candidates.begin(), candidates.end());
  std::size_t column = 0;
  bool found = false;
  for (const auto& [distance, g] : candidates) {
    (void)distance;
    if (complete(g)) { column = g; found = true; break; }
  }
  if (!found)
    throw std::runtime_error("no particle column of the sheet is a horizon away from every in-plane edge, precrack "
                             "and embedded point");

  // Pure cylindrical bending about y with sigma_zz = 0 (Kirchhoff plate, eps_yy = 0):
  // u_x = -kappa z x, u_z = kappa x^2/2 + nu/(1-nu) kappa z^2/2, about the column and the mid-plane.
  const auto x0 = position(column);
  const double zmid = x0[2] + 0.5 * static_cast<double>(layers - 1) * dx_;
  const double nu = cfg_.poissons_ratio, kappa = kCurvature;
  auto field = [&](const std::array<double, 3>& x, double u[3]) {
    const double X = x[0] - x0[0], Z = x[2] - zmid;
    u[0] = -kappa * Z * X;
    u[1] = 0;
    u[2] = 0.5 * kappa * X * X + 0.5 * nu / (1 - nu) * kappa * Z * Z;
  };
  double energy = 0, smax = 0;  // energy [J/m^2 / dx]: sum of W_i over the column
  for (long l = 0; l < layers; ++l) {
    const std::size_t g = column + static_cast<std::size_t>(l) * layer_sites;
    const auto xg = position(g);
    double ug[3];
    field(xg, ug);
    for (int k = 0; k < stencilSize(); ++k) {
      if (!bondIntact(g, k)) continue;
      const std::array<double, 3> xj{xg[0] + xi_[0][k], xg[1] + xi_[1][k], xg[2] + xi_[2][k]};
      double uj[3];
      field(xj, uj);
      const double e[3] = {uj[0] - ug[0], uj[1] - ug[1], uj[2] - ug[2]};
      const BondGeometry b = bondGeometry(g, k, e);
      const double s = b.stretch();  // eq. 3
      energy += BondLaw::energyDensity(bond_[k], b.G, s);  // W_i (the bond law's energy, bond_law.hpp)
      smax = std::max(smax, s);
    }
  }
  SheetBending sb;
  sb.layers = static_cast<int>(layers);
  sb.thickness = static_cast<double>(layers) * dx_;
  sb.stiffness = 2.0 * energy * volume_ / (dx_ * dx_) / (kappa * kappa);  // 1/2 D kappa^2 per area
  sb.plate_stiffness = cfg_.youngs_modulus * std::pow(sb.thickness, 3) / (12.0 * (1.0 - nu * nu));
  sb.stretch_per_curvature = smax / kappa;
  const double s0 = law_.critical_stretch;
  if (std::isfinite(s0))
    sb.flexural_strength = 6.0 * sb.stiffness * (s0 / sb.stretch_per_curvature) / (sb.thickness * sb.thickness);
  return sb;
}

void Model::setCriticalStretch(double s0) {
  cfg_.critical_stretch = s0;
  law_ = bondLaw(cfg_);  // s0 and the compressive limit (k s0 or sigma_c / E)
  setBondConstants();
}

}  // namespace floe::pd
