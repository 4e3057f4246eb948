# pipeline/: the echoloc command line; the only place that knows argv, files and stdout.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER sources EXCLUDE REGEX ".*/main\\.cc$")
add_library(echoloc_pipeline STATIC ${sources})
target_include_directories(echoloc_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(echoloc_pipeline PUBLIC echoloc_relocation echoloc_local_mapping
                      Boost::program_options pugixml::pugixml PRIVATE nlohmann_json::nlohmann_json)
echoloc_warnings(echoloc_pipeline)

add_executable(echoloc main.cc)
target_link_libraries(echoloc PRIVATE echoloc_pipeline)
echoloc_warnings(echoloc)
