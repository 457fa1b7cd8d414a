// The run of a scene, in order: the links to the modules (links.hpp), the plan (plan.hpp),
// the time loop with its checkpoints (loop.hpp, checkpoint.hpp) and the summary
// (summary.hpp); or floe replay (replay.hpp) and floe check.
#include "coupler.hpp"

#include <signal.h>

#include <chrono>
#include <cstdio>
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

namespace {

void onSignal(int sig) { g_interrupt_signal.store(sig); }

class Coupler {
 public:
  Coupler(const SceneFile& file, const Scene& scene, const RunOptions& opts)
      : file_(file), scene_(scene), opts_(opts), links_(file, scene, pos_), plan_(file, scene, links_, pos_),
        loop_(file, scene, opts_, links_, plan_, pos_) {}

  ~Coupler() { teardown("the orchestrator is shutting down"); }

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
    loop_.closeFiles();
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
    writeSummary(file_, opts_.out_dir, totals, results, plan_.exchanges);
    links_.markTornDown();
    links_.removeSocketDir();
  }

  Clock::time_point run_start_ = Clock::now();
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
  signal(SIGPIPE, SIG_IGN);
}

int runScene(const SceneFile& file, const Scene& scene, const RunOptions& options) {
  Coupler c(file, scene, options);
  try {
    return c.run();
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

}  // namespace floe::orch
