// The end of a coupled run: FINALIZE (every module's results) and DIR/summary.json (the run's
// totals, the modules' results and the reported exchange totals).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "links.hpp"
#include "plan.hpp"
#include "run_error.hpp"
#include "scene.hpp"

namespace floe::orch {

// Per module instance, in the order of the modules: its results by name.
using ModuleResults = std::vector<std::pair<std::string, std::map<std::string, double>>>;

// FINALIZE: asks every module for its results.
ModuleResults finalizeModules(Links& links, double timeout_s);

struct RunTotals {
  std::string scene;
  long long steps = 0;  // steps done
  double dt = 0, wall_s = 0, stable_dt = 0;
  std::string stopped_by;  // "steps" or "stop_when"
  long long retries = 0;   // module failures survived (health.retries)
};

// Writes DIR/summary.json (through a temporary file) and says so on stderr. A result name
// reported by two modules is prefixed with the instance name; exchanges[i].report adds the
// total the target received in the last step.
void writeSummary(const SceneFile& file, const std::string& out_dir, const RunTotals& run,
                  const ModuleResults& results, const std::vector<std::unique_ptr<Exchange>>& exchanges);

}  // namespace floe::orch
