// What floe-fem and floe-fem-implicit have in common as floe::Module: scene section, mesh
// `interface` (writes `displacement`, reads `force`), per-step scalars, field output and the
// summary results. The two modules differ only in initialize() and advance().
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "floe/energy_guard.hpp"
#include "floe/checkpoint.hpp"
#include "floe/fem/model.hpp"
#include "floe/module.hpp"
#include "floe/output.hpp"

namespace floe::fem {

// What every FEM module (floe-fem, floe-fem-implicit, floe-fem-dealii) shares as free functions:
// its description (mesh `interface`: writes displacement, reads force; the tip results), the
// relative residual ||rhs - lhs||_free / max(||rhs||_free, ||lhs||), the power density of the
// trapezoidal work (applied force on free dofs, K u on prescribed ones) and the per-step scalars.
floe::Description femDescription(const std::string& kind, const std::string& summary);
double relativeResidual(const std::vector<double>& lhs, const std::vector<double>& rhs,
                        const std::vector<std::uint8_t>& constrained);
void externalPower(const std::vector<double>& fint, const std::vector<double>& fext,
                   const std::vector<std::uint8_t>& constrained, std::vector<double>& P);
void femScalars(floe::Scalars& out, double kinetic, double strain, double work, double residual, bool has_probe,
                double tip);
// The field files' cell topology of an element type.
inline floe::Topology fieldTopology(ElementType t) {
  return t == ElementType::Hex8 ? floe::Topology::Hexahedron : floe::Topology::Quadrilateral;
}
// A checkpoint written with another dt is refused, naming the file and both steps.
void checkCheckpointDt(const std::string& kind, const std::string& path, double saved_dt, double dt);
// Stops the run when a displacement component exceeds ten times the body's size (its bounding
// box's diagonal): no linear-elastic answer, whatever the energy balance says (an explicit
// coupling that feeds energy in counts it as work). `where(i)` is the position of dof i, `axis(i)`
// its component. The message names the module, step, dof and position.
void checkDisplacementBound(const std::string& kind, const std::vector<double>& u, const Mesh& mesh,
                            const floe::StepInfo& step, const std::function<std::array<double, 3>(std::size_t)>& where,
                            const std::function<int(std::size_t)>& axis);

class FemModuleBase : public floe::Module {
 public:
  floe::Description describe() const override;
  void configure(const floe::Params& params) override;
  void setup() override;
  double stableTimeStep() const override { return model_.stableTimeStep(); }
  floe::CouplingMesh couplingMesh(const std::string& mesh) override;
  void readData(const std::string& mesh, const std::string& field, std::span<const double> values) override;
  void writeData(const std::string& mesh, const std::string& field, std::span<double> values) override;
  void scalars(floe::Scalars& out) const override;
  void writeOutput(const floe::OutputRequest& request) override;
  std::map<std::string, double> finalize() override;
  // Checkpoints (kinds "floe-fem", "floe-fem-implicit"): the common state here, the
  // integrator's own through saveState / restoreState. Refused for another mesh or dt.
  void saveCheckpoint(const std::string& path) const override;
  void restoreCheckpoint(const std::string& path) override;

  // For in-process tests.
  const Model& model() const { return model_; }
  const std::vector<double>& displacement() const { return u_; }
  double kineticEnergy() const { return kinetic_; }
  double strainEnergy() const { return strain_; }
  double externalWork() const { return guard_.work(); }
  double initialEnergy() const { return guard_.e0(); }
  double relativeResidual() const { return residual_; }
  double tipDeflection() const { return model_.has_probe ? model_.probeCentre(u_.data()) : 0.0; }

 protected:
  virtual std::string kind() const = 0;
  virtual std::string summaryLine() const = 0;
  // Adds module-specific scalars (after the common ones).
  virtual void extraScalars(floe::Scalars& out) const { (void)out; }
  // The tip deflection reported with the per-step scalars (same time as the energies).
  virtual double scalarTip() const { return tipDeflection(); }
  // Relative residual of the equilibrium, ||f_ext + f_cp - K u||_free / reference.
  double relativeResidualOf(const std::vector<double>& fint, const std::vector<double>& fext) const;
  // Trapezoidal external work increment; P = f_ext + f_cp on free dofs, K u on constrained ones.
  void externalPower(const std::vector<double>& fint, const std::vector<double>& fext,
                     std::vector<double>& P) const;
  // Adds one step's work of the non-internal forces to W_ext (the guard's account).
  void addWork(double dw) { guard_.addWork(dw); }
  // Module-specific checkpoint state (after the common arrays).
  virtual void saveState(floe::CheckpointWriter& w) const = 0;
  virtual void restoreState(const floe::CheckpointReader& r) = 0;

  // Stability guards (scene keys guard.energy_growth, guard.window); call after each advance().
  // beginEnergyMonitor(dt): at the end of initialize(), with u_ and v_ at t = 0 (E0).
  void beginEnergyMonitor(double dt);
  void checkGuards(const floe::StepInfo& step);
  // E0 = E_kin + E_elastic at t = 0, W_ext and sum |dW| (the scale of W_ext's round-off);
  // guard.energy_growth default 10 (beginEnergyMonitor says why), guard.window default 1 (the
  // check is O(1) unless the bound is exceeded).
  floe::EnergyGuard guard_{10.0};
  double dt_init_ = 0;     // dt of initialize()

  Model model_;
  std::vector<double> u_, v_;       // displacement, velocity (all dofs)
  std::vector<double> fcp_;         // coupling force read on the interface (all dofs)
  std::vector<double> fint_, fext_;  // work arrays: K u, f_ext + f_cp
  double kinetic_ = 0, strain_ = 0, residual_ = 1;
  double time_ = 0;                 // time of u_ (t_{n+1} after advance(n))
  floe::FieldSeriesWriter writer_;
};

}  // namespace floe::fem
