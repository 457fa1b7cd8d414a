#include "replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "floe/json.hpp"
#include "loop.hpp"
#include "messages.hpp"
#include "traffic.hpp"

namespace floe::orch {

namespace {

using wire::Header;
using wire::Type;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string s; std::getline(in, s);) v.push_back(s);
  return v;
}

class Replay {
 public:
  Replay(Links& links, Link& l, RunPosition& pos, const Scene& scene, const RunOptions& opts, const TrafficReader& tr)
      : links_(links), pos_(pos), scene_(scene), opts_(opts), tr_(tr), inst_(opts.replay_module), l_(l),
        progress_(opts.progress) {}

  int run();

 private:
  struct Difference {
    double max_abs = 0, max_rel = 0;
    long long first_step = -1;  // first step that differs (bitwise, or above the tolerance)
    std::size_t compared = 0;
  };

  void meshCalls();
  void initialize();
  void steps();
  void finalize();
  int report();
  void compareBlock(const std::string& key, std::span<const double> got, std::span<const double> want, long long step);
  void compareScalars(const InMessage& m, const std::vector<double>& want, long long step);
  void compareReply(const InMessage& m, std::uint64_t row);

  Links& links_;
  RunPosition& pos_;
  const Scene& scene_;
  const RunOptions& opts_;
  const TrafficReader& tr_;
  const std::string& inst_;
  Link& l_;
  Progress progress_;
  long long steps_ = 0;
  std::map<std::string, Difference> differences_;
};

void Replay::compareBlock(const std::string& key, std::span<const double> got, std::span<const double> want,
                          long long step) {
  Difference& d = differences_[key];
  if (got.size() != want.size()) {
    throw RunError("module '" + opts_.replay_module + "' sent " + std::to_string(got.size()) + " values of " + key +
                   " at step " + std::to_string(step) + "; the recording has " + std::to_string(want.size()));
  }
  double scale = 0, diff = 0;
  bool bitwise = true;
  for (std::size_t i = 0; i < got.size(); ++i) {
    scale = std::max(scale, std::abs(want[i]));
    double e = std::abs(got[i] - want[i]);
    if (std::isnan(e)) e = std::isnan(got[i]) && std::isnan(want[i]) ? 0 : std::numeric_limits<double>::infinity();
    diff = std::max(diff, e);
    bitwise &= std::memcmp(&got[i], &want[i], sizeof(double)) == 0;
  }
  double rel = diff == 0 ? 0 : (scale > 0 ? diff / scale : std::numeric_limits<double>::infinity());
  d.max_abs = std::max(d.max_abs, diff);
  d.max_rel = std::max(d.max_rel, rel);
  ++d.compared;
  bool bad = opts_.replay_tolerance > 0 ? rel > opts_.replay_tolerance : !bitwise;
  if (bad && d.first_step < 0) d.first_step = step;
}

// The scalars, matched by name (another solver may report other scalars).
void Replay::compareScalars(const InMessage& m, const std::vector<double>& want, long long step) {
  std::vector<std::string> want_names = lines(tr_.text(inst_, "out_text")), got_names = lines(m.header.text);
  int gi = m.find("scalars");
  if (gi < 0) throw RunError("module '" + inst_ + "' sent no scalars block at step " + std::to_string(step));
  auto got = m.block(static_cast<std::size_t>(gi));
  for (std::size_t i = 0; i < want_names.size() && i < want.size(); ++i) {
    auto it = std::find(got_names.begin(), got_names.end(), want_names[i]);
    if (it == got_names.end()) continue;
    std::size_t j = static_cast<std::size_t>(it - got_names.begin());
    if (j < got.size())
      compareBlock("scalar " + want_names[i], got.subspan(j, 1), std::span<const double>(&want[i], 1), step);
  }
}

// Compares a reply with row `row` of the recorded outputs (step = row - 1; -1: INITIALIZE).
void Replay::compareReply(const InMessage& m, std::uint64_t row) {
  long long step = static_cast<long long>(row) - 1;
  if (opts_.replay_last_only && static_cast<long long>(row) != steps_) return;
  for (const std::string& b : tr_.blocks(inst_, "out")) {
    std::vector<double> want = tr_.row(inst_, "out", b, row);
    if (b == "scalars") {
      // Another solver's scalars (residuals, energies) are its own: with a tolerance only
      // the exchanged fields are compared.
      if (opts_.replay_tolerance > 0) continue;
      compareScalars(m, want, step);
      continue;
    }
    int i = m.find(b);
    if (i < 0)
      throw RunError("module '" + inst_ + "' did not send " + inst_ + "/" + b + " at step " + std::to_string(step) +
                     "; the recording has it");
    compareBlock(inst_ + "/" + b, m.block(static_cast<std::size_t>(i)), want, step);
  }
}

// The mesh calls of the recorded run, in order.
void Replay::meshCalls() {
  for (const std::string& line : lines(tr_.text(inst_, "setup"))) {
    std::string verb = line.substr(0, 3), mesh = line.size() > 4 ? line.substr(4) : "";
    if (verb == "set") {
      std::vector<double> points;
      std::vector<std::int64_t> cells;
      std::string cell_type;
      tr_.mesh(inst_, mesh, points, cells, cell_type);
      SetMeshMessage m = setMeshMessage(mesh, points, cells, cell_type);
      links_.ask(l_, Type::SetMesh, m.header, m.blocks);
    } else {
      links_.ask(l_, Type::GetMesh, getMeshHeader(mesh));
    }
    links_.await(links_.all(), scene_.timeout_s, [](Link&, InMessage&&) {});
  }
}

