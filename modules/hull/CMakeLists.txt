add_library(floe_hull_core STATIC hull.cpp mesh.cpp lindqvist.cpp regions.cpp riska.cpp)
target_include_directories(floe_hull_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(floe_hull_core PUBLIC floe_interfaces PRIVATE fmt::fmt)
add_executable(floe-hull main.cpp)
target_link_libraries(floe-hull PRIVATE floe_hull_core)
# A tool, not a module (a floe-* executable would be listed by `floe modules`).
add_executable(lindqvist-tool lindqvist_main.cpp)
target_link_libraries(lindqvist-tool PRIVATE floe_hull_core)
set_target_properties(lindqvist-tool PROPERTIES OUTPUT_NAME floe_lindqvist)
