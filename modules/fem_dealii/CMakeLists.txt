# floe-fem-dealii: an independent reference FEM on deal.II (Debian's libdeal.ii-dev 9.4), on
# floe-fem's scene keys (issue 16). Optional: without deal.II the module is not built, and the
# tests that run it fail (they never pass on a missing executable).
find_package(deal.II 9.4 QUIET HINTS /usr/share/cmake/deal.II)
if(NOT deal.II_FOUND)
  message(WARNING "deal.II 9.4 not found (Debian: libdeal.ii-dev): floe-fem-dealii is not built, and the "
                  "tests that need it will fail")
  return()
endif()
message(STATUS "deal.II ${DEAL_II_PACKAGE_VERSION}: building floe-fem-dealii")

# The only translation unit that sees deal.II's headers (they bring parallel HDF5's include
# path; floe's output uses the serial HDF5, so the two never meet in one file).
add_library(floe_fem_dealii_solver STATIC dealii_solver.cpp)
target_include_directories(floe_fem_dealii_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(floe_fem_dealii_solver SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
# deal.II's inline templates call into TBB and Trilinos, so the executable links its whole list,
# with --as-needed: only the libraries it calls directly are recorded, and floe's serial HDF5
# (floe_interfaces, earlier on the line) is the one its own H5 calls bind to.
target_link_libraries(floe_fem_dealii_solver PUBLIC floe_fem_core PRIVATE ${DEAL_II_LIBRARIES_RELEASE} fmt::fmt)

add_library(floe_fem_dealii_core STATIC dealii_fem.cpp)
target_include_directories(floe_fem_dealii_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(floe_fem_dealii_core PUBLIC floe_fem_dealii_solver floe_fem_core PRIVATE fmt::fmt)

add_executable(floe-fem-dealii main.cpp)
target_link_libraries(floe-fem-dealii PRIVATE floe_fem_dealii_core)
target_link_options(floe-fem-dealii PRIVATE -Wl,--as-needed)
