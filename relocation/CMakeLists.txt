# relocation/: Algorithm 1 over observations, refinement, clustering, map-vs-map alignment
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(echoloc_relocation STATIC ${sources})
target_include_directories(echoloc_relocation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(echoloc_relocation PUBLIC echoloc_data PRIVATE Ceres::ceres)
echoloc_warnings(echoloc_relocation)
