# evaluation/: relocation scored against a log's truth, segment by segment; the search and the
# MCL baseline by one yardstick, side by side.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(echoloc_evaluation STATIC ${sources})
target_include_directories(echoloc_evaluation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(echoloc_evaluation PUBLIC echoloc_pipeline echoloc_mcl nlohmann_json::nlohmann_json)
echoloc_warnings(echoloc_evaluation)
