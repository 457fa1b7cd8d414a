cmake_minimum_required(VERSION 3.20)
project(floe VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FLOE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLOE_NATIVE "Optimise for this machine's CPU (-march=native)" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_compile_options(-Wall -Wextra)
# Floating-point contraction, the one policy (issue 14): no fused multiply-add anywhere
# (-ffp-contract=off: results do not depend on how the compiler inlined code; that alone broke the
# oscillators' bitwise equality), except in the targets of FLOE_FMA_TARGETS, set after the
# modules below: the PD kernel library, whose bond loop only vectorises with FMA contraction and
# errno-free sqrt. Its results stay bitwise independent of the thread count (every particle is
# summed by the same code in the same order); they depend on the compiler, as every float code does.
# The bond loop (pd_kernel.cpp) also gets -fno-trapping-math (modules/pd/CMakeLists.txt).
add_compile_options(-ffp-contract=off)
set(FLOE_FMA_TARGETS floe_pd_core)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
  if(FLOE_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()
if(FLOE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets in tests/fuzz (clang++ only; not built by default).
option(FLOE_FUZZ "Build the libFuzzer targets (tests/fuzz), instrumenting everything; needs clang++" OFF)
if(FLOE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FLOE_FUZZ=ON needs clang++: cmake -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(ZMQ REQUIRED IMPORTED_TARGET libzmq)
find_package(cppzmq REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(nanoflann REQUIRED)  # libnanoflann-dev: the k-d tree of the nearest mapping
find_package(fmt REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)

enable_testing()

add_subdirectory(interfaces)
add_subdirectory(orchestrator)

# Shared physics libraries (used by more than one module; never a module themselves).
file(GLOB FLOE_LIBS LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/libs/*)
foreach(dir ${FLOE_LIBS})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# One folder per module process.
file(GLOB FLOE_MODULES LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/modules/*)
foreach(dir ${FLOE_MODULES})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

foreach(target IN LISTS FLOE_FMA_TARGETS)
  target_compile_options(${target} PRIVATE -ffp-contract=fast -fno-math-errno)
endforeach()

add_subdirectory(bench)
add_subdirectory(tests)
