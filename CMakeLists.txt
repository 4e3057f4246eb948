cmake_minimum_required(VERSION 3.20)
project(echoloc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # A default, not a forced type: relocation is search-heavy and unusable at -O0.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(ECHOLOC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ECHOLOC_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
# libFuzzer targets in tests/fuzz (scripts/fuzz.sh). Needs clang; instruments every library
# with coverage, AddressSanitizer and UndefinedBehaviorSanitizer.
option(ECHOLOC_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(Ceres REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(pugixml REQUIRED)  # SVG and HTML as a DOM (pipeline/render, pipeline/report)
find_package(yaml-cpp REQUIRED)  # map_server grid YAML (maps/grid); imported target yaml-cpp
find_package(PNG REQUIRED)  # map_server grid images (maps/grid)
# Optional: batch and evaluate spread their segments over an MPI job (cli/distribute.h,
# docs/mpi.md). Without it everything builds and runs in one process as before.
option(ECHOLOC_WITH_MPI "Use MPI (Open MPI) when it is found" ON)
set(ECHOLOC_MPIEXEC "")
if(ECHOLOC_WITH_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(ECHOLOC_MPIEXEC "${MPIEXEC_EXECUTABLE}")  # for the tests (tests/cli/mpi_test.cc)
  endif()
endif()

# Warnings on our own targets only (never on the imported ones).
function(echoloc_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()

if(ECHOLOC_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ECHOLOC_BUILD_FUZZERS needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# One static library per folder; dependencies point down only (README, Layout):
# cli -> report -> evaluation -> pipeline, baselines/mcl -> relocation, local_mapping -> data
#     -> maps -> geometry
add_subdirectory(geometry)
add_subdirectory(maps)
add_subdirectory(data)
add_subdirectory(relocation)
add_subdirectory(local_mapping)
add_subdirectory(pipeline)
add_subdirectory(baselines/mcl)
add_subdirectory(evaluation)
add_subdirectory(report)
add_subdirectory(cli)
include(cmake/EcholocInstall.cmake)  # cmake --install: the echoloc CMake package

if(ECHOLOC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ECHOLOC_BUILD_TESTS OR ECHOLOC_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)  # libFuzzer targets, or replays of their corpus as tests
endif()