void Replay::initialize() {
  links_.ask(l_, Type::Initialize, initializeHeader(pos_.dt, tr_.text(inst_, "initialize")));
  links_.await(links_.all(), scene_.setup_timeout_s, [&](Link&, InMessage&& m) { compareReply(m, 0); });
}

void Replay::steps() {
  std::vector<std::string> order = lines(tr_.text(inst_, "in_order"));
  std::string global_text = tr_.text(inst_, "global_text");
  std::vector<std::vector<double>> inputs(order.size());
  std::vector<OutBlock> blocks(order.size());
  progress_.start(0);
  for (long long n = 0; n < steps_; ++n) {
    pos_.step = n;
    for (std::size_t b = 0; b < order.size(); ++b) {
      inputs[b] = tr_.row(inst_, "in", order[b], static_cast<std::uint64_t>(n));
      blocks[b] = {order[b], static_cast<std::uint32_t>(tr_.components(inst_, "in", order[b])), nullptr, inputs[b]};
    }
    // A recording holds every step's scalars, and they are compared: every step is recorded.
    links_.ask(l_, Type::Step, stepHeader(n, pos_.dt, global_text, true), blocks);
    links_.await(links_.all(), scene_.timeout_s,
                 [&](Link&, InMessage&& m) { compareReply(m, static_cast<std::uint64_t>(n) + 1); });
    progress_.show(n + 1, steps_, pos_.dt, false);
  }
  progress_.show(steps_, steps_, pos_.dt, true);
  pos_.step = steps_;
}

void Replay::finalize() {
  links_.ask(l_, Type::Finalize);
  links_.await(links_.all(), scene_.setup_timeout_s, [](Link&, InMessage&&) {});
  links_.release(10.0);
  links_.markTornDown();
}

// The report: JSON on stdout, the verdict on stderr.
int Replay::report() {
  json::Value o = {{"module", inst_},
                   {"exec", l_.spec.exec},
                   {"steps", steps_},
                   {"tolerance", opts_.replay_tolerance},
                   {"compared", opts_.replay_last_only ? "last step" : "every step"}};
  double worst = 0;
  std::string first_key;
  long long first_step = -1;
  for (const auto& [key, d] : differences_) {
    worst = std::max(worst, d.max_rel);
    if (d.first_step >= 0 && (first_step < 0 || d.first_step < first_step)) {
      first_step = d.first_step;
      first_key = key;
    }
  }
  bool passed = first_step < 0;
  o["passed"] = passed;
  o["bitwise"] = opts_.replay_tolerance == 0;
  o["max_relative_difference"] = worst;
  json::Value outputs = json::Value::object();
  for (const auto& [key, d] : differences_)
    outputs[key] = {{"max_abs", d.max_abs}, {"max_rel", d.max_rel}, {"first_step", d.first_step}};
  o["outputs"] = std::move(outputs);
  std::printf("%s\n", json::text(o).c_str());
  links_.removeSocketDir();
  if (passed) {
    std::fprintf(stderr, "floe replay: module '%s' reproduced %zu recorded outputs over %lld steps (%s)\n",
                 inst_.c_str(), differences_.size(), steps_,
                 opts_.replay_tolerance == 0 ? "bitwise" : ("max relative difference " + fmtTime(worst)).c_str());
    return 0;
  }
  const Difference& d = differences_.at(first_key);
  std::fprintf(stderr,
               "floe replay: error: module '%s' differs from the recording: %s first %s at step %lld (max |difference| "
               "%s, relative %s)\n",
               inst_.c_str(), first_key.c_str(),
               opts_.replay_tolerance == 0 ? "differs bitwise" : ("exceeds tolerance " + fmtTime(opts_.replay_tolerance)).c_str(),
               first_step, fmtTime(d.max_abs).c_str(), fmtTime(d.max_rel).c_str());
  return 1;
}

int Replay::run() {
  if (!tr_.hasInstance(inst_)) throw RunError("the recording has no module '" + inst_ + "'");
  links_.setup();
  pos_.dt = tr_.dt();
  steps_ = static_cast<long long>(tr_.steps());
  std::fprintf(stderr, "floe replay: module '%s' (%s), stable dt %s s, recorded dt %s s, %lld steps\n", inst_.c_str(),
               l_.spec.exec.c_str(), fmtTime(l_.stable_dt).c_str(), fmtTime(pos_.dt).c_str(), steps_);
  meshCalls();
  initialize();
  steps();
  finalize();
  return report();
}

}  // namespace

int replayModule(Links& links, RunPosition& pos, const Scene& scene, const RunOptions& opts) {
  Link& l = links.at(0);
  TrafficReader tr((std::filesystem::path(opts.out_dir) / "traffic.h5").string());
  return Replay(links, l, pos, scene, opts, tr).run();
}

}  // namespace floe::orch
