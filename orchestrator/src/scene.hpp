// A scene: the YAML file, its --set overrides, and the orchestrator's own sections validated.
// Module sections are validated by the modules themselves (CONFIGURE); errors coming back
// with a key path are located here (file and line).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace floe::orch {

// A scene error: "FILE:LINE: KEY: message". Exit status 1.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FieldRef {
  std::string instance, mesh, field;  // "pd/embedded.force" -> pd, embedded, force
  std::string meshKey() const { return instance + "/" + mesh; }
  std::string str() const { return instance + "/" + mesh + "." + field; }
};

struct ExchangeSpec {
  FieldRef from, to;
  std::string mapping;  // a name of the mapping registry (mapping_registry.hpp)
  std::string path;     // "exchanges.0"
  // Optional: the total of one component of this (extensive) field, as received by the target,
  // reported in summary.json under this name (e.g. coupling_force_N, component 2 = z).
  std::string report;
  int report_component = 2;
};

struct ModuleSpec {
  std::string name;     // instance name
  std::string exec;     // as written
  std::string connect;  // non-empty: wait for a module started by hand on this endpoint
  std::string keys;     // non-empty: CURVE on `connect`, admitting the module keys of this directory
  bool insecure = false;  // plain tcp to a non-loopback address, said explicitly
  // Words put before the module's command line when floe starts it (taskset -c 1, srun -n 1,
  // numactl ...): the first is an executable, found as exec is.
  std::vector<std::string> launcher;
  std::string section;  // the module's own keys as YAML text
  std::string path;     // "modules.<name>"
};

struct StopWhen {
  std::string scalar;                // the first of scalars (messages)
  std::vector<std::string> scalars;  // stop when the largest of them is below `below`
  double below = 0;
  long long min_steps = 0;
};

struct Scene {
  std::string file;
  std::string name;
  std::vector<ModuleSpec> modules;
  std::vector<ExchangeSpec> exchanges;
  std::optional<double> dt;  // empty: auto
  double safety = 0.8;
  std::optional<long long> steps;
  std::optional<double> end;
  bool force_dt = false;
  std::optional<StopWhen> stop_when;
  long long output_interval = 1;
  long long field_interval = 0;
  double timeout_s = 60;
  double setup_timeout_s = 600;
  // health.retries: how many times a module that exits, crashes or hangs is survived (every
  // module restarted from the last complete checkpoint); 0: the run stops.
  long long retries = 0;
};

class SceneFile {
 public:
  // Loads FILE and applies overrides "a.b.c=value" (value parsed as YAML). Throws SceneError.
  SceneFile(const std::string& file, const std::vector<std::string>& overrides);
  // Validates the orchestrator's sections. Throws SceneError naming file, line and key.
  Scene parse() const;
  // "FILE:LINE: " (or "FILE (--set KEY): ") for a key path.
  std::string where(const std::string& key_path) const;
  std::string error(const std::string& key_path, const std::string& message) const;
  const std::string& file() const { return file_; }
  // The scene after --set, as YAML (written to DIR/scene.yaml for reproducibility).
  std::string resolvedYaml() const;

 private:
  void indexLines(const YAML::Node& node, const std::string& path);
  std::string file_;
  YAML::Node root_;
  std::map<std::string, int> lines_;
  std::vector<std::string> overridden_;
};

}  // namespace floe::orch
