#include "lindqvist_cmd.hpp"

#define CXXOPTS_VECTOR_DELIMITER '\0'
#include <cxxopts.hpp>
#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "coupler.hpp"
#include "floe/json.hpp"
#include "process.hpp"
#include "scene.hpp"

namespace floe::orch {

namespace {

// The keys printed, in this order (the hull module reports them in its finalize()): Lindqvist's
// nine, then Riska's total.
const char* const kKeys[] = {"lindqvist_crushing_N", "lindqvist_bending_N", "lindqvist_submersion_N",
                             "lindqvist_total_N",    "stem_angle_deg",      "waterline_angle_deg",
                             "flare_angle_deg",      "speed_m_per_s",       "ice_thickness_m",
                             // Riska et al. (1997), from the same `ice:` block
                             "riska_total_N"};

// `EXE --describe` (every module answers it without a scene): the results it declares.
bool declaresLindqvist(const std::string& exe) {
  std::string cmd = "timeout 10 '" + exe + "' --describe 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return false;
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  if (pclose(p) != 0 || out.empty()) return false;
  try {
    json::Value d = json::Value::parse(out);
    if (d.contains("results"))
      for (const auto& r : d["results"])
        if (r.is_string() && r.get<std::string>() == "lindqvist_total_N") return true;
  } catch (const std::exception&) {
  }
  return false;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

int lindqvistCommand(int argc, char** argv) {
  cxxopts::Options opts("floe lindqvist", "");
  opts.add_options()("scene", "scene file", cxxopts::value<std::string>())(
      "set", "override a scene key: KEY=VALUE", cxxopts::value<std::vector<std::string>>())("h,help", "help");
  opts.parse_positional({"scene"});
  cxxopts::ParseResult args;
  try {
    args = opts.parse(argc - 1, argv + 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floe lindqvist: %s\n", e.what());
    return 2;
  }
  if (args.count("help")) {
    std::printf("usage: floe lindqvist SCENE [--set KEY=VALUE]...\n"
                "prints Lindqvist's (1989) and Riska's (1997) ice resistance for the scene's hull as JSON (docs/hull.md)\n");
    return 0;
  }
  if (!args.count("scene")) {
    std::fprintf(stderr, "floe lindqvist: a SCENE file is required\n");
    return 2;
  }
  std::vector<std::string> sets;
  if (args.count("set")) sets = args["set"].as<std::vector<std::string>>();
  namespace fs = std::filesystem;
  std::string tmp;
  try {
    SceneFile file(args["scene"].as<std::string>(), sets);
    Scene scene = file.parse();
    // The module that computes Lindqvist: the one declaring lindqvist_total_N.
    std::vector<const ModuleSpec*> found;
    std::string by_hand;
    for (const ModuleSpec& m : scene.modules) {
      if (!m.connect.empty()) {  // started by hand elsewhere: cannot be asked here
        by_hand += (by_hand.empty() ? "" : ", ") + m.name;
        continue;
      }
      std::string exe = findExecutable(m.exec);
      if (exe.empty()) throw SceneError(file.error(m.path + ".exec", "executable '" + m.exec + "' not found"));
      if (declaresLindqvist(exe)) found.push_back(&m);
    }
    if (found.empty())
      throw SceneError(file.error("modules", "no module of this scene computes Lindqvist's resistance (declares "
                                             "lindqvist_total_N): floe lindqvist needs a hull module (exec: floe-hull) "
                                             "with an `ice:` block (docs/hull.md)" +
                                             (by_hand.empty() ? std::string()
                                                              : "; not asked: " + by_hand +
                                                                    " (connect: modules are started by hand)")));
    if (found.size() > 1)
      throw SceneError(file.error(found[1]->path, "two modules compute Lindqvist's resistance ('" + found[0]->name +
                                                      "' and '" + found[1]->name + "'); keep one"));
    const ModuleSpec& hull = *found[0];
    // That module alone: no exchanges, zero steps (finalize gives the numbers).
    Scene one = scene;
    one.modules = {hull};
    one.exchanges.clear();
    one.dt = 1.0;
    one.steps = 0;
    one.end.reset();
    one.stop_when.reset();
    one.force_dt = true;
    one.output_interval = 1;
    one.field_interval = 0;
    char tmpl[] = "/tmp/floe-lindqvist-XXXXXX";
    if (!mkdtemp(tmpl)) throw std::runtime_error("cannot create a temporary directory");
    tmp = tmpl;
    RunOptions ro;
    ro.out_dir = tmp;
    ro.progress = false;
    // The run's own messages (dt, summary written) go to a file; shown only if it fails.
    std::fflush(stderr);
    int saved = dup(2);
    std::string log = tmp + "/stderr.txt";
    int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd >= 0) dup2(fd, 2);
    installSignalHandlers();
    int rc = runScene(file, one, ro);
    std::fflush(stderr);
    if (fd >= 0) {
      dup2(saved, 2);
      close(fd);
    }
    close(saved);
    if (rc != 0) {
      std::string text = slurp(log);
      text.erase(0, text.find_first_not_of('\n'));  // runScene's messages start with a blank line
      std::fputs(text.c_str(), stderr);
      fs::remove_all(tmp);
      return 1;
    }
    json::Value summary = json::Value::parse(slurp(tmp + "/summary.json"));
    fs::remove_all(tmp);
    tmp.clear();
    if (!summary.contains("lindqvist_total_N"))
      throw SceneError(file.error(hull.path + ".ice", "missing: module '" + hull.name +
                                                          "' computes Lindqvist only with an `ice:` block "
                                                          "({thickness: H, ...}, docs/hull.md)"));
    json::Value o = json::Value::object();
    for (const char* k : kKeys) {
      if (!summary.contains(k) || !summary[k].is_number())
        throw std::runtime_error(std::string("module '") + hull.name + "' did not report " + k);
      o[k] = summary[k].get<double>();
    }
    std::printf("%s\n", json::text(o).c_str());
    return 0;
  } catch (const std::exception& e) {
    if (!tmp.empty()) fs::remove_all(tmp);
    std::fprintf(stderr, "floe: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace floe::orch
