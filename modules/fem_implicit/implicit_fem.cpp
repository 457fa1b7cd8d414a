#include "implicit_fem.hpp"

#include <stdexcept>

namespace floe::fem {

void ImplicitFem::initialize(double dt) {
  if (!(dt > 0)) throw std::runtime_error("fem_implicit: dt must be > 0");
  dt_ = dt;
  const std::size_t n = model_.ndof;
  alpha_ = model_.damping == "mass" ? model_.damping_alpha : 0.0;
  if (model_.static_analysis) {
    solver_.factor(model_, 1.0, 0.0, model_.solver);
  } else {
    solver_.factor(model_, 1.0, 4.0 / (dt * dt) + 2.0 * alpha_ / dt, model_.solver);
  }
  factored_ = true;
  a_.assign(n, 0.0);
  rhs_.assign(n, 0.0);
  unew_.assign(n, 0.0);
  // Initial acceleration from equilibrium at t = 0 (lumped M): a0 = M^-1 (f0 - K u0 - C v0).
  model_.internalForce(u_.data(), fint_.data());
  model_.externalForce(0.0, fext_.data());
  for (std::size_t i = 0; i < n; ++i) {
    fext_[i] += fcp_[i];
    if (model_.constrained[i]) v_[i] = model_.prescribed_velocity[i];
    else if (!model_.static_analysis)
      a_[i] = (fext_[i] - fint_[i] - alpha_ * model_.mass[i] * v_[i]) / model_.mass[i];
  }
  externalPower(fint_, fext_, Pprev_);
  residual_ = relativeResidualOf(fint_, fext_);
  beginEnergyMonitor(dt);
}

void ImplicitFem::advance(const floe::StepInfo& step) {
  if (!factored_) initialize(step.dt);
  if (step.dt != dt_) initialize(step.dt);
  const std::size_t n = model_.ndof;
  const double dt = step.dt, t1 = step.time + dt;
  const auto& m = model_.mass;
  model_.externalForce(t1, fext_.data());
  for (std::size_t i = 0; i < n; ++i) fext_[i] += fcp_[i];
  model_.prescribedDisplacement(t1, unew_.data());
  if (model_.static_analysis) {
    solver_.solve(fext_.data(), unew_.data());
    for (std::size_t i = 0; i < n; ++i) v_[i] = model_.constrained[i] ? model_.prescribed_velocity[i] : 0.0;
  } else {
    const double c0 = 4.0 / (dt * dt), c1 = 4.0 / dt;
    for (std::size_t i = 0; i < n; ++i)
      rhs_[i] = fext_[i] + m[i] * (c0 * u_[i] + c1 * v_[i] + a_[i]) +
                alpha_ * m[i] * (2.0 / dt * u_[i] + v_[i]);
    solver_.solve(rhs_.data(), unew_.data());
    for (std::size_t i = 0; i < n; ++i) {
      if (model_.constrained[i]) {
        v_[i] = model_.prescribed_velocity[i];
        a_[i] = 0;
        continue;
      }
      const double anew = c0 * (unew_[i] - u_[i]) - c1 * v_[i] - a_[i];
      v_[i] += 0.5 * dt * (a_[i] + anew);
      a_[i] = anew;
    }
  }
  // Energies and residual at t_{n+1}.
  model_.internalForce(unew_.data(), fint_.data());
  externalPower(fint_, fext_, P_);
  double ke = 0, se = 0, dw = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ke += 0.5 * m[i] * v_[i] * v_[i];
    se += 0.5 * unew_[i] * fint_[i];
    dw += 0.5 * (Pprev_[i] + P_[i]) * (unew_[i] - u_[i]);
  }
  kinetic_ = model_.static_analysis ? 0.0 : ke;
  strain_ = se;
  addWork(dw);
  std::swap(u_, unew_);
  std::swap(Pprev_, P_);
  if (model_.static_analysis) {
    residual_ = relativeResidualOf(fint_, fext_);
  } else {
    // Dynamic equilibrium residual including inertia: f - K u - M a - C v.
    for (std::size_t i = 0; i < n; ++i) P_[i] = fext_[i] - m[i] * a_[i] - alpha_ * m[i] * v_[i];
    residual_ = relativeResidualOf(fint_, P_);
  }
  time_ = t1;
  checkGuards(step);
}

std::map<std::string, double> ImplicitFem::finalize() { return FemModuleBase::finalize(); }

// Newmark's history: the acceleration a^n and the power P^n of the trapezoidal work. The
// factorisation depends only on the scene and dt (rebuilt by initialize, dt checked).
void ImplicitFem::saveState(floe::CheckpointWriter& w) const {
  w.put("implicit_a", a_);
  w.put("implicit_Pprev", Pprev_);
}

void ImplicitFem::restoreState(const floe::CheckpointReader& r) {
  if (!factored_) throw std::runtime_error("fem_implicit: restoreCheckpoint before initialize");
  r.get("implicit_a", a_);
  r.get("implicit_Pprev", Pprev_);
}

}  // namespace floe::fem
