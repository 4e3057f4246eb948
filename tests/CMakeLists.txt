# Tests mirror the source tree: tests/<folder>/*_test.cc become one gtest executable per folder.
find_package(GTest REQUIRED)
include(GoogleTest)
find_package(PNG REQUIRED)  # the HTML report test decodes a Chromium screenshot

set(ECHOLOC_TEST_DATA ${PROJECT_SOURCE_DIR}/tests/data)

file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cc)
foreach(folder geometry maps data relocation local_mapping pipeline)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  if(NOT test_sources)
    continue()
  endif()
  add_executable(${folder}_tests ${test_sources} ${support_sources})
  target_include_directories(${folder}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${folder}_tests PRIVATE echoloc_pipeline GTest::gtest_main GTest::gmock
                        nlohmann_json::nlohmann_json Ceres::ceres PNG::PNG)
  target_compile_definitions(${folder}_tests PRIVATE
    ECHOLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ECHOLOC_BINARY="$<TARGET_FILE:echoloc>")
  echoloc_warnings(${folder}_tests)
  add_dependencies(${folder}_tests echoloc)
  gtest_discover_tests(${folder}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder})
endforeach()

if(ECHOLOC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
