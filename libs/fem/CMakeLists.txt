# floe_fem_core: elements, structured box meshes, node/element sets, boundary conditions and
# assembly shared by floe-fem (explicit) and floe-fem-implicit (reference). Not a module.
add_library(floe_fem_core STATIC
  src/elements.cpp
  src/mesh.cpp
  src/model.cpp
  src/module_base.cpp)
target_include_directories(floe_fem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(floe_fem_core PUBLIC floe_interfaces Eigen3::Eigen PRIVATE fmt::fmt)
set_target_properties(floe_fem_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
