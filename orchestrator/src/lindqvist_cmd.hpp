// floe lindqvist SCENE [--set KEY=VALUE]...: Lindqvist's (1989) level-ice resistance for the
// scene's ship, as one JSON object on stdout. The orchestrator knows nothing of hulls: the
// numbers come from the scene's module that declares the result `lindqvist_total_N` (floe-hull
// with an `ice:` block), run alone through configure, setup and finalize, zero steps — the same
// code that puts these keys into the summary.json of a ship scene (docs/hull.md).
#pragma once

namespace floe::orch {

// Exit status: 0, 1 (scene error, no or several such modules, no `ice:` block), 2 (usage).
int lindqvistCommand(int argc, char** argv);

}  // namespace floe::orch
