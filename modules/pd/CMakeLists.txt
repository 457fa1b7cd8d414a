# PD: the kernel / material / lattice library (also driven by tests and floe-bench) and the module.
add_library(floe_pd_core STATIC src/bond_law.cpp src/pd_model.cpp src/pd_kernel.cpp src/pd_module.cpp src/contact.cpp src/short_range.cpp src/floes.cpp src/water_flow.cpp src/sheet_bending.cpp)
target_include_directories(floe_pd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(floe_pd_core PUBLIC floe_interfaces OpenMP::OpenMP_CXX Eigen3::Eigen)
# Its FMA contraction: FLOE_FMA_TARGETS in the top-level CMakeLists.txt (the one policy).
option(FLOE_PD_VEC_REPORT "Print the compiler's vectorisation report for the PD kernel" OFF)
if(FLOE_PD_VEC_REPORT)
  set_source_files_properties(src/pd_kernel.cpp PROPERTIES COMPILE_OPTIONS "-fopt-info-vec-all=pd_kernel.vec.txt")
endif()

add_executable(floe-pd src/main.cpp)
target_link_libraries(floe-pd PRIVATE floe_pd_core)
