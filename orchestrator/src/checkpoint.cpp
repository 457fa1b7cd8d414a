#include "checkpoint.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include "floe/checkpoint.hpp"

namespace floe::orch {

namespace fs = std::filesystem;
using wire::Header;
using wire::Type;

namespace {

// Exchange e's total of component d of the values sent by its source or received by its
// destination in the last step (Exchange::sent, received), e.g. "exchange0.sent_total_c2".
std::string exchangeEntry(std::size_t e, const char* what, int d) {
  return "exchange" + std::to_string(e) + "." + what + "_total_c" + std::to_string(d);
}

}  // namespace

fs::path Checkpoints::root() const { return fs::path(opts_.out_dir) / "checkpoints"; }

// ---------------------------------------------------------------- checkpoint
void Checkpoints::write(long long step, int output_index, const ResultsFile& results) {
  fs::path dir = root() / name(step);
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir, ec);
  if (ec) throw RunError("cannot create the checkpoint directory " + dir.string() + ": " + ec.message());
  for (auto& l : links_) {
    Header h;
    h.name = (dir / (l->spec.name + ".h5")).string();
    links_.ask(*l, Type::Checkpoint, h);
  }
  links_.await(links_.all(), scene_.setup_timeout_s, [](Link&, InMessage&&) {});
  writeState(dir, step, output_index, results);
  makeLatest(step);
}

void Checkpoints::writeState(const fs::path& dir, long long step, int output_index, const ResultsFile& results) {
  CheckpointWriter w((dir / "orchestrator.h5").string(), "floe");
  w.putText("scene", scene_.name);
  w.put("step", static_cast<double>(step));
  w.put("dt", pos_.dt);
  w.put("output_index", static_cast<double>(output_index));
  w.put("checkpoint_every", static_cast<double>(opts_.checkpoint_every));
  w.put("rows", results.history());
  w.put("flushes", results.flushes());
  for (auto& l : links_) {
    const InMessage& m = l->current;
    std::string p = "link." + l->spec.name + ".";
    std::string names;
    std::vector<double> comps;
    for (std::size_t i = 0; i < m.header.blocks.size(); ++i) {
      names += m.header.blocks[i].name + "\n";
      comps.push_back(m.header.blocks[i].components);
      w.put(p + "block" + std::to_string(i), m.block(i));
    }
    w.putText(p + "text", m.header.text);
    w.putText(p + "blocks", names);
    w.put(p + "components", comps);
  }
  for (std::size_t e = 0; e < plan_.exchanges.size(); ++e) {
    const Exchange& ex = *plan_.exchanges[e];
    for (int d = 0; d < 3; ++d) {
      w.scalar(exchangeEntry(e, "sent", d), ex.sent[d]);
      w.scalar(exchangeEntry(e, "received", d), ex.received[d]);
    }
  }
  w.commit();
}

void Checkpoints::makeLatest(long long step) {
  fs::path root = this->root();
  std::error_code ec;
  writeWhole(root / "latest.tmp", name(step) + "\n");
  fs::rename(root / "latest.tmp", root / "latest", ec);
  if (ec) throw RunError("cannot write " + (root / "latest").string() + ": " + ec.message());
  // Keep this checkpoint and the one before it.
  if (!last_.empty() && !previous_.empty()) fs::remove_all(root / previous_, ec);
  previous_ = last_;
  last_ = name(step);
}

// ---------------------------------------------------------------- restart
long long Checkpoints::checkCompatible(const CheckpointReader& r) {
  if (r.text("scene") != scene_.name)
    throw RunError("cannot restart: the checkpoint is of scene '" + r.text("scene") + "', not '" + scene_.name + "'");
  double dt = r.scalar("dt");
  if (dt != pos_.dt)
    throw RunError("cannot restart: the checkpoint was made with dt = " + fmtTime(dt) + " s, this run chose " +
                   fmtTime(pos_.dt) + " s (was the scene changed?)");
  long long step = static_cast<long long>(r.scalar("step"));
  if (step > plan_.steps)
    throw RunError("cannot restart: the checkpoint is at step " + std::to_string(step) + ", after the end (" +
                   std::to_string(plan_.steps) + " steps)");
  return step;
}

