// floe-oscillator: a chain of point masses joined by linear springs, moving along x.
// The mock module that proves the orchestrator: two chains coupled through the scene
// integrate exactly like one chain integrated in one process.
//
// Node i sits at origin + i * spacing. Springs join neighbours (stiffness k); `wall` adds a
// spring of stiffness k from the first or last node to a fixed wall. Coupling:
//   mesh `end`     (1 point: the `couple` node): writes `displacement` (state), reads `force`;
//   mesh `partner` (1 point, only with coupling_stiffness > 0): reads the displacement of the
//                  other chain's end node and writes the coupling-spring force on it (response).
//                  The spring joins that point to this chain's `couple` node.
// Time integration: central difference (paper eq. 12-13) in velocity form,
//   v^{n+1/2} = v^{n-1/2} + dt a^n,  u^{n+1} = u^n + dt v^{n+1/2},  v^{-1/2} = v^0 - dt/2 a^0.
#pragma once

#include <string>
#include <vector>

#include "floe/module.hpp"
#include "floe/output.hpp"

namespace floe::oscillator {

struct Chain {
  int masses = 2;
  double mass = 1.0;           // kg per node
  double stiffness = 1.0;      // N/m per spring
  double origin = 0.0;         // m
  double spacing = 1.0;        // m
  std::string wall = "none";   // none | start | end
  std::string couple = "none"; // none | start | end
  double coupling_stiffness = 0.0;  // N/m; > 0: this chain owns the coupling spring
  std::vector<double> initial_displacement;
  std::vector<double> initial_velocity;
  // Fault injection for the orchestrator's health tests: abort() (SIGABRT) in step N, every
  // time the step is reached (a deterministic crash); -1: never.
  long long abort_at_step = -1;
  // ... and a hang: in step N the module stops answering (sleeps until a signal ends it).
  long long hang_at_step = -1;

  int coupleNode() const { return couple == "end" ? masses - 1 : 0; }
};

// Internal spring forces of the chain (without coupling), in a fixed order of operations
// shared with the single-process reference of the tests.
void chainForces(const Chain& c, const std::vector<double>& u, std::vector<double>& f);

class Oscillator final : public Module {
 public:
  Description describe() const override;
  void configure(const Params& p) override;
  void setup() override;
  double stableTimeStep() const override;
  CouplingMesh couplingMesh(const std::string& mesh) override;
  void initialize(double dt) override;
  void readData(const std::string& mesh, const std::string& field, std::span<const double> v) override;
  void advance(const StepInfo& step) override;
  void writeData(const std::string& mesh, const std::string& field, std::span<double> v) override;
  void scalars(Scalars& out) const override;
  void writeOutput(const OutputRequest& r) override;
  std::map<std::string, double> finalize() override;
  void saveCheckpoint(const std::string& path) const override;
  void restoreCheckpoint(const std::string& path) override;

 private:
  double energy() const;
  Chain c_;
  std::vector<double> u_, v_, f_;
  double dt_ = 0;
  double coupling_force_in_ = 0;      // on the `couple` node, from the other chain
  double partner_displacement_ = 0;   // of the other chain's end node
  double coupling_force_out_ = 0;     // on the other chain's end node, step n
  FieldSeriesWriter writer_;
};

}  // namespace floe::oscillator
