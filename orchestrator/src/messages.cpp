#include "messages.hpp"

namespace floe::orch {

std::uint32_t cellBlockComponents(const std::string& cell_type) {
  int k = cell_type == "hex8" ? 8 : cell_type == "quad4" ? 4 : cell_type == "tri3" ? 3 : 1;
  return static_cast<std::uint32_t>(k);
}

SetMeshMessage setMeshMessage(const std::string& mesh, std::span<const double> points,
                              std::span<const double> cells, const std::string& cell_type) {
  SetMeshMessage m;
  m.header.name = mesh;
  m.header.text = cell_type;
  m.blocks = {OutBlock{"points", 3, nullptr, points}, OutBlock{"cells", cellBlockComponents(cell_type), nullptr, cells}};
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

wire::Header stepHeader(long long step, double dt, const std::string& global_text) {
  wire::Header h;
  h.step = static_cast<std::uint64_t>(step);
  h.time = step * dt;
  h.dt = dt;
  h.text = global_text;
  return h;
}

}  // namespace floe::orch
