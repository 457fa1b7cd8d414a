# PD: the kernel / material / lattice library (also driven by tests and floe-bench) and the module.
add_library(floe_pd_core STATIC src/bond_law.cpp src/pd_model.cpp src/pd_kernel.cpp src/pd_module.cpp src/contact.cpp src/short_range.cpp src/floes.cpp src/water_flow.cpp src/sheet_bending.cpp)
target_include_directories(floe_pd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(floe_pd_core PUBLIC floe_interfaces OpenMP::OpenMP_CXX Eigen3::Eigen PRIVATE fmt::fmt)
# Its FMA contraction: FLOE_FMA_TARGETS in the top-level CMakeLists.txt (the one policy).
# The bond loop also with -fno-trapping-math: floe never enables a floating-point trap, and
# without it GCC must predicate the loop's division and surface correction on the failure test
# (they could trap), which puts them behind the square root: the bond kernel took about 1.45x as
# long (docs/performance.md). Its products and sums are written as explicit std::fma, so no new
# contraction can appear when the compiler if-converts the loop: the double results are bitwise
# those of the kernel before the change (ship_ice_small, plate_crack_pd and beam_pdfem h5diff-equal,
# 2026-12-17); `precision: mixed` moved at float rounding level (docs/performance.md).
set(FLOE_PD_KERNEL_OPTIONS -fno-trapping-math)
option(FLOE_PD_VEC_REPORT "Print the compiler's vectorisation report for the PD kernel" OFF)
if(FLOE_PD_VEC_REPORT)
  list(APPEND FLOE_PD_KERNEL_OPTIONS -fopt-info-vec-all=pd_kernel.vec.txt)
endif()
set_source_files_properties(src/pd_kernel.cpp PROPERTIES COMPILE_OPTIONS "${FLOE_PD_KERNEL_OPTIONS}")

add_executable(floe-pd src/main.cpp)
target_link_libraries(floe-pd PRIVATE floe_pd_core)
