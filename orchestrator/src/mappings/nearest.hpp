// nearest: each target point takes the value of the nearest source point (a k-d tree over the
// source points, nanoflann; ties go to the lower index). Any meshes, points only included.
#pragma once

#include "mapping.hpp"

namespace floe::orch::mappings {

// Each row point takes the value of the nearest column point. Throws std::runtime_error if
// `cols` has no points (and `rows` has some).
Mapping nearest(const MeshData& rows, const MeshData& cols);
// The registry's entry (mapping_registry.cpp): needs nothing.
MappingKind nearestKind();

}  // namespace floe::orch::mappings
