// The run of a scene, in order: the links to the modules (links.hpp), the plan (plan.hpp),
// the time loop with its checkpoints (loop.hpp, checkpoint.hpp) and the summary
// (summary.hpp); or floe replay (replay.hpp) and floe check.
#include "coupler.hpp"

#include <signal.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "floe/channel.hpp"
#include "links.hpp"
#include "loop.hpp"
#include "plan.hpp"
#include "replay.hpp"
#include "run_error.hpp"
#include "summary.hpp"

namespace floe::orch {

std::atomic<int> g_interrupt_signal{0};
std::atomic<int> g_checkpoint_request{0};

namespace {

void onSignal(int sig) { g_interrupt_signal.store(sig); }
void onCheckpointSignal(int) { g_checkpoint_request.store(1); }

class Coupler {
 public:
  // `retries`: the retries made before this attempt (health.retries); `started`: when the run's
  // first attempt started (summary.json's wall_s covers every attempt).
  Coupler(const SceneFile& file, const Scene& scene, const RunOptions& opts, long long retries = 0,
          Clock::time_point started = Clock::now())
      : run_start_(started), retries_(retries), file_(file), scene_(scene), opts_(opts), links_(file, scene, pos_),
        plan_(file, scene, links_, pos_), loop_(file, scene, opts_, links_, plan_, pos_) {}

  ~Coupler() { teardown("the orchestrator is shutting down"); }

  // Whether this attempt got as far as the output directory (before it, DIR may hold the
  // checkpoints of an earlier run in the same directory).
  bool outputPrepared() const { return output_prepared_; }

  int run() {
    tuneAllocator();
    links_.launch(opts_.replay_module);
    links_.handshake();
    links_.describe();
    links_.configure();
    if (!opts_.replay_module.empty()) return replayModule(links_, pos_, scene_, opts_);
    plan_.checkExchanges();
    if (opts_.check_only && opts_.quick) return checked("configuration only (--quick)");
    links_.setup();
    plan_.chooseTimeStep();
    plan_.fetchMeshes();
    plan_.buildMappings();
    plan_.schedule();
    if (opts_.check_only)
      return checked("dt " + fmtTime(pos_.dt) + " s, " + std::to_string(plan_.steps) +
                     " steps; meshes and mappings built");
    loop_.prepareOutput();
    output_prepared_ = true;
    loop_.run();
    finish();
    return 0;
  }

  int checked(const std::string& what) {
    teardown("floe check finished");
    std::printf("%s: valid (%zu modules, %zu exchanges; %s)\n", scene_.file.c_str(), links_.size(),
                plan_.exchanges.size(), what.c_str());
    return 0;
  }

  // Stops every module: a shutdown message to those connected, then SIGTERM / SIGKILL.
  void teardown(const std::string& why) {
    if (links_.tornDown()) return;
    links_.stop(why);
    try {
      loop_.closeFiles();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "floe: error: %s\n", e.what());
    }
    links_.removeSocketDir();
  }

 private:
  // The last field output, FINALIZE, and summary.json.
  void finish() {
    loop_.output(loop_.stepsDone(), true);
    ModuleResults results = finalizeModules(links_, scene_.setup_timeout_s);
    links_.release(10.0);
    loop_.closeFiles();
    RunTotals totals;
    totals.scene = scene_.name;
    totals.steps = loop_.stepsDone();
    totals.dt = pos_.dt;
    totals.wall_s = std::chrono::duration<double>(Clock::now() - run_start_).count();
    totals.stable_dt = plan_.stable_dt;
    totals.stopped_by = loop_.stoppedBy();
    totals.retries = retries_;
    writeSummary(file_, opts_.out_dir, totals, results, plan_.exchanges);
    links_.markTornDown();
    links_.removeSocketDir();
  }

  Clock::time_point run_start_;
  long long retries_;
  bool output_prepared_ = false;
  const SceneFile& file_;
  const Scene& scene_;
  RunOptions opts_;
  RunPosition pos_;
  Links links_;
  Plan plan_;
  TimeLoop loop_;
};

}  // namespace

void installSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
  struct sigaction usr {};
  usr.sa_handler = onCheckpointSignal;
  sigemptyset(&usr.sa_mask);
  usr.sa_flags = SA_RESTART;  // file writes under way go on; ZeroMQ polls see EINTR and poll again
  sigaction(SIGUSR1, &usr, nullptr);
  signal(SIGPIPE, SIG_IGN);
  // A file-size limit (ulimit -f): a write fails with EFBIG and the run stops naming the file,
  // instead of SIGXFSZ killing floe (ignored dispositions carry over to the modules too).
  signal(SIGXFSZ, SIG_IGN);
}

namespace {

// health.retries: whether the run may go on after `f`, the failure of attempt `retries` + 1.
// `last_step`: the step of the previous failure (-2: none). A failure at the same step as the
// one before it, after a restore, is deterministic: it would repeat at every retry.
std::string whyNotRetried(const Scene& scene, const ModuleFailure& f, long long retries, long long last_step) {
  if (scene.retries == 0) return "";
  if (retries >= scene.retries)
    return "health.retries = " + std::to_string(scene.retries) + " used up: not retried again";
  if (retries > 0 && f.step() == last_step)
    return "it failed again at the same step as before the restore: a failure that repeats after a restore is "
           "not retried (health.retries)";
  return "ok";
}

}  // namespace

int runScene(const SceneFile& file, const Scene& scene, const RunOptions& options) {
  RunOptions opts = options;
  if (scene.retries > 0 && opts.record && !opts.check_only) {
    // A retry continues from a checkpoint, as --restart does, and a recording cannot be continued.
    std::fprintf(stderr, "floe: error: %s\n",
                 file.error("health.retries", "retries cannot be combined with --record (a retry restarts from a "
                                              "checkpoint; traffic.h5 cannot be continued): use health.retries: 0")
                     .c_str());
    return 1;
  }
  const auto started = Clock::now();
  long long retries = 0, last_step = -2;
  bool prepared = false;  // this run's output directory (and so its checkpoints) exists
  for (;;) {
    Coupler c(file, scene, opts, retries, started);
    try {
      return c.run();
    } catch (const ModuleFailure& e) {
      c.teardown(e.what());
      std::string why =
          opts.check_only || !opts.replay_module.empty() ? "" : whyNotRetried(scene, e, retries, last_step);
      if (why != "ok") {
        std::fprintf(stderr, "\nfloe: error: %s%s\n", e.what(), why.empty() ? "" : ("; " + why).c_str());
        return 1;
      }
      // Every module is started again; the run goes on from the last complete checkpoint
      // (the --restart path), or from step 0 when there is none yet.
      ++retries;
      last_step = e.step();
      namespace fs = std::filesystem;
      fs::path latest = fs::path(opts.out_dir) / "checkpoints" / "latest";
      prepared = prepared || c.outputPrepared();
      opts.restart = options.restart || (prepared && fs::exists(latest));
      std::string from = "step 0 (no checkpoint yet)";
      if (opts.restart) {
        std::string name;
        std::ifstream(latest) >> name;
        from = (fs::path(opts.out_dir) / "checkpoints" / name).string();
      }
      std::fprintf(stderr, "\nfloe: retry %lld of %lld (health.retries): %s; restarting every module from %s\n",
                   retries, scene.retries, e.what(), from.c_str());
    } catch (const RunError& e) {
      c.teardown(e.what());
      std::fprintf(stderr, "\nfloe: error: %s\n", e.what());
      return 1;
    } catch (const SceneError& e) {
      c.teardown(e.what());
      std::fprintf(stderr, "floe: error: %s\n", e.what());
      return 1;
    } catch (const std::exception& e) {
      c.teardown(e.what());
      std::fprintf(stderr, "\nfloe: error: %s\n", e.what());
      return 1;
    }
  }
}

}  // namespace floe::orch
