// Coordinated checkpoints and --restart. DIR/checkpoints/step_<n>/: one file per module (its
// own format, written by the module) and orchestrator.h5 (the step, the rows of results.h5,
// the last reply of every module). DIR/checkpoints/latest names the last complete one; the
// one before it is kept too.
#pragma once

#include <filesystem>
#include <string>

#include "coupler.hpp"
#include "links.hpp"
#include "plan.hpp"
#include "results.hpp"
#include "run_error.hpp"

namespace floe {
class CheckpointReader;
}

namespace floe::orch {

class Checkpoints {
 public:
  Checkpoints(const Scene& scene, RunOptions& opts, Links& links, Plan& plan, RunPosition& pos)
      : scene_(scene), opts_(opts), links_(links), plan_(plan), pos_(pos) {}

  // Writes the checkpoint of `step` (every module's and the orchestrator's state) and makes
  // it the latest.
  void write(long long step, int output_index, const ResultsFile& results);

  struct Restored {
    long long step;    // the step to continue from
    int output_index;  // the number of field outputs written before it
  };
  // --restart: the modules and the orchestrator's state from DIR/checkpoints/latest (the last
  // replies of the modules, the exchanged totals, --checkpoint-every, the rows of results.h5).
  Restored restore(ResultsFile& results);

 private:
  static std::string name(long long step) { return "step_" + std::to_string(step); }
  std::filesystem::path root() const;
  void writeState(const std::filesystem::path& dir, long long step, int output_index, const ResultsFile& results);
  void makeLatest(long long step);
  // The step of the checkpoint, after checking that it belongs to this run.
  long long checkCompatible(const CheckpointReader& r);
  void restoreLink(Link& l, const CheckpointReader& r);

  const Scene& scene_;
  RunOptions& opts_;
  Links& links_;
  Plan& plan_;
  RunPosition& pos_;
  std::string last_, previous_;  // the names of the last two checkpoints written
};

}  // namespace floe::orch
