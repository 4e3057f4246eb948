# Tests mirror the source tree: tests/<folder>/*_test.cc become one gtest executable per folder.
find_package(GTest REQUIRED)
include(GoogleTest)
find_package(PNG REQUIRED)  # the HTML report test decodes a Chromium screenshot

set(ECHOLOC_TEST_DATA ${PROJECT_SOURCE_DIR}/tests/data)

# Test scenes, simulated laser, bad inputs, subprocesses: compiled once for every suite.
file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cc)
add_library(echoloc_test_support STATIC ${support_sources})
target_include_directories(echoloc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(echoloc_test_support PUBLIC echoloc_cli GTest::gtest nlohmann_json::nlohmann_json)
target_compile_definitions(echoloc_test_support PUBLIC ECHOLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
echoloc_warnings(echoloc_test_support)

foreach(folder geometry maps data relocation local_mapping pipeline baselines/mcl evaluation report cli)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  if(NOT test_sources)
    continue()
  endif()
  string(REPLACE "/" "_" suite ${folder})
  add_executable(${suite}_tests ${test_sources})
  target_link_libraries(${suite}_tests PRIVATE echoloc_test_support GTest::gtest_main GTest::gmock
                        Ceres::ceres PNG::PNG)
  target_compile_definitions(${suite}_tests PRIVATE ECHOLOC_BINARY="$<TARGET_FILE:echoloc>"
                             ECHOLOC_MPIEXEC="${ECHOLOC_MPIEXEC}")  # "" without MPI
  echoloc_warnings(${suite}_tests)
  add_dependencies(${suite}_tests echoloc)
  # NO_PRETTY_VALUES: a parameter's name (its INSTANTIATE_TEST_SUITE_P generator) ends the ctest name;
  # CMake's pretty values would append the printed value ("56-byte object <...>") to it.
  gtest_discover_tests(${suite}_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES LABELS ${suite})
endforeach()

add_subdirectory(install)  # the installed CMake package, used by a tiny consumer

if(ECHOLOC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
