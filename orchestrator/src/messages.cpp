#include "messages.hpp"

#include "floe/cells.hpp"

namespace floe::orch {

std::uint32_t cellBlockComponents(const std::string& cell_type) {
  return static_cast<std::uint32_t>(cells::nodeCount(cells::parseName(cell_type, "SET_MESH")));
}

SetMeshMessage setMeshMessage(const std::string& mesh, std::span<const double> points,
                              std::span<const std::int64_t> cells, const std::string& cell_type) {
  SetMeshMessage m;
  m.header.name = mesh;
  m.header.text = cell_type;
  m.blocks = {OutBlock{"points", 3, nullptr, points},
              OutBlock::integers("cells", cellBlockComponents(cell_type), cells)};
  return m;
}

wire::Header getMeshHeader(const std::string& mesh) {
  wire::Header h;
  h.name = mesh;
  return h;
}

wire::Header initializeHeader(double dt, const std::string& needed) {
  wire::Header h;
  h.dt = dt;
  h.text = needed;
  return h;
}

wire::Header stepHeader(long long step, double dt, const std::string& global_text, bool scalars_recorded) {
  wire::Header h;
  h.step = static_cast<std::uint64_t>(step);
  h.time = step * dt;
  h.dt = dt;
  h.text = global_text;
  h.aux = scalars_recorded ? 0 : wire::kStepScalarsUnrecorded;
  return h;
}

}  // namespace floe::orch
