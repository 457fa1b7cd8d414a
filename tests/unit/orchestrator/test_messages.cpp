// The requests built once for the coupled run and for floe replay (orchestrator/src/messages.hpp):
// SET_MESH carries the points (3 components, doubles) and the cells (one component per node of
// the cell, 64-bit integers).
#include <catch2/catch.hpp>

#include <vector>

#include "mapping.hpp"
#include "messages.hpp"

using namespace floe::orch;

TEST_CASE("the cells block of SET_MESH has one component per node of the cell", "[messages]") {
  // Nodes of the reference cells: hexahedron 8, quadrilateral 4, triangle 3; a point cloud
  // (no cell type) sends one index per point.
  CHECK(cellBlockComponents("hex8") == 8);
  CHECK(cellBlockComponents("quad4") == 4);
  CHECK(cellBlockComponents("tri3") == 3);
  CHECK(cellBlockComponents("") == 1);
  CHECK_THROWS_WITH(cellBlockComponents("tet4"), Catch::Contains("unknown cell type 'tet4'"));
  // The mappings count the nodes of a cell as SET_MESH does (once 0 for tri3 there, 3 here).
  for (const char* type : {"", "tri3", "quad4", "hex8"}) {
    MeshData d;
    d.name = "hull/surface";
    d.cell_type = type;
    CHECK(d.nodesPerCell() == static_cast<int>(cellBlockComponents(type)));
  }
  MeshData bad;
  bad.name = "hull/surface";
  bad.cell_type = "tet4";
  CHECK_THROWS_WITH(bad.nodesPerCell(), Catch::Contains("mesh hull/surface: unknown cell type 'tet4'"));
}

TEST_CASE("SET_MESH names the mesh and the cell type and views the given arrays", "[messages]") {
  std::vector<double> points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  std::vector<std::int64_t> cells = {0, 1, 2, 3};
  SetMeshMessage m = setMeshMessage("surface", points, cells, "quad4");
  CHECK(m.header.name == "surface");
  CHECK(m.header.text == "quad4");
  REQUIRE(m.blocks.size() == 2);
  CHECK(m.blocks[0].name == "points");
  CHECK(m.blocks[0].components == 3);
  CHECK(m.blocks[0].buffer == nullptr);
  CHECK(m.blocks[0].dtype == floe::wire::Dtype::Float64);
  CHECK(m.blocks[0].view.data() == points.data());
  CHECK(m.blocks[0].view.size() == points.size());
  CHECK(m.blocks[1].name == "cells");
  CHECK(m.blocks[1].components == 4);
  CHECK(m.blocks[1].dtype == floe::wire::Dtype::Int64);
  CHECK(m.blocks[1].ints.data() == cells.data());
  CHECK(m.blocks[1].ints.size() == cells.size());
  CHECK(m.blocks[1].values() == cells.size());
}

TEST_CASE("STEP n starts at t = n dt and names the global sums", "[messages]") {
  floe::wire::Header h = stepHeader(6, 0.25, "energy\n", true);
  CHECK(h.step == 6);
  CHECK(h.time == 1.5);  // 6 x 0.25, exact in binary
  CHECK(h.dt == 0.25);
  CHECK(h.text == "energy\n");
  CHECK(h.blocks.empty());
  // Recorded scalars: aux clear, which is also what an orchestrator that never sets the bit sends.
  CHECK(h.aux == 0);
  CHECK(stepHeader(6, 0.25, "energy\n", false).aux == floe::wire::kStepScalarsUnrecorded);
}

TEST_CASE("INITIALIZE carries the time step and the fields read by others; GET_MESH the mesh", "[messages]") {
  floe::wire::Header i = initializeHeader(3.9e-8, "plate.displacement\n");
  CHECK(i.dt == 3.9e-8);
  CHECK(i.text == "plate.displacement\n");
  CHECK(getMeshHeader("surface").name == "surface");
}
