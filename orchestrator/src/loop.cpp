#include "loop.hpp"

#include <fmt/format.h>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "coupler.hpp"
#include "messages.hpp"

namespace floe::orch {

using wire::Header;
using wire::Type;

void Progress::show(long long done, long long steps, double dt, bool final_line) {
  if (!enabled_) return;
  auto now = Clock::now();
  double since = std::chrono::duration<double>(now - last_).count();
  bool tty = isatty(2);
  if (!final_line && since < (tty ? 0.25 : 10.0)) return;
  last_ = now;
  double el = std::chrono::duration<double>(now - start_).count();
  double rate = el > 0 ? static_cast<double>(done - first_) / el : 0;
  double eta = rate > 0 ? (steps - done) / rate : 0;
  const std::string line =
      fmt::format("step {}/{}  t = {:.6g} s  {:.4g} steps/s  ETA {:.0f} s", done, steps, done * dt, rate, eta);
  if (tty) std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), final_line ? "\n" : "");
  else std::fprintf(stderr, "floe: %s\n", line.c_str());
}

// ---------------------------------------------------------------- output files
namespace {

// One run writes into an output directory at a time: floe holds an exclusive lock (flock) on
// the directory itself from here to its exit (kept across health.retries' attempts; closed on
// exec, so the modules do not hold it). The modules write their field files without HDF5's
// file lock, so that readers can open them between outputs: this lock is what keeps a second
// `floe run --out DIR` or `floe run --restart DIR` from writing into the same files.
void lockOutputDirectory(const std::string& dir) {
  static int held_fd = -1;
  static std::string held_dir;
  if (held_fd >= 0 && held_dir == dir) return;
  int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw RunError("cannot open the output directory " + dir + ": " + std::strerror(errno));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    close(fd);
    if (err == EWOULDBLOCK)
      throw RunError("the output directory " + dir + " is in use by another floe run (which holds a lock on it " +
                     "until it ends): wait for that run, stop it, or choose another --out");
    throw RunError("cannot lock the output directory " + dir + ": " + std::strerror(err));
  }
  if (held_fd >= 0) close(held_fd);
  held_fd = fd;
  held_dir = dir;
}

}  // namespace

void TimeLoop::prepareOutput() {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(opts_.out_dir, ec);
  if (ec) throw RunError("cannot create the output directory " + opts_.out_dir + ": " + ec.message());
  lockOutputDirectory(opts_.out_dir);
  for (const char* f : {"summary.json", "results.h5", "results.h5.part", "results.h5.tmp", "traffic.h5"})
    fs::remove(fs::path(opts_.out_dir) / f, ec);
  if (!opts_.restart) {
    fs::remove_all(fs::path(opts_.out_dir) / "checkpoints", ec);
    writeWhole(fs::path(opts_.out_dir) / "scene.yaml.tmp", file_.resolvedYaml());
    fs::rename(fs::path(opts_.out_dir) / "scene.yaml.tmp", fs::path(opts_.out_dir) / "scene.yaml", ec);
    if (ec) throw RunError("cannot write " + (fs::path(opts_.out_dir) / "scene.yaml").string() + ": " + ec.message());
  }
  results_.create((fs::path(opts_.out_dir) / "results.h5").string(), scene_.name, pos_.dt);
  // The rows so far go into every checkpoint: kept for --checkpoint-every and for one asked
  // for by SIGUSR1 at any step (8 bytes per value recorded).
  results_.keepHistory();
  if (opts_.record) {
    traffic_.create((fs::path(opts_.out_dir) / "traffic.h5").string(), scene_.name, pos_.dt);
    for (auto& l : links_) {
      traffic_.setText(l->spec.name, "exec", l->spec.exec);
      traffic_.setText(l->spec.name, "setup", l->mesh_calls);
      for (const auto& m : l->set_meshes) traffic_.setMesh(l->spec.name, m.name, m.points, m.cells, m.cell_type);
    }
  }
}

void TimeLoop::closeFiles() {
  results_.close();
  if (traffic_.isOpen()) {
    traffic_.setSteps(static_cast<std::uint64_t>(recorded_steps_));
    traffic_.close();
  }
}

