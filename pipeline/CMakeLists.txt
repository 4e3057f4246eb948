# pipeline/: multi-vantage relocation, the library that joins relocation/ and local_mapping/:
# segments of a trajectory now, whole drives next; its answers as JSON (the Result format).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(echoloc_pipeline STATIC ${sources})
target_include_directories(echoloc_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(echoloc_pipeline PUBLIC echoloc_relocation echoloc_local_mapping nlohmann_json::nlohmann_json)
echoloc_warnings(echoloc_pipeline)
