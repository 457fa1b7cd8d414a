# The orchestrator's machinery as a library (floe and floe-bench use it), and `floe` itself.
# The mappings: mapping.cpp (the matrix), one file pair each in mappings/, listed in mapping_registry.cpp.
add_library(floe_orchestrator_core STATIC scene.cpp process.cpp mapping.cpp mapping_registry.cpp
            mappings/identity.cpp mappings/nearest.cpp mappings/cell_interpolation.cpp mappings/projection.cpp
            results.cpp coupler.cpp links.cpp plan.cpp messages.cpp loop.cpp checkpoint.cpp replay.cpp summary.cpp
            modules_cmd.cpp traffic.cpp curve_gate.cpp)
target_include_directories(floe_orchestrator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(floe_orchestrator_core PUBLIC floe_interfaces Eigen3::Eigen PRIVATE fmt::fmt nanoflann::nanoflann)
add_executable(floe main.cpp lindqvist_cmd.cpp floes_cmd.cpp keys_cmd.cpp)
# floe floes runs tools/plot_floes.py from this source tree (override: $FLOE_TOOLS_DIR).
set_source_files_properties(floes_cmd.cpp PROPERTIES COMPILE_DEFINITIONS FLOE_TOOLS_SOURCE_DIR="${CMAKE_SOURCE_DIR}/tools")
target_link_libraries(floe PRIVATE floe_orchestrator_core)
