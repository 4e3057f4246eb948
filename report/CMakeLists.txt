# report/: pictures and reports: SVG renderings of maps and relocations, plots, the HTML
# evaluation report (pugixml DOMs, so every file is well-formed).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(echoloc_report STATIC ${sources})
target_include_directories(echoloc_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(echoloc_report PUBLIC echoloc_evaluation pugixml::pugixml)
echoloc_warnings(echoloc_report)
