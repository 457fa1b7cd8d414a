#include "summary.hpp"
#include "floe/write_error.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "floe/json.hpp"

namespace floe::orch {

void writeWhole(const std::filesystem::path& path, const std::string& text) {
  errno = 0;
  std::ofstream f(path);
  f << text;
  f.close();
  if (!f) {
    const std::string why = floe::writeErrorReason(errno);
    std::error_code ec;
    std::filesystem::remove(path, ec);
    throw RunError("cannot write " + path.string() + why);
  }
}

ModuleResults finalizeModules(Links& links, double timeout_s) {
  ModuleResults results;
  for (auto& l : links) links.ask(*l, wire::Type::Finalize);
  links.await(links.all(), timeout_s, [&](Link& l, InMessage&& m) {
    std::map<std::string, double> r;
    std::istringstream lines(m.header.text);
    auto v = m.block(0);
    std::size_t i = 0;
    for (std::string s; std::getline(lines, s) && i < v.size(); ++i) r[s] = v[i];
    results.emplace_back(l.spec.name, std::move(r));
  });
  return results;
}

void writeSummary(const SceneFile& file, const std::string& out_dir, const RunTotals& run,
                  const ModuleResults& results, const std::vector<std::unique_ptr<Exchange>>& exchanges) {
  // Names "a[i]" and "a/b" form arrays and objects (json::results).
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>> members;
  for (const auto& [name, r] : results) members.emplace_back(name, json::results(r));
  std::map<std::string, int> count;
  for (const auto& [name, r] : members)
    for (const auto& [k, v] : r) ++count[k];
  json::Object o;
  o.add("scene", run.scene).add("steps", run.steps).add("dt", run.dt).add("simulated_s", run.steps * run.dt);
  o.add("wall_s", run.wall_s);
  o.add("stable_dt", run.stable_dt).add("stopped_by", run.stopped_by).add("retries", run.retries);
  for (auto& [name, r] : members)
    for (const auto& [k, v] : r) o.raw(count[k] > 1 || o.has(k) ? name + "." + k : k, v);
  // exchanges[i].report: the total the target received in the last step, one component.
  for (auto& ex : exchanges)
    if (!ex->spec.report.empty()) {
      if (o.has(ex->spec.report))
        throw RunError(file.error(ex->spec.path + ".report", "summary key '" + ex->spec.report +
                                                                 "' is also reported by a module"));
      o.add(ex->spec.report, ex->received[ex->spec.report_component]);
    }
  namespace fs = std::filesystem;
  fs::path tmp = fs::path(out_dir) / "summary.json.tmp";
  writeWhole(tmp, o.str() + "\n");
  std::error_code ec;
  fs::rename(tmp, fs::path(out_dir) / "summary.json", ec);
  if (ec) throw RunError("cannot write " + (fs::path(out_dir) / "summary.json").string() + ": " + ec.message());
  std::fprintf(stderr, "floe: %lld steps, %s s simulated, %.3f s wall; wrote %s/summary.json\n", run.steps,
               fmtTime(run.steps * run.dt).c_str(), run.wall_s, out_dir.c_str());
}

}  // namespace floe::orch
