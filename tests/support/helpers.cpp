#include "helpers.hpp"
#include "floe/h5.hpp"

#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace floe::test {

Result sh(const std::string& command) {
  Result r;
  auto t0 = std::chrono::steady_clock::now();
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) throw std::runtime_error("popen failed");
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::string bin(const std::string& exe) { return std::string(FLOE_BIN_DIR) + "/" + exe; }
std::string source(const std::string& path) { return std::string(FLOE_SOURCE_DIR) + "/" + path; }

std::string tempDir(const std::string& tag) {
  auto d = std::filesystem::temp_directory_path() / ("floe-test-" + tag + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

namespace {

// The JSON document in `text`: the whole text, or (output with a progress line or a verdict
// around it) from its first '{' to its last '}'. Throws, showing the text, if there is none.
nlohmann::json parseJson(const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
  }
  const auto a = text.find('{'), b = text.rfind('}');
  try {
    if (a != std::string::npos && b != std::string::npos && b > a) return nlohmann::json::parse(text.substr(a, b - a + 1));
  } catch (const nlohmann::json::exception&) {
  }
  throw std::runtime_error("JSON: no JSON object in:\n" + text);
}

// Every member named `key`, at any depth.
void collect(const nlohmann::json& v, const std::string& key, std::vector<const nlohmann::json*>& out) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (it.key() == key) out.push_back(&it.value());
      collect(it.value(), key, out);
    }
  } else if (v.is_array()) {
    for (const auto& e : v) collect(e, key, out);
  }
}

}  // namespace

bool jsonHas(const std::string& json, const std::string& key) {
  std::vector<const nlohmann::json*> found;
  collect(parseJson(json), key, found);
  return !found.empty();
}

double jsonNumber(const std::string& json, const std::string& key) {
  const nlohmann::json doc = parseJson(json);
  std::vector<const nlohmann::json*> found;
  collect(doc, key, found);
  if (found.empty()) throw std::runtime_error("JSON: no key \"" + key + "\" in:\n" + json);
  if (found.size() > 1)
    throw std::runtime_error("JSON: key \"" + key + "\" occurs " + std::to_string(found.size()) + " times");
  if (!found[0]->is_number()) throw std::runtime_error("JSON: \"" + key + "\" is not a number: " + found[0]->dump());
  return found[0]->get<double>();
}

void writeFile(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::vector<double> readDataset(const std::string& file, const std::string& path) {
  const floe::h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid()) throw std::runtime_error("cannot open " + file);
  std::vector<double> v;
  const floe::h5::Read r = floe::h5::readArray(f, path, v);
  if (r != floe::h5::Read::Ok)
    throw std::runtime_error((r == floe::h5::Read::Missing ? "no dataset " : "cannot read ") + path + " in " + file);
  return v;
}

int countProcesses(const std::string& needle) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream f(e.path() / "cmdline");
    std::string cmd((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    // Zombies have an empty command line.
    if (cmd.find(needle) != std::string::npos && cmd.find("sh -c") == std::string::npos) ++n;
  }
  return n;
}

}  // namespace floe::test
