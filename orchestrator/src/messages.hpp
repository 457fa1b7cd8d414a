// The requests the orchestrator builds in more than one place: the time loop and the
// meshes of the plan build them from the coupled run, floe replay from a recording (so a
// replayed module receives exactly the messages it received in the run).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "floe/channel.hpp"

namespace floe::orch {

// The components of the cells block of a mesh of `cell_type` (nodes per cell of floe/cells.hpp;
// 1 for points only). Throws std::runtime_error for an unknown cell type.
std::uint32_t cellBlockComponents(const std::string& cell_type);

// SET_MESH: the points and cells handed to the adopted mesh `mesh` of a module; the cells go
// as 64-bit integers. The blocks view `points` and `cells`, which must outlive the message.
struct SetMeshMessage {
  wire::Header header;
  std::array<OutBlock, 2> blocks;
};
SetMeshMessage setMeshMessage(const std::string& mesh, std::span<const double> points,
                              std::span<const std::int64_t> cells, const std::string& cell_type);

// GET_MESH: asks a module for its mesh `mesh`.
wire::Header getMeshHeader(const std::string& mesh);

// INITIALIZE: the time step and the written fields that anyone reads ("mesh.field" lines).
wire::Header initializeHeader(double dt, const std::string& needed);

// STEP n (from t = n dt to (n + 1) dt); `global_text` names the values of the "global" block;
// `scalars_recorded`: whether the reply's scalars are recorded (wire::kStepScalarsUnrecorded).
wire::Header stepHeader(long long step, double dt, const std::string& global_text, bool scalars_recorded);

}  // namespace floe::orch
