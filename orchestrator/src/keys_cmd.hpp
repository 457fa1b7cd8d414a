// floe keys DIR [--names NAME,...]: the ZeroMQ CURVE keys for modules on other hosts
// (floe/curve.hpp, docs/running.md "Modules on other hosts"). Writes floe's pair (kept when
// DIR already has one) and one pair per name (default: `module`, shared by every module).
#pragma once

namespace floe::orch {

// Exit status: 0, 1 (a key exists, DIR cannot be written, no CURVE in libzmq), 2 (usage).
int keysCommand(int argc, char** argv);

}  // namespace floe::orch
