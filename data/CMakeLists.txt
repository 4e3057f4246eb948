# data/: sonar logs, echoloc-log/1 I/O, observations, sensor rings, the simulator
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(echoloc_data STATIC ${sources})
target_include_directories(echoloc_data PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(echoloc_data PUBLIC echoloc_maps PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)
echoloc_warnings(echoloc_data)