void TimeLoop::output(long long step, bool last) {
  for (auto& l : links_) {
    Header h;
    h.name = opts_.out_dir;
    h.text = l->spec.name;
    h.step = static_cast<std::uint64_t>(step);
    h.time = step * pos_.dt;
    h.aux = static_cast<std::uint64_t>(output_index_) | (last ? (std::uint64_t(1) << 63) : 0);
    links_.ask(*l, Type::Output, h);
  }
  links_.await(links_.all(), scene_.setup_timeout_s, [](Link&, InMessage&&) {});
  ++output_index_;
  results_.flush();
}

// --record: the blocks of a module's last reply, as row `row` of /<instance>/out.
void TimeLoop::recordOutputs(Link& l, std::uint64_t row) {
  const InMessage& m = l.current;
  if (row == 0) traffic_.setText(l.spec.name, "out_text", m.header.text);
  for (std::size_t i = 0; i < m.header.blocks.size(); ++i)
    traffic_.append(l.spec.name, "out", m.header.blocks[i].name, static_cast<int>(m.header.blocks[i].components),
                    m.block(i), row);
}

void TimeLoop::recordInputs(Link& l, std::uint64_t row) {
  std::string order;
  for (const OutBlock& b : l.out_blocks) {
    std::span<const double> v = b.buffer ? b.buffer->view() : b.view;
    traffic_.append(l.spec.name, "in", b.name, static_cast<int>(b.components), v, row);
    order += b.name + "\n";
  }
  if (row == 0) traffic_.setText(l.spec.name, "in_order", order);
}

// ---------------------------------------------------------------- INITIALIZE
void TimeLoop::initialize() {
  // Which written fields anyone reads, per module.
  std::map<Link*, std::string> needed;
  for (auto& ex : plan_.exchanges) needed[ex->src] += ex->src_block + "\n";
  for (auto& l : links_) {
    l->needed = needed[l.get()];
    links_.ask(*l, Type::Initialize, initializeHeader(pos_.dt, l->needed));
  }
  links_.await(links_.all(), scene_.setup_timeout_s, [this](Link& l, InMessage&& m) { storeReply(l, std::move(m)); });
  if (traffic_.isOpen())
    for (auto& l : links_) {
      traffic_.setText(l->spec.name, "initialize", l->needed);
      recordOutputs(*l, 0);
    }
  declareColumns();
  if (scene_.stop_when) resolveStopScalars();
  reduceGlobals();
  if (!opts_.restart) record(0);
}

void TimeLoop::declareColumns() {
  // Columns of results.h5: every module's scalars, then the global sums.
  std::vector<std::string> cols;
  for (auto& l : links_)
    for (const auto& n : l->scalar_names) {
      if (n.rfind("sum:", 0) == 0) {
        if (std::find(global_names_.begin(), global_names_.end(), n.substr(4)) == global_names_.end())
          global_names_.push_back(n.substr(4));
      }
      cols.push_back(l->spec.name + "/" + n);
    }
  for (const auto& g : global_names_) cols.push_back("global/" + g);
  for (std::size_t e = 0; e < plan_.exchanges.size(); ++e)
    if (plan_.exchanges[e]->src_field.extensive)
      for (const char* side : {"sent", "received"})
        for (const char* d : {"x", "y", "z"})
          cols.push_back("exchange" + std::to_string(e) + "/" + side + "_" + d);
  global_values_.assign(global_names_.size(), 0.0);
  global_text_.clear();
  for (const auto& g : global_names_) global_text_ += g + "\n";
  if (traffic_.isOpen())
    for (auto& l : links_) traffic_.setText(l->spec.name, "global_text", global_text_);
  results_.columns(cols);
  columns_fixed_ = true;
}

// time.stop_when.scalar: one name or a list (the run stops when the largest is below).
void TimeLoop::resolveStopScalars() {
  for (const std::string& s : scene_.stop_when->scalars) resolveStopScalar(s);
}

