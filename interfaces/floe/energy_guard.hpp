#pragma once
// The energy-balance guard of the modules that integrate in time (floe-pd, floe-fem,
// floe-fem-implicit, floe-fem-dealii; docs/robustness.md). Fracture, damping and a dissipative
// contact only take energy out, so a stable run never holds more than the energy it started with
// plus the work W done on it by the forces that are not internal. The run stops where
//   E > energy_growth x (E0 + max(W, 0)) + floor,
// E being the module's kinetic (+ elastic) energy and the floor the module's own allowance for
// what a step's sums cannot see (a kick not yet counted as work, round-off of W). One reader of
// the `guard` scene section, one bound, one work account; what E and the floor are, and what is
// said when the bound is exceeded, is each module's.
#include <cmath>
#include <cstdint>

#include "floe/params.hpp"

namespace floe {

class EnergyGuard {
 public:
  // default_growth: the module's guard.energy_growth when the scene gives none.
  explicit EnergyGuard(double default_growth) : energy_growth_(default_growth) {}

  // The module's `guard` section, where present: energy_growth >= 1 (1e30 switches the check
  // off), window in 1 .. 1e6 (the check every `window` steps). Absent keys keep the defaults.
  void read(const Params& module_params);

  // E0, at t = 0 (the module's initialize); clears the work account.
  void start(double e0) {
    e0_ = e0;
    work_ = work_abs_ = work_max_ = 0;
  }
  // One step's work of the forces that are not internal [J].
  void addWork(double dw) {
    work_ += dw;
    work_abs_ += std::abs(dw);
    if (work_ > work_max_) work_max_ = work_;
  }
  // Whether the check is due after step `step` (0-based): every `window` steps.
  bool due(std::uint64_t step) const { return (step + 1) % static_cast<std::uint64_t>(window_) == 0; }
  // energy_growth x (E0 + max(work, 0)) + floor; `work` is W (work()) or the module's variant
  // of it (the largest W so far, W with a pending half step).
  double bound(double work, double floor) const { return energy_growth_ * (e0_ + (work > 0 ? work : 0.0)) + floor; }

  double energyGrowth() const { return energy_growth_; }
  int window() const { return window_; }
  double e0() const { return e0_; }
  double work() const { return work_; }       // W
  double workAbs() const { return work_abs_; }  // sum over steps of |dW|: the scale of W's round-off
  double workMax() const { return work_max_; }  // the largest W so far

  // A checkpoint's account (each module keeps its own entry names). Without work_max (a module
  // whose bound uses W itself, which keeps no largest W): work_max = work.
  void restore(double e0, double work, double work_abs) { restore(e0, work, work_abs, work); }
  void restore(double e0, double work, double work_abs, double work_max) {
    e0_ = e0;
    work_ = work;
    work_abs_ = work_abs;
    work_max_ = work_max;
  }

 private:
  double energy_growth_;
  int window_ = 1;
  double e0_ = 0, work_ = 0, work_abs_ = 0, work_max_ = 0;
};

}  // namespace floe
