#include "summary.hpp"
#include "floe/write_error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "floe/json.hpp"

namespace floe::orch {

std::string fmtTime(double t) { return fmt::format("{:.6g}", t); }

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
  // In the scene's module order, not the order the replies came in (which varies from run to
  // run): summary.json lists its keys the same way every time.
  std::vector<std::string> order;
  for (auto& l : links) order.push_back(l->spec.name);
  std::stable_sort(results.begin(), results.end(), [&](const auto& a, const auto& b) {
    return std::find(order.begin(), order.end(), a.first) < std::find(order.begin(), order.end(), b.first);
  });
  return results;
}

void writeSummary(const SceneFile& file, const std::string& out_dir, const RunTotals& run,
                  const ModuleResults& results, const std::vector<std::unique_ptr<Exchange>>& exchanges) {
  // Names "a[i]" and "a/b" form arrays and objects (json::results).
  std::vector<std::pair<std::string, json::Value>> members;
  for (const auto& [name, r] : results) members.emplace_back(name, json::results(r));
  std::map<std::string, int> count;
  for (const auto& [name, r] : members)
    for (const auto& [k, v] : r.items()) ++count[k];
  json::Value o = {{"scene", run.scene},
                   {"steps", run.steps},
                   {"dt", json::real(run.dt)},
                   {"simulated_s", json::real(run.steps * run.dt)},
                   {"wall_s", json::real(run.wall_s)},
                   {"stable_dt", json::real(run.stable_dt)},
                   {"stopped_by", run.stopped_by},
                   {"retries", run.retries}};
  for (auto& [name, r] : members)
    for (auto& [k, v] : r.items()) o[count[k] > 1 || o.contains(k) ? name + "." + k : k] = v;
  // exchanges[i].report: the total the target received in the last step, one component.
  for (auto& ex : exchanges)
    if (!ex->spec.report.empty()) {
      if (o.contains(ex->spec.report))
        throw RunError(file.error(ex->spec.path + ".report", "summary key '" + ex->spec.report +
                                                                 "' is also reported by a module"));
      o[ex->spec.report] = json::real(ex->received[ex->spec.report_component]);
    }
  namespace fs = std::filesystem;
  fs::path tmp = fs::path(out_dir) / "summary.json.tmp";
  writeWhole(tmp, json::text(o) + "\n");
  std::error_code ec;
  fs::rename(tmp, fs::path(out_dir) / "summary.json", ec);
  if (ec) throw RunError("cannot write " + (fs::path(out_dir) / "summary.json").string() + ": " + ec.message());
  std::fprintf(stderr, "floe: %lld steps, %s s simulated, %.3f s wall; wrote %s/summary.json\n", run.steps,
               fmtTime(run.steps * run.dt).c_str(), run.wall_s, out_dir.c_str());
}

}  // namespace floe::orch
