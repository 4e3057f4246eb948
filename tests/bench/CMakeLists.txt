# Benchmarks (Google Benchmark): speed and memory targets live here, never in timed unit tests.
# scripts/bench.sh builds and runs them and writes the tables and docs/scaling.svg.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(bench_sources)
  add_executable(echoloc_bench ${bench_sources} ${PROJECT_SOURCE_DIR}/tests/support/scenes.cc
                 ${PROJECT_SOURCE_DIR}/tests/support/adversarial.cc)
  target_include_directories(echoloc_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(echoloc_bench PRIVATE echoloc_evaluation benchmark::benchmark)
  target_compile_definitions(echoloc_bench PRIVATE ECHOLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  echoloc_warnings(echoloc_bench)
endif()
