// floe-fem: explicit central difference (paper eq. 11-13) with lumped mass.
//
// Velocity form, step n (t_n -> t_{n+1}), F^n = f_ext(t_n) + f_cp^n - K u^n:
//   v^{n+1/2} = ((1 - c dt/2) v^{n-1/2} + dt F^n / m) / (1 + c dt/2),  v^{1/2} = v^0 + dt/2 a^0
//   u^{n+1}   = u^n + dt v^{n+1/2}
// c = alpha (damping type mass) or the adaptive dynamic relaxation coefficient of Kilic &
// Madenci (2010), c = 2 sqrt(sum u_i^2 k_ii / sum m_i u_i^2), k_ii = -(F_i^n - F_i^{n-1}) /
// (dt v_i^{n-1/2}). The two sums are reported as the global scalars "sum:adr_num" and
// "sum:adr_den"; c of step n uses the sums of step n-1 over all modules (StepInfo::global), or
// this module's own when run without them.
// Scalars after advance(n) refer to t_n (velocity centred there: v^n = (v^{n-1/2}+v^{n+1/2})/2).
#pragma once

#include "floe/fem/module_base.hpp"

namespace floe::fem {

class ExplicitFem : public FemModuleBase {
 public:
  void setup() override;
  void initialize(double dt) override;
  void advance(const floe::StepInfo& step) override;
  double adrCoefficient() const { return c_; }
  double scalarTipAt() const { return tip_; }  // tip deflection at t_n (the scalars' time)

 protected:
  std::string kind() const override { return "fem"; }
  std::string summaryLine() const override {
    return "explicit FEM (central difference, lumped mass), hex8/quad4 incompatible modes, ADR";
  }
  void extraScalars(floe::Scalars& out) const override;
  double scalarTip() const override { return tip_; }  // at t_n like the energies
  void saveState(floe::CheckpointWriter& w) const override;
  void restoreState(const floe::CheckpointReader& r) override;

 private:
  std::vector<double> F_, Fprev_, P_, Pprev_, uprev_, vprev_;
  double c_ = 0, adr_num_ = 0, adr_den_ = 0;
  double tip_ = 0;
  bool started_ = false;
};

}  // namespace floe::fem
