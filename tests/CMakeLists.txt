# Catch2 v2 (Debian's catch2 package: header-only, /usr/include/catch2/catch.hpp).
find_path(CATCH2_INCLUDE_DIR catch2/catch.hpp REQUIRED)
add_library(floe_catch_main STATIC ${CMAKE_CURRENT_SOURCE_DIR}/catch_main.cpp)
target_include_directories(floe_catch_main PUBLIC ${CATCH2_INCLUDE_DIR})

# floe_test_support: what the tests that run `floe` share (tests/support/helpers.hpp): running a
# command, temporary directories, reading summary.json numbers and HDF5 datasets.
add_library(floe_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/helpers.cpp)
target_include_directories(floe_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support ${HDF5_INCLUDE_DIRS})
target_link_libraries(floe_test_support PUBLIC floe_interfaces ${HDF5_C_LIBRARIES} nlohmann_json::nlohmann_json)
target_compile_definitions(floe_test_support PRIVATE
  FLOE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" FLOE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Every module executable (modules/*/: the executables named floe-*), for the tests that run them all.
set(FLOE_MODULE_EXECUTABLES)
foreach(dir ${FLOE_MODULES})
  if(EXISTS ${dir}/CMakeLists.txt)
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(t ${targets})
      get_target_property(type ${t} TYPE)
      if(type STREQUAL "EXECUTABLE" AND t MATCHES "^floe-")
        list(APPEND FLOE_MODULE_EXECUTABLES ${t})
      endif()
    endforeach()
  endif()
endforeach()

# floe_add_test(NAME SOURCES ... [LIBS ...] [LABELS ...] [SCENE] [RUNS exe ... | RUNS ALL_MODULES]
#               [TIMEOUT seconds]): one Catch2 executable, registered with CTest.
#  - Tests find executables in ${FLOE_BIN_DIR} and scenes in ${FLOE_SOURCE_DIR}.
#  - Label: `scene` for a test that runs `floe` (SCENE, or any RUNS), `unit` otherwise
#    (ctest -L unit / -L scene), plus the LABELS given.
#  - RUNS: the executables the test starts; they are built before the test (add_dependencies),
#    and the test fails when one is missing. ALL_MODULES: floe and every module executable.
#  - TIMEOUT: sized for a 2-core machine running ctest -j2 (default 120 s for unit tests,
#    300 s for scene tests). Each test, and the modules it starts, runs one OpenMP thread
#    (OMP_NUM_THREADS=1) unless it sets its own: two tests at once fill two cores, and PD's
#    results do not depend on the thread count (docs/pd.md).
function(floe_add_test name)
  cmake_parse_arguments(T "SCENE" "TIMEOUT" "SOURCES;LIBS;LABELS;RUNS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE floe_catch_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    FLOE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" FLOE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  if(T_RUNS)
    list(TRANSFORM T_RUNS REPLACE "^ALL_MODULES$" "floe;${FLOE_MODULE_EXECUTABLES}")
    add_dependencies(${name} ${T_RUNS})
    set(T_SCENE ON)
  endif()
  if(T_SCENE)
    set(kind scene)
    set(timeout 300)
  else()
    set(kind unit)
    set(timeout 120)
  endif()
  if(T_TIMEOUT)
    set(timeout ${T_TIMEOUT})
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${kind};${T_LABELS}" TIMEOUT ${timeout}
                       ENVIRONMENT "OMP_NUM_THREADS=1")
endfunction()

# Per-module unit tests live in tests/unit/<module>/ with their own CMakeLists.txt.
file(GLOB FLOE_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/* ${CMAKE_CURRENT_SOURCE_DIR}/scene/*)
foreach(dir ${FLOE_TEST_DIRS})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The scene-regression test and its sidecars (tests/scenes/README.md).
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/scenes)

# libFuzzer targets: opt-in (-DFLOE_FUZZ=ON, clang++), see docs/robustness.md.
if(FLOE_FUZZ)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
endif()
