# local_mapping/: local feature maps fused from trajectory segments (multi-vantage relocation).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(echoloc_local_mapping STATIC ${sources})
target_include_directories(echoloc_local_mapping PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(echoloc_local_mapping PUBLIC echoloc_data)
echoloc_warnings(echoloc_local_mapping)
