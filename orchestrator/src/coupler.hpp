// The orchestrator's run: launch the scene's modules, check them against the scene, choose
// the time step, map the exchanged fields each step (DESIGN.md section 1), supervise the
// modules' health, and write the outputs.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "scene.hpp"

namespace floe::orch {

struct RunOptions {
  std::string out_dir;       // empty with check_only
  // floe check: launch, describe, configure, check the exchanges; then (unless quick) set the
  // modules up, choose and check the time step, build the mappings (overlaps) and stop.
  bool check_only = false;
  bool quick = false;        // floe check --quick: stop after configure and the exchange checks
  bool progress = true;      // progress line on stderr
  bool record = false;       // --record: every exchanged field of every step to DIR/traffic.h5
  long long checkpoint_every = 0;  // --checkpoint-every N: coordinated checkpoints (0: none)
  bool restart = false;      // --restart: resume the run in out_dir from its last checkpoint
  // floe replay: only this module runs, fed the inputs recorded in out_dir/traffic.h5; its
  // outputs are compared with the recorded ones (bitwise with tolerance 0, else relative).
  std::string replay_module;
  double replay_tolerance = 0;
  bool replay_last_only = false;  // --compare last: only the outputs of the last step
};

// Set by the orchestrator's SIGINT/SIGTERM handler: the run stops at the next poll.
extern std::atomic<int> g_interrupt_signal;
// Set by SIGUSR1: the time loop writes a checkpoint after the step under way and goes on.
extern std::atomic<int> g_checkpoint_request;
void installSignalHandlers();

// Runs (or checks) a scene. Returns the process exit status; prints one clear error on failure.
int runScene(const SceneFile& file, const Scene& scene, const RunOptions& options);

}  // namespace floe::orch
