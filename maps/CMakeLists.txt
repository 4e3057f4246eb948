# maps/: feature maps, echoloc-map/1 I/O
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(echoloc_maps STATIC ${sources})
target_include_directories(echoloc_maps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(echoloc_maps PUBLIC echoloc_geometry PRIVATE nlohmann_json::nlohmann_json yaml-cpp PNG::PNG)
echoloc_warnings(echoloc_maps)