void TimeLoop::resolveStopScalar(const std::string& s) {
  if (s.rfind("sum:", 0) == 0) {
    auto it = std::find(global_names_.begin(), global_names_.end(), s.substr(4));
    if (it == global_names_.end())
      throw RunError(file_.error("time.stop_when.scalar", "no module reports the global sum '" + s + "'"));
    stops_.push_back({nullptr, static_cast<int>(it - global_names_.begin())});
    return;
  }
  auto dot = s.find('.');
  Link* l = dot == std::string::npos ? nullptr : links_.byName(s.substr(0, dot));
  if (l) {
    auto it = std::find(l->scalar_names.begin(), l->scalar_names.end(), s.substr(dot + 1));
    if (it != l->scalar_names.end()) {
      stops_.push_back({l, static_cast<int>(it - l->scalar_names.begin())});
      return;
    }
  }
  std::string have;
  for (auto& link : links_)
    for (const auto& n : link->scalar_names) have += (have.empty() ? "" : ", ") + link->spec.name + "." + n;
  throw RunError(file_.error("time.stop_when.scalar", "no module reports the scalar '" + s + "'; reported: " + have));
}

// ---------------------------------------------------------------- a step
std::span<const double> TimeLoop::sourceValues(const Exchange& ex) {
  const Link& s = *ex.src;
  // A State field of step n is the source's value before it advanced in this step.
  const InMessage& m = (ex.src_field.timing == FieldTiming::State && s.stepped) ? s.previous : s.current;
  int i = m.find(ex.src_block);
  if (i < 0) throw RunError(s.label() + " did not send " + ex.spec.from.str() + pos_.when());
  return m.block(static_cast<std::size_t>(i));
}

void TimeLoop::mapInputs(Link& l) {
  for (Exchange* ex : l.inputs) {
    std::span<const double> in = sourceValues(*ex);
    std::span<double> out = ex->buffer.writable();
    int c = ex->dst_field.components;
    std::size_t expect = ex->map.sourcePoints() * c;
    if (in.size() != expect)
      throw RunError(ex->src->label() + " sent " + std::to_string(in.size()) + " values of " +
                     ex->spec.from.str() + ", expected " + std::to_string(expect) + pos_.when());
    ex->map.apply(in, out, c);
    if (ex->src_field.extensive) {
      for (int d = 0; d < 3; ++d) ex->sent[d] = ex->received[d] = 0;
      int cc = std::min(c, 3);
      for (std::size_t i = 0; i < in.size(); i += c)
        for (int d = 0; d < cc; ++d) ex->sent[d] += in[i + d];
      for (std::size_t i = 0; i < out.size(); i += c)
        for (int d = 0; d < cc; ++d) ex->received[d] += out[i + d];
    }
  }
}

void TimeLoop::storeReply(Link& l, InMessage&& m) {
  l.previous = std::move(l.current);
  l.current = std::move(m);
  l.stepped = true;
  // Scalars: names come with every reply.
  int si = l.current.find("scalars");
  if (si < 0) throw RunError(l.label() + " sent no scalars block" + pos_.when());
  const std::string& text = l.current.header.text;
  if (text != l.scalar_text) {
    if (columns_fixed_) throw RunError(l.label() + " changed the names of its per-step scalars" + pos_.when());
    l.scalar_text = text;
    l.scalar_names.clear();
    std::istringstream lines(text);
    for (std::string s; std::getline(lines, s);) l.scalar_names.push_back(s);
  }
  auto values = l.current.block(static_cast<std::size_t>(si));
  if (values.size() != l.scalar_names.size())
    throw RunError(l.label() + " sent " + std::to_string(values.size()) + " scalar values for " +
                   std::to_string(l.scalar_names.size()) + " names" + pos_.when());
}

void TimeLoop::reduceGlobals() {
  std::fill(global_values_.begin(), global_values_.end(), 0.0);
  for (auto& l : links_) {
    auto v = l->current.block(static_cast<std::size_t>(l->current.find("scalars")));
    for (std::size_t i = 0; i < l->scalar_names.size(); ++i) {
      const std::string& n = l->scalar_names[i];
      if (n.rfind("sum:", 0) != 0) continue;
      for (std::size_t g = 0; g < global_names_.size(); ++g)
        if (global_names_[g] == n.substr(4)) global_values_[g] += v[i];
    }
  }
}

void TimeLoop::record(long long step) {
  row_.clear();
  for (auto& l : links_) {
    auto v = l->current.block(static_cast<std::size_t>(l->current.find("scalars")));
    row_.insert(row_.end(), v.begin(), v.end());
  }
  row_.insert(row_.end(), global_values_.begin(), global_values_.end());
  for (auto& ex : plan_.exchanges)
    if (ex->src_field.extensive) {
      row_.insert(row_.end(), ex->sent, ex->sent + 3);
      row_.insert(row_.end(), ex->received, ex->received + 3);
    }
  results_.append(static_cast<std::uint64_t>(step), step * pos_.dt, row_);
}

