#include "keys_cmd.hpp"

// As in main.cpp (one cxxopts configuration per program): --names is split here.
#define CXXOPTS_VECTOR_DELIMITER '\0'
#include <cxxopts.hpp>
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "floe/curve.hpp"

namespace floe::orch {

namespace fs = std::filesystem;

int keysCommand(int argc, char** argv) {
  cxxopts::Options opts("floe keys", "ZeroMQ CURVE keys for modules started by hand on other hosts");
  opts.positional_help("DIR");
  opts.add_options()("dir", "key directory", cxxopts::value<std::string>())(
      "names", "one key pair per module instance name (default: one pair 'module' for all)",
      cxxopts::value<std::string>())("h,help", "show help");
  opts.parse_positional({"dir"});
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc - 1, argv + 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floe keys: %s\n%s", e.what(), opts.help().c_str());
    return 2;
  }
  if (a.count("help")) {
    std::printf("%s", opts.help().c_str());
    return 0;
  }
  if (!a.count("dir")) {
    std::fprintf(stderr, "floe keys: DIR is required\n%s", opts.help().c_str());
    return 2;
  }
  std::string dir = a["dir"].as<std::string>();
  std::vector<std::string> names{curve::kSharedModuleName};
  if (a.count("names")) {
    names.clear();
    std::string list = a["names"].as<std::string>();
    for (std::size_t p = 0;;) {
      std::size_t c = list.find(',', p);
      names.push_back(list.substr(p, c == std::string::npos ? std::string::npos : c - p));
      if (c == std::string::npos) break;
      p = c + 1;
    }
  }
  for (const std::string& n : names)
    if (n.empty() || n == curve::kServerName || n.find_first_of("/. ") != std::string::npos) {
      std::fprintf(stderr, "floe keys: --names: '%s' is not a module instance name\n", n.c_str());
      return 2;
    }
  try {
    std::error_code ec;
    if (!fs::exists(dir)) {
      fs::create_directories(dir, ec);
      if (ec || chmod(dir.c_str(), 0700) != 0) throw std::runtime_error(dir + ": cannot be created");
    } else if (!fs::is_directory(dir)) {
      throw std::runtime_error(dir + ": not a directory");
    }
    // Every file is checked before the first is written: all or nothing.
    std::vector<std::string> wanted;
    bool have_server = fs::exists(fs::path(dir) / "floe.key_secret");
    if (!have_server) wanted.push_back(curve::kServerName);
    for (const std::string& n : names) wanted.push_back(n);
    for (const std::string& n : wanted)
      for (const char* ext : {".key", ".key_secret"})
        if (fs::exists(fs::path(dir) / (n + ext)))
          throw std::runtime_error((fs::path(dir) / (n + ext)).string() + ": exists (floe keys never overwrites a key)");
    if (have_server) curve::readSecret(dir, curve::kServerName);  // a damaged pair is said now
    for (const std::string& n : wanted) curve::writePair(dir, n, curve::generate());
    std::printf("floe keys: %s: %s%s\n", dir.c_str(), have_server ? "kept floe.key*, " : "wrote floe.key*, ", [&] {
      std::string s = "wrote";
      for (const std::string& n : names) s += " " + n + ".key*";
      return s;
    }().c_str());
    std::printf("  the scene names the directory (modules.<name>.keys: %s); a module host needs floe.key and its\n"
                "  own <name>.key + <name>.key_secret (never floe.key_secret): <module> --connect tcp://HOST:PORT"
                " --keys DIR\n",
                dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floe keys: %s\n", e.what());
    return 1;
  }
}

}  // namespace floe::orch
