// floe: the orchestrator.
//   floe run SCENE --out DIR [--set key=value]... [--record] [--checkpoint-every N]   run a scene
//   floe run --restart DIR [--checkpoint-every N]   resume a run from its last checkpoint
//   floe replay DIR --module NAME [--exec EXE] [--tolerance T]   one module against a recording
//   floe check SCENE [--set key=value]... [--quick] validate: configure, set up, check dt and
//                                                   mappings; no time step (exit 0 valid, 1 invalid)
//   floe modules                                    the module executables found, and what each declares
//   floe floes DIR [--step N | --all]               the floes of a run's PD ice (floes.json, floes.png)
//   floe keys DIR [--names NAME,...]                CURVE keys for modules on other hosts (keys_cmd.hpp)
// --set values may hold commas ([16, 4, 4]): never split option values.
#define CXXOPTS_VECTOR_DELIMITER '\0'
#include <cxxopts.hpp>
#include <hdf5.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>

#include "coupler.hpp"
#include "floe/wire.hpp"
#include "floes_cmd.hpp"
#include "keys_cmd.hpp"
#include "lindqvist_cmd.hpp"
#include "modules_cmd.hpp"
#include "scene.hpp"

namespace {

int usage(FILE* f) {
  std::fprintf(f,
               "usage:\n"
               "  floe run SCENE --out DIR [--set KEY=VALUE]... [--quiet] [--record] [--checkpoint-every N]\n"
               "  floe run --restart DIR [--checkpoint-every N]\n"
               "  floe replay DIR --module NAME [--exec EXE] [--tolerance T] [--compare all|last]\n"
               "  floe check SCENE [--set KEY=VALUE]... [--quick]\n"
               "  floe lindqvist SCENE [--set KEY=VALUE]...\n"
               "  floe floes DIR [--step N | --all] [--module NAME]\n"
               "  floe keys DIR [--names NAME,...]\n"
               "  floe modules\n"
               "  floe --version\n"
               "\nSCENE is a YAML file (see configs/ and docs/scene-format.md); --set overrides any key,\n"
               "e.g. --set time.steps=100 --set modules.fem.exec=floe-fem-implicit\n"
               "--record stores every exchanged field of every step in DIR/traffic.h5; `floe replay` then runs\n"
               "one module alone on the recorded inputs and compares its outputs (bitwise, or within --tolerance,\n"
               "relative). --checkpoint-every N writes DIR/checkpoints/ every N steps; --restart DIR resumes the\n"
               "run in DIR (scene: DIR/scene.yaml) from the last one, with a bitwise identical results.h5.\n"
               "health.retries: N in the scene restarts every module from the last checkpoint when one fails;\n"
               "SIGUSR1 to floe writes a checkpoint at the next step and the run goes on.\n");
  return f == stderr ? 2 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace floe::orch;
  // Every HDF5 failure is reported by floe with the file's name, without HDF5's own error
  // stack; and the library is not shut down at exit, where HDF5 1.10 crashes on a file whose
  // close failed after a failed write (disk full, file-size limit). floe closes its files itself.
  H5dont_atexit();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (argc < 2) return usage(stderr);
  std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help" || cmd == "help") return usage(stdout);
  if (cmd == "--version") {
    std::printf("floe 0.1.0 (wire protocol %u)\n", floe::wire::kProtocolVersion);
    return 0;
  }
  if (cmd == "modules") return listModules();
  if (cmd == "lindqvist") return lindqvistCommand(argc, argv);
  if (cmd == "floes") return floesCommand(argc, argv);
  if (cmd == "keys") return keysCommand(argc, argv);
  if (cmd != "run" && cmd != "check" && cmd != "replay") {
    std::fprintf(stderr, "floe: unknown command '%s'\n", cmd.c_str());
    return usage(stderr);
  }

  cxxopts::Options opts("floe " + cmd, "");
  opts.add_options()("scene", "scene file", cxxopts::value<std::string>())(
      "out", "output directory", cxxopts::value<std::string>())(
      "set", "override a scene key: KEY=VALUE", cxxopts::value<std::vector<std::string>>())(
      "quiet", "no progress line")("quick", "floe check: configuration only (no module setup)")("record", "store every exchanged field in DIR/traffic.h5")(
      "checkpoint-every", "checkpoint every N steps", cxxopts::value<std::string>())(
      "restart", "resume the run in DIR from its last checkpoint", cxxopts::value<std::string>())(
      "module", "floe replay: the module instance to replay", cxxopts::value<std::string>())(
      "exec", "floe replay: run this executable instead of the recorded one", cxxopts::value<std::string>())(
      "tolerance", "floe replay: relative tolerance (0: bitwise)", cxxopts::value<double>())(
      "compare", "floe replay: all (every step) or last (the last step only)", cxxopts::value<std::string>())("h,help", "help");
  opts.parse_positional({"scene"});
  cxxopts::ParseResult args;
  try {
    args = opts.parse(argc - 1, argv + 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floe %s: %s\n", cmd.c_str(), e.what());
    return 2;
  }
  if (args.count("help")) return usage(stdout);
  auto refuse = [&](const std::string& why) {
    std::fprintf(stderr, "floe %s: %s\n", cmd.c_str(), why.c_str());
    return 2;
  };
  std::vector<std::string> sets;
  if (args.count("set")) sets = args["set"].as<std::vector<std::string>>();
  RunOptions ro;
  ro.check_only = cmd == "check";
  ro.progress = !args.count("quiet");
  std::string scene_path;
  if (cmd != "replay") {
    for (const char* o : {"module", "exec", "tolerance", "compare"})
      if (args.count(o)) return refuse(std::string("--") + o + " belongs to floe replay");
  }
  if (cmd != "check" && args.count("quick")) return refuse("--quick belongs to floe check");
  ro.quick = args.count("quick") > 0;
  if (cmd != "run") {
    for (const char* o : {"record", "checkpoint-every", "restart"})
      if (args.count(o)) return refuse(std::string("--") + o + " belongs to floe run");
  }
  if (cmd == "replay") {
    // floe replay DIR --module NAME: the positional argument is the recorded run's directory.
    if (!args.count("scene")) return refuse("the directory of a run made with --record is required");
    if (!args.count("module")) return refuse("--module NAME is required (the module instance to replay)");
    ro.out_dir = args["scene"].as<std::string>();
    ro.replay_module = args["module"].as<std::string>();
    if (args.count("tolerance")) {
      ro.replay_tolerance = args["tolerance"].as<double>();
      if (!(ro.replay_tolerance >= 0)) return refuse("--tolerance must be >= 0");
    }
    if (args.count("compare")) {
      std::string c = args["compare"].as<std::string>();
      if (c != "all" && c != "last") return refuse("--compare must be 'all' or 'last', got '" + c + "'");
      ro.replay_last_only = c == "last";
    }
    if (args.count("exec")) sets.push_back("modules." + ro.replay_module + ".exec=" + args["exec"].as<std::string>());
    scene_path = (std::filesystem::path(ro.out_dir) / "scene.yaml").string();
    if (!std::filesystem::exists(scene_path)) return refuse(scene_path + " does not exist (not a floe run directory)");
  } else if (cmd == "run" && args.count("restart")) {
    if (args.count("scene") || args.count("out") || args.count("set") || args.count("record"))
      return refuse("--restart DIR takes the scene and output directory from DIR (no SCENE, --out, --set or --record)");
    ro.out_dir = args["restart"].as<std::string>();
    ro.restart = true;
    scene_path = (std::filesystem::path(ro.out_dir) / "scene.yaml").string();
    if (!std::filesystem::exists(scene_path)) return refuse(scene_path + " does not exist (not a floe run directory)");
  } else {
    if (!args.count("scene")) return refuse("a SCENE file is required");
    scene_path = args["scene"].as<std::string>();
    if (cmd == "run") {
      if (!args.count("out")) return refuse("--out DIR is required");
      ro.out_dir = args["out"].as<std::string>();
    }
  }
  if (cmd == "run") {
    ro.record = args.count("record") > 0;
    if (args.count("checkpoint-every")) {
      // Parsed here: cxxopts' integer parser trips a GCC 12 -Wrestrict false positive.
      std::string v = args["checkpoint-every"].as<std::string>();
      char* end = nullptr;
      ro.checkpoint_every = std::strtoll(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || ro.checkpoint_every <= 0)
        return refuse("--checkpoint-every must be a positive number of steps, got '" + v + "'");
    }
  }
  installSignalHandlers();
  try {
    SceneFile file(scene_path, sets);
    if (cmd == "replay" && !file.parse().modules.empty()) {
      bool found = false;
      std::string have;
      for (const auto& m : file.parse().modules) {
        found |= m.name == ro.replay_module;
        have += (have.empty() ? "" : ", ") + m.name;
      }
      if (!found) return refuse("the recorded scene has no module '" + ro.replay_module + "' (it has " + have + ")");
    }
    Scene scene = file.parse();
    return runScene(file, scene, ro);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "floe: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floe: error: %s\n", e.what());
    return 1;
  }
}
