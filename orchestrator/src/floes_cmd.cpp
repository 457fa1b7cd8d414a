#include "floes_cmd.hpp"

#define CXXOPTS_VECTOR_DELIMITER '\0'
#include <cxxopts.hpp>
#include <hdf5.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "floe/h5.hpp"
#include "floe/hdf5_quiet.hpp"
#include "floe/json.hpp"

#ifndef FLOE_TOOLS_SOURCE_DIR
#define FLOE_TOOLS_SOURCE_DIR ""
#endif

namespace floe::orch {

namespace {

namespace fs = std::filesystem;

struct Fail : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// One output step of DIR/<name>.xdmf: its time and the HDF5 paths of the fields used here.
struct Grid {
  double time = 0;
  std::string geometry, displacement, floe;
};

std::string dataPath(const std::string& block, const std::string& tag_start) {
  const auto a = block.find(tag_start);
  if (a == std::string::npos) return "";
  const auto d = block.find("<DataItem", a);
  const auto b = block.find('>', d);
  const auto e = block.find("</DataItem>", b);
  if (d == std::string::npos || b == std::string::npos || e == std::string::npos) return "";
  std::string text = block.substr(b + 1, e - b - 1);
  const auto colon = text.find(':');
  if (colon != std::string::npos) text = text.substr(colon + 1);
  text.erase(0, text.find_first_not_of(" \n\t"));
  text.erase(text.find_last_not_of(" \n\t") + 1);
  return text;
}

std::vector<Grid> readXdmf(const fs::path& path) {
  const std::string x = slurp(path);
  std::vector<Grid> out;
  std::size_t pos = 0;
  while ((pos = x.find("GridType=\"Uniform\"", pos)) != std::string::npos) {
    const auto end = x.find("</Grid>", pos);
    if (end == std::string::npos) break;
    const std::string block = x.substr(pos, end - pos);
    pos = end;
    Grid g;
    const auto t = block.find("<Time Value=\"");
    if (t != std::string::npos) g.time = std::strtod(block.c_str() + t + 13, nullptr);
    g.geometry = dataPath(block, "<Geometry");
    g.displacement = dataPath(block, "<Attribute Name=\"displacement\"");
    g.floe = dataPath(block, "<Attribute Name=\"floe\"");
    out.push_back(g);
  }
  return out;
}

std::vector<double> readDoubles(hid_t file, const std::string& h5name, const std::string& path) {
  floe::QuietHdf5 quiet;
  std::vector<double> v;
  const floe::h5::Read r = floe::h5::readArray(file, path, v);
  if (r != floe::h5::Read::Ok) throw Fail(h5name + (r == floe::h5::Read::Missing ? ": no dataset " : ": cannot read ") + path);
  return v;
}

struct Floe {
  int id = 0;
  std::size_t particles = 0, columns = 0;
  double area = 0, length = 0;
  std::array<double, 3> centroid{0, 0, 0};
};

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

// Floes of one output: labels (0 sheet, -1 rubble, 1..n floes), reference points, displacement.
json::Value stepJson(int index, const Grid& g, const std::vector<double>& ref, const std::vector<double>& u,
                     const std::vector<double>& label, double dx, bool plane) {
  const std::size_t n = label.size();
  double x0 = 0, y0 = 0;
  for (std::size_t p = 0; p < n; ++p) {
    x0 = p ? std::min(x0, ref[3 * p]) : ref[3 * p];
    y0 = p ? std::min(y0, ref[3 * p + 1]) : ref[3 * p + 1];
  }
  int nf = 0;
  std::size_t sheet = 0, rubble = 0;
  for (double l : label) {
    if (!(l == std::floor(l)) || l < -1) throw Fail("floe label " + json::number(l) + " is not -1, 0 or a floe number");
    nf = std::max(nf, static_cast<int>(l));
    sheet += l == 0;
    rubble += l == -1;
  }
  std::vector<Floe> floes(static_cast<std::size_t>(nf));
  std::vector<std::vector<long long>> cols(floes.size());
  for (std::size_t p = 0; p < n; ++p) {
    const int f = static_cast<int>(label[p]);
    if (f <= 0) continue;
    auto& fl = floes[static_cast<std::size_t>(f - 1)];
    ++fl.particles;
    for (int d = 0; d < 3; ++d) fl.centroid[d] += ref[3 * p + d] + u[3 * p + d];
    const long long ix = std::llround((ref[3 * p] - x0) / dx), iy = std::llround((ref[3 * p + 1] - y0) / dx);
    cols[static_cast<std::size_t>(f - 1)].push_back(plane ? static_cast<long long>(p) : ix * 4294967296LL + iy);
  }
  std::vector<double> lengths;
  double total_area = 0;
  json::Value list = json::Value::array();
  for (std::size_t i = 0; i < floes.size(); ++i) {
    auto& fl = floes[i];
    fl.id = static_cast<int>(i) + 1;
    if (fl.particles == 0) throw Fail("floe " + std::to_string(fl.id) + " has no particle (labels not 1..n)");
    auto& c = cols[i];
    std::sort(c.begin(), c.end());
    fl.columns = static_cast<std::size_t>(std::unique(c.begin(), c.end()) - c.begin());
    fl.area = static_cast<double>(fl.columns) * dx * dx;
    fl.length = std::sqrt(fl.area);
    for (int d = 0; d < 3; ++d) fl.centroid[d] /= static_cast<double>(fl.particles);
    lengths.push_back(fl.length);
    total_area += fl.area;
    list.push_back({{"id", fl.id},
                    {"particles", fl.particles},
                    {"columns", fl.columns},
                    {"area_m2", fl.area},
                    {"length_m", fl.length},
                    {"centroid_m", {fl.centroid[0], fl.centroid[1], fl.centroid[2]}}});
  }
  double mean = 0;
  for (double l : lengths) mean += l;
  mean = lengths.empty() ? std::nan("") : mean / static_cast<double>(lengths.size());
  return {{"output", index},
          {"time_s", json::real(g.time)},
          {"particles", n},
          {"sheet_particles", sheet},
          {"rubble_particles", rubble},
          {"floe_count", nf},
          {"floe_median_length_m", json::real(median(lengths))},
          {"floe_mean_length_m", json::real(mean)},
          {"floe_area_m2", json::real(total_area)},
          {"floes", std::move(list)}};
}

std::string findTool() {
  if (const char* env = std::getenv("FLOE_TOOLS_DIR"); env && *env) {
    const fs::path p = fs::path(env) / "plot_floes.py";
    if (!fs::exists(p)) throw Fail(p.string() + " not found (FLOE_TOOLS_DIR=" + env + ")");
    return p.string();
  }
  const fs::path p = fs::path(FLOE_TOOLS_SOURCE_DIR) / "plot_floes.py";
  if (std::string(FLOE_TOOLS_SOURCE_DIR).empty() || !fs::exists(p))
    throw Fail("the plot tool " + p.string() + " is not found (set FLOE_TOOLS_DIR to the folder holding plot_floes.py)");
  return p.string();
}

std::string shellQuote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

}  // namespace

int floesCommand(int argc, char** argv) {
  cxxopts::Options opts("floe floes", "");
  opts.add_options()("dir", "run directory", cxxopts::value<std::string>())(
      "step", "the field output N (0 = first; default: the last)", cxxopts::value<int>())(
      "all", "every field output (a series in floes.json; floes.png of the last)")(
      "module", "the PD module instance (default: the one whose fields hold `floe`)", cxxopts::value<std::string>())(
      "h,help", "help");
  opts.parse_positional({"dir"});
  cxxopts::ParseResult args;
  try {
    args = opts.parse(argc - 1, argv + 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floe floes: %s\n", e.what());
    return 2;
  }
  if (args.count("help")) {
    std::printf("usage: floe floes DIR [--step N | --all] [--module NAME]\n"
                "the floes (connected components of the intact-bond graph) of a run's PD ice at a field\n"
                "output: writes DIR/floes.json and DIR/floes.png (docs/floes.md)\n");
    return 0;
  }
  if (!args.count("dir")) {
    std::fprintf(stderr, "floe floes: a run directory DIR is required\n");
    return 2;
  }
  if (args.count("step") && args.count("all")) {
    std::fprintf(stderr, "floe floes: --step and --all exclude each other\n");
    return 2;
  }
  const fs::path dir = args["dir"].as<std::string>();
  // A running floe-pd holds its field file open for writing, and HDF5 locks it: read it without
  // the lock (the writer flushes after every output; the plot tool inherits the setting).
  setenv("HDF5_USE_FILE_LOCKING", "FALSE", 0);
  try {
    const fs::path scene_path = dir / "scene.yaml";
    if (!fs::exists(scene_path)) throw Fail(scene_path.string() + " does not exist (not a floe run directory)");
    YAML::Node scene;
    try {
      scene = YAML::LoadFile(scene_path.string());
    } catch (const std::exception& e) {
      throw Fail(scene_path.string() + ": " + e.what());
    }
    if (!scene["modules"] || !scene["modules"].IsMap()) throw Fail(scene_path.string() + ": no modules");
    // The PD instance: the module whose field file has the `floe` field.
    std::string name;
    std::vector<Grid> grids;
    std::vector<std::string> names;
    for (const auto& m : scene["modules"]) names.push_back(m.first.as<std::string>());
    if (args.count("module")) {
      name = args["module"].as<std::string>();
      if (std::find(names.begin(), names.end(), name) == names.end())
        throw Fail(scene_path.string() + ": no module '" + name + "'");
    }
    std::string found;
    for (const auto& n : names) {
      if (!name.empty() && n != name) continue;
      const fs::path x = dir / (n + ".xdmf");
      if (!fs::exists(x)) continue;
      auto g = readXdmf(x);
      bool has = false;
      for (const auto& s : g) has = has || !s.floe.empty();
      if (!has) continue;
      if (!found.empty())
        throw Fail("modules '" + found + "' and '" + n + "' both write the field `floe`: choose one with --module");
      found = n;
      grids = std::move(g);
    }
    if (found.empty())
      throw Fail(name.empty() ? "no " + dir.string() + "/<module>.xdmf holds the field `floe` (a floe-pd run with field "
                                                          "outputs, output.fields > 0, is needed)"
                              : (dir / (name + ".xdmf")).string() + " is missing or holds no field `floe`");
    name = found;
    grids.erase(std::remove_if(grids.begin(), grids.end(), [](const Grid& g) { return g.floe.empty(); }), grids.end());
    const YAML::Node sec = scene["modules"][name];
    if (!sec["dx"]) throw Fail(scene_path.string() + ": modules." + name + ".dx is missing");
    const double dx = sec["dx"].as<double>();
    const double m = sec["horizon_factor"] ? sec["horizon_factor"].as<double>() : 3.0;
    const bool plane = sec["dimension"] && sec["dimension"].as<int>() == 2;
    if (!(dx > 0)) throw Fail(scene_path.string() + ": modules." + name + ".dx must be > 0");

    const int n_out = static_cast<int>(grids.size());
    std::vector<int> chosen;
    if (args.count("all")) {
      for (int i = 0; i < n_out; ++i) chosen.push_back(i);
    } else {
      const int s = args.count("step") ? args["step"].as<int>() : n_out - 1;
      if (s < 0 || s >= n_out)
        throw Fail("--step " + std::to_string(s) + ": " + dir.string() + "/" + name + ".xdmf has field outputs 0 to " +
                   std::to_string(n_out - 1));
      chosen.push_back(s);
    }

    const fs::path h5 = dir / (name + "_fields.h5");
    floe::h5::Id file;
    {
      floe::QuietHdf5 quiet;
      if (fs::exists(h5)) file = floe::h5::Id(H5Fopen(h5.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    }
    if (!file.valid()) throw Fail("cannot open " + h5.string());
    std::vector<json::Value> entries;
    for (int i : chosen) {
      const Grid& g = grids[static_cast<std::size_t>(i)];
      const auto ref = readDoubles(file, h5.string(), g.geometry);
      const auto label = readDoubles(file, h5.string(), g.floe);
      auto u = g.displacement.empty() ? std::vector<double>(ref.size(), 0.0)
                                      : readDoubles(file, h5.string(), g.displacement);
      if (ref.size() != 3 * label.size() || u.size() != ref.size())
        throw Fail(h5.string() + ": output " + std::to_string(i) + ": " + std::to_string(label.size()) +
                   " labels for " + std::to_string(ref.size() / 3) + " points");
      entries.push_back(stepJson(i, g, ref, u, label, dx, plane));
    }
    file.close();

    // breaking_length_m comes from floe-pd's finalize (it needs the hull at every output).
    json::Value breaking = nullptr;
    const bool finished = fs::exists(dir / "summary.json");
    if (finished) {
      try {
        std::ifstream in(dir / "summary.json");
        const json::Value s = json::Value::parse(in);
        if (s.contains("breaking_length_m") && s["breaking_length_m"].is_number()) breaking = s["breaking_length_m"];
      } catch (const std::exception& e) {
        throw Fail((dir / "summary.json").string() + ": " + e.what());
      }
    }
    json::Value o = {
        {"dir", dir.string()},
        {"module", name},
        {"dx_m", dx},
        {"min_floe_length_m", m * dx},
        {"definitions",
         "components of the intact-bond graph; label 0 = level ice (components held by a boundary condition or "
         "the FEM, else the largest), -1 = rubble (equivalent length below the horizon delta), 1..n = floes; "
         "area = distinct (x, y) reference lattice columns x dx^2, length = sqrt(area), centroid = mean current "
         "position (docs/floes.md)"},
        {"run_finished", finished},
        {"breaking_length_m", breaking}};
    for (const auto& [k, v] : entries.back().items()) o[k] = v;  // the output chosen (the last of --all)
    if (args.count("all")) o["series"] = entries;
    const fs::path out = dir / "floes.json", tmp = dir / "floes.json.tmp";
    {
      std::ofstream f(tmp);
      f << json::text(o) << "\n";
      if (!f) throw Fail("cannot write " + tmp.string());
    }
    fs::rename(tmp, out);

    // The picture: tools/plot_floes.py DIR.
    const std::string tool = findTool();
    const char* py_env = std::getenv("FLOE_PYTHON");
    const std::string py = py_env && *py_env ? py_env : "/usr/bin/python3";
    if (py.find('/') != std::string::npos && !fs::exists(py))
      throw Fail("python interpreter " + py + " not found (set FLOE_PYTHON; the tool needs numpy, h5py, matplotlib)");
    const std::string cmd = shellQuote(py) + " " + shellQuote(tool) + " " + shellQuote(dir.string());
    std::fflush(stdout);
    const int rc = std::system(cmd.c_str());
    if (rc != 0)
      throw Fail("'" + cmd + "' failed (" +
                 (rc == -1 ? std::string("cannot start it")
                           : WIFEXITED(rc) ? "exit status " + std::to_string(WEXITSTATUS(rc)) : std::string("killed")) +
                 ")");
    std::fprintf(stderr, "floe floes: wrote %s and %s\n", out.string().c_str(), (dir / "floes.png").string().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floe floes: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace floe::orch
