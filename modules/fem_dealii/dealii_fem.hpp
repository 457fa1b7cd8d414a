// floe-fem-dealii: an independent reference FEM on deal.II (issue 16), on floe-fem's scene keys.
//
// It reads the same keys as floe-fem (floe::fem::Model::configure: mesh boxes and divisions,
// material, fixed / velocity / forces / tractions, gravity, winkler, interface, probe, damping,
// initial_state) and declares the same mesh and fields, so a scene swaps it in with
//   --set modules.fem.exec=floe-fem-dealii
// Its own keys:
//   element: hex8 | Q1 | Q2     deal.II's FE_Q degree (hex8 = Q1: the shipped scenes' value)
//   solver: static | newmark | central   default: static for analysis: static; for dynamic,
//                               newmark alone and central where the scene gives an `interface`
//                               (central = explicit central difference with the consistent mass,
//                               Newmark beta = 0: Newmark coupled explicitly with PD diverges)
// floe-fem's `formulation` is read and has no effect: FE_Q elements are compatible (no
// incompatible modes), so Q1 locks in bending as floe-fem's `formulation: full` does.
//
// What comes from deal.II (dealii_solver.hpp): the mesh (GridGenerator), the elements, the
// constraints, the assembly (consistent mass, Gauss rule of degree + 1), the boundary terms and
// UMFPACK. What comes from floe: the key parser and floe's vertex mesh, whose nodes are the
// probe's centre and the field-output points. The coupling mesh `interface` is floe's interface
// element set: Q1 its nodes and hex8 cells, Q2 all 27 support points of each cell (hex27), so the
// orchestrator's cell-interpolation uses the element's own shape functions.
//
// Time integration, with the constrained rows of the system matrix replaced by their diagonal:
//   static:  K u^{n+1} = f_ext(t_{n+1}) + f_cp
//   newmark: average acceleration (beta = 1/4, gamma = 1/2), C = alpha M (damping: mass):
//     (K + (4/dt^2 + 2 alpha/dt) M) u^{n+1} = f^{n+1} + M (4/dt^2 u + 4/dt v + a + alpha (2/dt u + v))
//   central: M a^n = f^n - K u^n, leapfrog (advanceCentral), the coupling force at its own time
// Newmark's average acceleration is unconditionally stable; stableTimeStep() reports 2 / omega_max
// of its own cells (the explicit limit, as floe-fem-implicit does), so that `dt: auto` resolves
// the mesh's highest mode; for `central` it is the stability limit (consistent mass).
// Newmark coupled explicitly with PD (the coupling force of step n applied at t_{n+1}) is not
// stable in the floating sheet (docs/fem.md): hence central by default for a coupled module.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dealii_solver.hpp"
#include "floe/energy_guard.hpp"
#include "floe/fem/model.hpp"
#include "floe/module.hpp"
#include "floe/output.hpp"

namespace floe::fem_dealii {

class DealiiFem : public floe::Module {
 public:
  DealiiFem();
  floe::Description describe() const override;
  void configure(const floe::Params& params) override;
  void setup() override;
  double stableTimeStep() const override;
  floe::CouplingMesh couplingMesh(const std::string& mesh) override;
  void initialize(double dt) override;
  void readData(const std::string& mesh, const std::string& field, std::span<const double> values) override;
  void advance(const floe::StepInfo& step) override;
  void writeData(const std::string& mesh, const std::string& field, std::span<double> values) override;
  void scalars(floe::Scalars& out) const override;
  void writeOutput(const floe::OutputRequest& request) override;
  std::map<std::string, double> finalize() override;
  void saveCheckpoint(const std::string& path) const override;
  void restoreCheckpoint(const std::string& path) override;

 private:
  double tipDeflection() const;
  void solveStaticInitialState();
  void buildInterface();
  void advanceCentral(const floe::StepInfo& step);
  double residualOf(const std::vector<double>& lhs, const std::vector<double>& rhs) const;
  void power(const std::vector<double>& fint, const std::vector<double>& fext, std::vector<double>& P) const;
  void checkGuards(const floe::StepInfo& step);
  double reactionForce() const;

  floe::fem::Model model_;  // the scene keys, floe's vertex mesh, the selections
  int degree_ = 1;
  bool newmark_ = true;
  bool central_ = false;   // solver: central (explicit, consistent mass)
  bool started_ = false;   // central: v_ holds v^{n-1/2} after the first step
  double alpha_ = 0;
  std::unique_ptr<DealiiSolver> solver_;
  std::vector<double> u_, v_, a_, fcp_, fint_, fext_, rhs_, unew_, P_, Pprev_, Mv_;
  double kinetic_ = 0, strain_ = 0, residual_ = 1, time_ = 0;
  double dt_ = 0;
  // E0, W_ext, sum |dW| and the largest W_ext so far (the bound's reference: checkGuards);
  // guard.energy_growth default 10, as floe-fem's.
  floe::EnergyGuard guard_{10.0};
  bool factored_ = false;
  floe::FieldSeriesWriter writer_;
  // The coupling mesh `interface`: Q1 floe's interface nodes and hex8 cells; Q2 every support
  // point of those cells and hex27 cells (floe/cells.hpp's order). The dofs of each point.
  floe::CouplingMesh interface_;
  std::vector<std::size_t> interface_dof_;  // 3 per interface point
};

}  // namespace floe::fem_dealii
