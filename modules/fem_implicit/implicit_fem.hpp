// floe-fem-implicit: the reference solver on the same scene keys as floe-fem.
//   analysis: static   K u^{n+1} = f_ext(t_{n+1}) + f_cp, prescribed dofs at v t_{n+1}
//   analysis: dynamic  Newmark average acceleration (beta = 1/4, gamma = 1/2), C = alpha M:
//     (K + 4/dt^2 M + 2/dt C) u^{n+1} = f^{n+1} + M (4/dt^2 u + 4/dt v + a) + C (2/dt u + v)
// The matrix is factorised once in initialize() with SimplicialLDLT (solver: ldlt) or
// SparseLU (solver: lu). Scalars after advance(n) refer to t_{n+1}.
#pragma once

#include "floe/fem/module_base.hpp"

namespace floe::fem {

class ImplicitFem : public FemModuleBase {
 public:
  void initialize(double dt) override;
  void advance(const floe::StepInfo& step) override;
  std::map<std::string, double> finalize() override;

 protected:
  std::string kind() const override { return "fem_implicit"; }
  std::string summaryLine() const override {
    return "implicit reference FEM (static / Newmark), Eigen SimplicialLDLT or SparseLU";
  }
  void saveState(floe::CheckpointWriter& w) const override;
  void restoreState(const floe::CheckpointReader& r) override;

 private:
  ReducedSolver solver_;
  double dt_ = 0, alpha_ = 0;
  std::vector<double> a_, rhs_, unew_, P_, Pprev_;
  bool factored_ = false;
};

}  // namespace floe::fem
