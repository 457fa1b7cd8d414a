// The module contract: every floe module process is one class implementing floe::Module.
//
// Call order (enforced by the orchestrator, one call at a time, never concurrently):
//
//   describe()                       static: meshes owned, fields read/written, results reported
//   configure(params)                parse and validate the module's scene section; no large
//                                    allocation (this is all `floe check` runs). Throw
//                                    floe::ConfigError naming the key for a bad value.
//   setup()                          build particles/meshes, allocate, apply initial conditions
//   stableTimeStep()                 the largest stable dt of this module alone [s] (+inf: none)
//   adoptMesh(name, mesh)*           only for meshes declared `adopted` (points and cells of the
//                                    mesh that feeds them)
//   couplingMesh(name)*              the points (and cells) of each declared mesh
//   initialize(dt)                   the chosen common dt, before step 0
//   writeData(mesh, field)*          step-0 values of every written field
//   repeat for n = 0, 1, ...:
//     readData(mesh, field)*         inputs of step n (coupling data mapped by the orchestrator)
//     advance(step)                  advance from t_n to t_{n+1}
//     writeData(mesh, field)*        outputs: `State` fields at t_{n+1}, `Response` fields of step n
//     scalars(out)                   per-step scalar values (energies, forces), fixed names
//     writeOutput(request)           only at output steps: fields to HDF5/XDMF in request.dir
//   finalize()                       named results for summary.json; the process then exits
//
// saveCheckpoint / restoreCheckpoint may be called between steps. Any exception thrown by a
// module is fatal: the runner sends ERROR with the message to the orchestrator and exits 1.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "floe/params.hpp"

namespace floe {

// When a written field's value is available to the other modules within one time step.
enum class FieldTiming {
  State,     // value at the module's current time t_n, known before step n (displacement, pose)
  Response,  // computed during step n from its inputs (a coupling force): readers wait for it
};

struct FieldDecl {
  std::string name;          // "displacement", "force"
  int components = 3;        // values per mesh point
  bool written = false;      // true: this module writes it; false: it reads it
  FieldTiming timing = FieldTiming::State;
  bool extensive = false;    // true for forces: mapped conservatively (sum preserved)
  std::string unit;          // SI unit, informative ("m", "N")
};

struct MeshDecl {
  // Local name, e.g. "embedded". In a scene the mesh is "<instance>/<name>": the module
  // instance named `pd` owns "pd/embedded".
  std::string name;
  std::vector<FieldDecl> fields;
  // An adopted mesh takes its points and cells from the mesh that feeds it through an
  // exchange (e.g. PD adopts the hull's triangles): the orchestrator hands them over with
  // adoptMesh() after setup, before couplingMesh().
  bool adopted = false;
};

// The keys of a scene's module section that are the orchestrator's, not the module's (how the
// module is started and reached): floe strips them before CONFIGURE, and `--check FILE` accepts
// them, so that a module never reads them itself.
inline constexpr const char* kOrchestratorModuleKeys[] = {"exec", "connect", "keys", "insecure", "launcher"};

struct Description {
  std::string kind;                  // module kind, e.g. "pd"
  std::string summary;               // one line for `floe modules`
  std::vector<MeshDecl> meshes;
  std::vector<std::string> results;  // names finalize() reports (documentation)
};

// A coupling mesh: points, and optionally cells whose shape functions map data onto points
// inside them (eq. 9) and back (eq. 6).
struct CouplingMesh {
  std::vector<double> points;        // 3 coordinates per point [m]
  std::string cell_type;             // floe/cells.hpp's name: "" (points only), "hex8", "quad4", "tri3"
  std::vector<std::int64_t> cells;   // nodes_per_cell point indices per cell
  std::size_t pointCount() const { return points.size() / 3; }
};

// Named per-step scalars. Names must stay the same from step to step. A name that starts
// with "sum:" is a global reduction: the orchestrator sums it over all modules and hands the
// sums to every module at the next step (StepInfo::global), e.g. the partial Rayleigh-quotient
// sums of adaptive dynamic relaxation.
class Scalars {
 public:
  void set(const std::string& name, double value);
  void clear() { names_.clear(); values_.clear(); }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<double>& values() const { return values_; }
  std::vector<std::string>& mutableNames() { return names_; }
  std::vector<double>& mutableValues() { return values_; }

 private:
  std::vector<std::string> names_;
  std::vector<double> values_;
};

struct StepInfo {
  std::uint64_t step = 0;  // n: the step advances t_n -> t_{n+1}
  double time = 0;         // t_n = n * dt (never accumulated)
  double dt = 0;
  // Global sums of the "sum:" scalars all modules reported after the previous step (empty at
  // step 0). Names without the "sum:" prefix.
  const std::map<std::string, double>* global = nullptr;
  // The orchestrator records this step's scalars (results.h5 at output.interval and the last
  // step; every step with --record or time.stop_when). When false, a scalar that costs work of
  // its own may be left at its last value: nobody reads it (wire::kStepScalarsUnrecorded). The
  // "sum:" scalars are read every step.
  bool scalars_recorded = true;
  double globalOr(const std::string& name, double fallback) const;
};

struct OutputRequest {
  std::string dir;         // the run's output directory
  std::string name;        // this module's instance name in the scene (use it in file names)
  std::uint64_t step = 0;
  double time = 0;
  int index = 0;           // 0, 1, 2, ... for each output of the run
  bool last = false;       // the final output of the run
};

class Module {
 public:
  virtual ~Module() = default;

  virtual Description describe() const = 0;
  virtual void configure(const Params& params) = 0;
  virtual void setup() = 0;
  virtual double stableTimeStep() const { return std::numeric_limits<double>::infinity(); }
  virtual CouplingMesh couplingMesh(const std::string& mesh) = 0;
  // Only for meshes declared `adopted`: the points and cells of the mesh that feeds it.
  virtual void adoptMesh(const std::string& mesh, const CouplingMesh& source);
  virtual void initialize(double dt) { (void)dt; }
  virtual void readData(const std::string& mesh, const std::string& field,
                        std::span<const double> values) = 0;
  virtual void advance(const StepInfo& step) = 0;
  virtual void writeData(const std::string& mesh, const std::string& field,
                         std::span<double> values) = 0;
  virtual void scalars(Scalars& out) const { (void)out; }
  virtual void writeOutput(const OutputRequest& request) { (void)request; }
  virtual std::map<std::string, double> finalize() { return {}; }
  virtual void saveCheckpoint(const std::string& path) const;
  virtual void restoreCheckpoint(const std::string& path);
};

// The description as it travels (YAML) and as `--describe` prints it (JSON).
std::string descriptionToYaml(const Description& d);
Description descriptionFromYaml(const std::string& text);
std::string descriptionToJson(const Description& d);

}  // namespace floe