double TimeLoop::stopValue() {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& [link, index] : stops_) {
    double x;
    if (!link) {
      x = global_values_[index];
    } else {
      auto v = link->current.block(static_cast<std::size_t>(link->current.find("scalars")));
      x = v[index];
    }
    if (!std::isfinite(x)) return x;
    worst = std::max(worst, x);
  }
  return worst;
}

bool TimeLoop::stopNow(long long done) {
  if (!scene_.stop_when || done < scene_.stop_when->min_steps) return false;
  double v = stopValue();
  if (!std::isfinite(v)) {
    pos_.step = done;
    throw RunError("time.stop_when scalar '" + scene_.stop_when->scalar + "' is not finite" + pos_.when() +
                   ": the run went unstable");
  }
  return v < scene_.stop_when->below;
}

// Whether the scalars after step `done` are read: results.h5 (the run loop's record() below), a
// traffic recording (every step) and time.stop_when (every step: a stop records its step).
bool TimeLoop::scalarsRecorded(long long done) const {
  return traffic_.isOpen() || scene_.stop_when || done % scene_.output_interval == 0 || done == plan_.steps;
}

void TimeLoop::sendStep(Link& l, long long n) {
  mapInputs(l);
  l.out_blocks.clear();
  for (Exchange* ex : l.inputs)
    l.out_blocks.push_back({ex->dst_block, static_cast<std::uint32_t>(ex->dst_field.components), &ex->buffer, {}});
  if (!global_names_.empty()) l.out_blocks.push_back({"global", 1, nullptr, global_values_});
  links_.ask(l, Type::Step, stepHeader(n, pos_.dt, global_text_, scalarsRecorded(n + 1)), l.out_blocks);
  if (traffic_.isOpen()) recordInputs(l, static_cast<std::uint64_t>(n));
}

void TimeLoop::advance(long long n) {
  for (auto& l : links_) l->stepped = false;
  for (auto& level : plan_.levels) {
    for (Link* l : level) sendStep(*l, n);
    links_.await(level, scene_.timeout_s, [this](Link& l, InMessage&& m) { storeReply(l, std::move(m)); });
    if (traffic_.isOpen())
      for (Link* l : level) recordOutputs(*l, static_cast<std::uint64_t>(n) + 1);
  }
}

// ---------------------------------------------------------------- the loop
void TimeLoop::run() {
  initialize();
  long long n = 0;
  if (opts_.restart) {
    Checkpoints::Restored r = checkpoints_.restore(results_);
    n = r.step;
    output_index_ = r.output_index;
    reduceGlobals();
  } else if (scene_.field_interval > 0) {
    output(0, false);
  }
  progress_.start(n);
  stopped_by_ = "steps";
  for (; n < plan_.steps; ++n) {
    pos_.step = n;
    advance(n);
    recorded_steps_ = n + 1;
    reduceGlobals();
    long long done = n + 1;
    bool stop = stopNow(done);
    bool last = done == plan_.steps;
    if (done % scene_.output_interval == 0 || last || stop) record(done);
    if (scene_.field_interval > 0 && done % scene_.field_interval == 0 && !last && !stop) output(done, false);
    // SIGUSR1 (a scheduler's warning, a person): a checkpoint after this step, as
    // --checkpoint-every would write it; the run goes on.
    bool asked = g_checkpoint_request.exchange(0) != 0;
    bool periodic = opts_.checkpoint_every > 0 && done % opts_.checkpoint_every == 0;
    if ((periodic || asked) && !last && !stop) {
      checkpoints_.write(done, output_index_, results_);
      if (asked)
        std::fprintf(stderr, "%sfloe: SIGUSR1: checkpoint of step %lld written to %s/checkpoints/step_%lld\n",
                     isatty(2) && opts_.progress ? "\n" : "", done, opts_.out_dir.c_str(), done);
    }
    progress_.show(done, plan_.steps, pos_.dt, false);
    if (stop) {
      stopped_by_ = "stop_when";
      ++n;
      break;
    }
  }
  steps_done_ = n;
  pos_.step = n;
  progress_.show(n, plan_.steps, pos_.dt, true);
}

}  // namespace floe::orch
