// floe: the orchestrator.
//   floe run SCENE --out DIR [--set key=value]...   run a scene
//   floe check SCENE [--set key=value]...           validate only (exit 0 valid, 1 invalid)
//   floe modules                                    the module executables found, and what each declares
// --set values may hold commas ([16, 4, 4]): never split option values.
#define CXXOPTS_VECTOR_DELIMITER '\0'
#include <cxxopts.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>

#include "coupler.hpp"
#include "floe/wire.hpp"
#include "lindqvist_cmd.hpp"
#include "modules_cmd.hpp"
#include "scene.hpp"

namespace {

int usage(FILE* f) {
  std::fprintf(f,
               "usage:\n"
               "  floe run SCENE --out DIR [--set KEY=VALUE]... [--quiet]\n"
               "  floe check SCENE [--set KEY=VALUE]...\n"
               "  floe lindqvist SCENE [--set KEY=VALUE]...\n"
               "  floe modules\n"
               "  floe --version\n"
               "\nSCENE is a YAML file (see configs/ and docs/scene-format.md); --set overrides any key,\n"
               "e.g. --set time.steps=100 --set modules.fem.exec=floe-fem-implicit\n");
  return f == stderr ? 2 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace floe::orch;
  if (argc < 2) return usage(stderr);
  std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help" || cmd == "help") return usage(stdout);
  if (cmd == "--version") {
    std::printf("floe 0.1.0 (wire protocol %u)\n", floe::wire::kProtocolVersion);
    return 0;
  }
  if (cmd == "modules") return listModules();
  if (cmd == "lindqvist") return lindqvistCommand(argc, argv);
  if (cmd != "run" && cmd != "check") {
    std::fprintf(stderr, "floe: unknown command '%s'\n", cmd.c_str());
    return usage(stderr);
  }

  cxxopts::Options opts("floe " + cmd, "");
  opts.add_options()("scene", "scene file", cxxopts::value<std::string>())(
      "out", "output directory", cxxopts::value<std::string>())(
      "set", "override a scene key: KEY=VALUE", cxxopts::value<std::vector<std::string>>())(
      "quiet", "no progress line")("h,help", "help");
  opts.parse_positional({"scene"});
  cxxopts::ParseResult args;
  try {
    args = opts.parse(argc - 1, argv + 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floe %s: %s\n", cmd.c_str(), e.what());
    return 2;
  }
  if (args.count("help")) return usage(stdout);
  if (!args.count("scene")) {
    std::fprintf(stderr, "floe %s: a SCENE file is required\n", cmd.c_str());
    return 2;
  }
  std::vector<std::string> sets;
  if (args.count("set")) sets = args["set"].as<std::vector<std::string>>();
  RunOptions ro;
  ro.check_only = cmd == "check";
  ro.progress = !args.count("quiet");
  if (cmd == "run") {
    if (!args.count("out")) {
      std::fprintf(stderr, "floe run: --out DIR is required\n");
      return 2;
    }
    ro.out_dir = args["out"].as<std::string>();
  }
  installSignalHandlers();
  try {
    SceneFile file(args["scene"].as<std::string>(), sets);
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
