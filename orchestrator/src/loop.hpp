// The time loop of a coupled run: the output files, INITIALIZE, then every step (map the
// exchanged fields, STEP the modules level by level, reduce the global sums), with the rows
// of results.h5, the field outputs, the checkpoints, time.stop_when and the progress line.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "checkpoint.hpp"
#include "coupler.hpp"
#include "links.hpp"
#include "plan.hpp"
#include "results.hpp"
#include "run_error.hpp"
#include "traffic.hpp"

namespace floe::orch {

// The progress line on stderr (every 0.25 s on a terminal, else every 10 s).
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled) {}
  // `first`: the step the loop starts from (a restart's checkpoint step): the rate and the ETA
  // count the steps run since, not those restored.
  void start(long long first) {
    start_ = last_ = Clock::now();
    first_ = first;
  }
  void show(long long done, long long steps, double dt, bool final_line);

 private:
  bool enabled_;
  Clock::time_point start_, last_;
  long long first_ = 0;
};

class TimeLoop {
 public:
  TimeLoop(const SceneFile& file, const Scene& scene, RunOptions& opts, Links& links, Plan& plan, RunPosition& pos)
      : file_(file), scene_(scene), opts_(opts), links_(links), plan_(plan), pos_(pos),
        checkpoints_(scene, opts, links, plan, pos), progress_(opts.progress) {}

  // The output directory, results.h5 and (--record) traffic.h5.
  void prepareOutput();
  // INITIALIZE, then the steps from 0 (or from the checkpoint with --restart) to the end or
  // until time.stop_when stops the run.
  void run();
  // OUTPUT: every module writes its fields of `step` (`last`: the final output).
  void output(long long step, bool last);
  void closeFiles();

  long long stepsDone() const { return steps_done_; }
  const std::string& stoppedBy() const { return stopped_by_; }

 private:
  void initialize();
  void declareColumns();  // the columns of results.h5 and the global sums
  void advance(long long n);  // step n: every level in turn
  bool scalarsRecorded(long long done) const;
  void sendStep(Link& l, long long n);
  // time.stop_when after `done` steps: true to stop; an error when the scalar is not finite.
  bool stopNow(long long done);
  std::span<const double> sourceValues(const Exchange& ex);
  void mapInputs(Link& l);
  void storeReply(Link& l, InMessage&& m);
  void recordOutputs(Link& l, std::uint64_t row);
  void recordInputs(Link& l, std::uint64_t row);
  void resolveStopScalars();
  void resolveStopScalar(const std::string& s);
  void reduceGlobals();
  void record(long long step);
  double stopValue();

  const SceneFile& file_;
  const Scene& scene_;
  RunOptions& opts_;
  Links& links_;
  Plan& plan_;
  RunPosition& pos_;
  ResultsFile results_;
  TrafficWriter traffic_;
  Checkpoints checkpoints_;
  Progress progress_;
  long long recorded_steps_ = 0;
  std::vector<std::string> global_names_;
  std::vector<double> global_values_;
  std::string global_text_;
  std::vector<double> row_;
  bool columns_fixed_ = false;
  long long steps_done_ = 0;
  int output_index_ = 0;
  std::vector<std::pair<Link*, int>> stops_;  // (link, scalar index) or (nullptr, global index)
  std::string stopped_by_;
};

}  // namespace floe::orch
