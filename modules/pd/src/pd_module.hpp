// floe-pd: the PD module process (contract: interfaces/floe/module.hpp).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "floe/energy_guard.hpp"
#include "floe/module.hpp"
#include "floe/output.hpp"
#include "floe/params.hpp"
#include "contact.hpp"
#include "floes.hpp"
#include "short_range.hpp"
#include "water_flow.hpp"
#include "pd_model.hpp"

namespace floe::pd {

// Parses the module's scene section (docs/pd.md lists the keys); throws floe::ConfigError.
Config parseConfig(const floe::Params& params);

struct CrackTipOptions {
  double line_y = 0.0;      // the crack line y = line_y [m]
  double band = -1;         // |y - line_y| <= band counts as "near the line" (default: delta)
  double threshold = 0.35;  // damage threshold
};

// Probe (coupled beam): mean displacement component of the particles in a box, optionally
// extrapolated linearly along x to a face (from the box and the same box one dx inward).
struct ProbeOptions {
  bool on = false;
  Box box;
  int component = 2;
  bool extrapolate = false;
  double face_x = 0;
};

class PdModule : public floe::Module {
 public:
  floe::Description describe() const override;
  void configure(const floe::Params& params) override;
  void setup() override;
  double stableTimeStep() const override;
  floe::CouplingMesh couplingMesh(const std::string& mesh) override;
  void adoptMesh(const std::string& mesh, const floe::CouplingMesh& source) override;
  void initialize(double dt) override;
  void readData(const std::string& mesh, const std::string& field, std::span<const double> values) override;
  void advance(const floe::StepInfo& step) override;
  void writeData(const std::string& mesh, const std::string& field, std::span<double> values) override;
  void scalars(floe::Scalars& out) const override;
  void writeOutput(const floe::OutputRequest& request) override;
  std::map<std::string, double> finalize() override;
  void saveCheckpoint(const std::string& path) const override;
  void restoreCheckpoint(const std::string& path) override;

  Model& model() { return model_; }
  const Config& config() const { return cfg_; }
  // Crack tips (x extent of damaged particles near the crack line) and damage statistics.
  std::map<std::string, double> summary() const;

 private:
  Config cfg_;
  CrackTipOptions tips_;
  SheetBending sheet_;      // the lattice sheet in bending (3D sheets), setupSheetBending
  bool have_sheet_ = false;
  ProbeOptions probe_;
  std::vector<std::uint32_t> probe_sites_, probe_inner_;  // sites in the box, and one dx inward
  std::vector<std::uint8_t> resid_mask_;                  // per particle: free components
  double load_norm_ = 0;                                  // ||b V|| over the particles
  double probeValue() const;
  int threads_ = 0;
  // Stability guards (scene keys guard.energy_growth, default 2, and guard.window; docs/pd.md):
  // floe::EnergyGuard with E = K + U, W the work of every non-bond force on the particles, and
  // the floor kWorkFloor x sum |dW| + this step's impulse + guard_floor_ (checkGuards).
  floe::EnergyGuard guard_{2.0};
  static constexpr double kWorkFloor = 0.05;
  double guard_floor_ = 0;  // 1/2 E (1e-9)^2 V_body: a run at rest (checkpointed)
  double stable_dt_ = 0;
  void checkGuards(const floe::StepInfo& step);
  std::pair<std::size_t, double> fastestParticle() const;
  void setExternalForces();  // Model::external_forces: short-range, then water and hull contact
  void setupSheetBending();
  Model model_;
  ShipIce ship_;  // water (gravity, buoyancy) and hull contact: contact.hpp
  ShortRange short_range_;  // particle-particle contact of broken ice: short_range.hpp
  Floes floes_;             // components of the bond graph at field outputs: floes.hpp
  // Wall time [s] of the short-range forces, of ShipIce::apply (hull contact, buoyancy, drag)
  // and of the guards, in this process (*_wall_s summary keys: wall times, not results; not checkpointed).
  double time_short_range_s_ = 0, time_contact_s_ = 0, time_water_flow_s_ = 0, time_guard_s_ = 0;
  // The largest particle speed |v| of the last recorded step [m/s] (scalar max_speed_m_per_s): a
  // local check beside the energy balance, which bounds the whole body and misses a few fast
  // particles in a large one (docs/robustness.md).
  double max_speed_ = 0;
  WaterFlow flow_;          // water.flow: potential flow under the sheet (added mass, waves): water_flow.hpp
  double dt_ = 0;
  std::uint64_t steps_ = 0;
  floe::FieldSeriesWriter writer_;
  std::vector<double> out_points_, out_buf_;
};

}  // namespace floe::pd
