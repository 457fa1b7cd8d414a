// The shared module runner: owns the command line, the ZeroMQ socket, the message loop and
// error reporting, so that a module's main() is one line:
//
//   int main(int argc, char** argv) { return floe::runModule<MyModule>(argc, argv); }
//
// Command line (every module):
//   --connect ENDPOINT   orchestrator endpoint (ipc://... or tcp://HOST:PORT); required to run
//   --name NAME          instance name in the scene (default: the module's kind)
//   --scene NAME         the scene it is started for: an orchestrator running another refuses it
//   --keys DIR           CURVE: DIR/floe.key and DIR/<name or module>.key_secret (floe/curve.hpp)
//   --describe           print the module's description as JSON and exit 0
//   --check FILE         validate a YAML file holding this module's section, exit 0 / 1
//   --help
#pragma once

#include <cstdio>
#include <memory>

#include "floe/module.hpp"

namespace floe {

int runModuleMain(Module& module, int argc, char** argv);

template <class T>
int runModule(int argc, char** argv) {
  try {
    auto module = std::make_unique<T>();
    return runModuleMain(*module, argc, argv);
  } catch (const std::exception& e) {
    // Construction failed before the runner could report it.
    std::fprintf(stderr, "floe module: fatal: %s\n", e.what());
    return 1;
  }
}

}  // namespace floe