// The module's last reply before the checkpoint, as if it had just come.
void Checkpoints::restoreLink(Link& l, const CheckpointReader& r) {
  std::string p = "link." + l.spec.name + ".";
  if (!r.has(p + "text")) throw RunError("cannot restart: the checkpoint has no state of module '" + l.spec.name + "'");
  InMessage m;
  m.peer = l.spec.name;
  m.header.text = r.text(p + "text");
  if (m.header.text != l.scalar_text)
    throw RunError(l.label() + " reports other scalars than when the checkpoint was made");
  std::istringstream names(r.text(p + "blocks"));
  std::vector<double> comps = r.doubles(p + "components");
  std::size_t i = 0;
  for (std::string b; std::getline(names, b); ++i) {
    std::vector<double> v = r.doubles(p + "block" + std::to_string(i));
    wire::Block blk;
    blk.name = b;
    blk.components = static_cast<std::uint32_t>(comps.at(i));
    blk.count = v.size() / blk.components;
    m.header.blocks.push_back(blk);
    m.frames.emplace_back(v.data(), v.size() * sizeof(double));
  }
  l.current = std::move(m);
  l.previous = InMessage{};
}

Checkpoints::Restored Checkpoints::restore(ResultsFile& results) {
  std::string latest;
  std::ifstream(root() / "latest") >> latest;
  if (latest.empty())
    throw RunError(opts_.out_dir + " has no checkpoint (" + (root() / "latest").string() +
                   " is missing): run the scene with --checkpoint-every N first");
  fs::path dir = root() / latest;
  std::unique_ptr<CheckpointReader> r;
  try {
    r = std::make_unique<CheckpointReader>((dir / "orchestrator.h5").string(), "floe");
  } catch (const std::exception& e) {
    throw RunError(std::string("cannot restart: ") + e.what());
  }
  long long step = checkCompatible(*r);
  for (auto& l : links_) {
    Header h;
    h.name = (dir / (l->spec.name + ".h5")).string();
    links_.ask(*l, Type::Restore, h);
  }
  pos_.step = step;
  links_.await(links_.all(), scene_.setup_timeout_s, [](Link&, InMessage&&) {});
  for (auto& l : links_) restoreLink(*l, *r);
  for (std::size_t e = 0; e < plan_.exchanges.size(); ++e) {
    // The layout of the positional array written before issue 14.
    std::vector<std::string> names;
    for (const char* what : {"sent", "received"})
      for (int d = 0; d < 3; ++d) names.push_back(exchangeEntry(e, what, d));
    const CheckpointLegacy sums(*r, "exchange" + std::to_string(e), names);
    for (int d = 0; d < 3; ++d) {
      plan_.exchanges[e]->sent[d] = sums.scalar(exchangeEntry(e, "sent", d));
      plan_.exchanges[e]->received[d] = sums.scalar(exchangeEntry(e, "received", d));
    }
  }
  Restored restored{step, static_cast<int>(r->scalar("output_index"))};
  if (opts_.checkpoint_every == 0) opts_.checkpoint_every = static_cast<long long>(r->scalar("checkpoint_every"));
  results.replay(r->doubles("rows"), r->doubles("flushes"));
  last_ = latest;
  // The newest complete checkpoint before it is the one the next checkpoint removes, as in the
  // uninterrupted run (restarts and retries leave no more checkpoints behind than it does).
  previous_.clear();
  long long best = -1;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root(), ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("step_", 0) != 0 || !fs::exists(e.path() / "orchestrator.h5")) continue;
    char* end = nullptr;
    long long s = std::strtoll(n.c_str() + 5, &end, 10);
    if (*end == '\0' && s < step && s > best) {
      best = s;
      previous_ = n;
    }
  }
  std::fprintf(stderr, "floe: restarted from %s (step %lld, t = %s s)\n", dir.string().c_str(), step,
               fmtTime(step * pos_.dt).c_str());
  return restored;
}

}  // namespace floe::orch
