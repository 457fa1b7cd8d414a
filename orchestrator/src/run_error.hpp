// The orchestrator's run (coupler.cpp and its parts): errors already phrased for the user,
// the time format they use, and where in the run they happen.
#pragma once

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>

namespace floe::orch {

// An error already phrased for the user (names the module, the step and the time).
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A module process that ended, was stopped, hung or lost its connection (not one that reported
// an error): the failures that health.retries retries.
class ModuleFailure : public RunError {
 public:
  ModuleFailure(const std::string& what, std::string module, long long step)
      : RunError(what), module_(std::move(module)), step_(step) {}
  const std::string& module() const { return module_; }
  long long step() const { return step_; }  // the step under way (-1 before the time loop)

 private:
  std::string module_;
  long long step_;
};

// Writes `text` to `path` (a temporary name: the caller renames it when complete); a failed
// write (disk full, file-size limit) removes it and is a RunError naming the file.
void writeWhole(const std::filesystem::path& path, const std::string& text);

// A time in messages: %.6g.
std::string fmtTime(double t);

// Where the run is: the step under way (-1 before the time loop) and the time step.
struct RunPosition {
  long long step = -1;
  double dt = 0;
  // " at step N (t = T s)", or "" before the time loop.
  std::string when() const {
    if (step < 0) return "";
    return " at step " + std::to_string(step) + " (t = " + fmtTime(step * dt) + " s)";
  }
};

}  // namespace floe::orch
