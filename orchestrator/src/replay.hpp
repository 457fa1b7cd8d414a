// floe replay: one module of a recorded run (--record) runs alone, fed the inputs recorded in
// DIR/traffic.h5 through the same messages as in the run (messages.hpp); its outputs are
// compared with the recorded ones, bitwise (tolerance 0) or relative to the largest value.
#pragma once

#include "coupler.hpp"
#include "links.hpp"
#include "run_error.hpp"

namespace floe::orch {

// Replays opts.replay_module, the only module of `links` (launched, handshaken, described and
// configured). Prints the report (JSON) on stdout and the verdict on stderr; returns the exit
// status (0: the recording was reproduced).
int replayModule(Links& links, RunPosition& pos, const Scene& scene, const RunOptions& opts);

}  // namespace floe::orch
