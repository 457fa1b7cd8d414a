// The PD kernel benchmark's problem (floe-bench pd; the same as ../shared/bench/lammps/in.pmb_ice):
// a block of Table 3 ice on a simple cubic lattice, dx = 0.25 m, delta = 3 dx, s0 from K_IC by
// eq. 18, compressive limit 4 s0, with small uniform random displacements so that no bond
// breaks. Shared by the benchmark and the tests that measure on its lattice.
#pragma once

#include <random>

#include "pd_model.hpp"

namespace floe::pd {

// nx x ny x nz particles (the paper's ice sheet: 280 x 160 x 4).
inline Config benchLatticeConfig(int nx, int ny, int nz) {
  Config c;
  c.dimension = 3;
  c.dx = 0.25;
  c.horizon_factor = 3.0;
  c.youngs_modulus = 6.83e9;
  c.poissons_ratio = 0.25;
  c.density = 894;
  c.critical_stretch = Pmb::criticalStretchFromKIC(3, 115e3, c.youngs_modulus, 0.75);
  c.compressive_factor = 4.0;
  Box b;
  b.lo = {0, 0, 0};
  b.hi = {nx * c.dx, ny * c.dx, nz * c.dx};
  c.regions.push_back(b);
  return c;
}

// Every component of every particle's displacement uniform in [-amp, amp] m (fixed seed).
inline void benchDisplacements(Model& m, double amp = 5.0e-7) {
  std::mt19937_64 rng(4928459);
  std::uniform_real_distribution<double> U(-amp, amp);
  for (auto g : m.particleSites()) { m.ux()[g] = U(rng); m.uy()[g] = U(rng); m.uz()[g] = U(rng); }
}

}  // namespace floe::pd
