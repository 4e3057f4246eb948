# baselines/mcl/: Monte Carlo localization, the baseline the search is compared with (Thrun,
# Burgard and Fox, Probabilistic Robotics). Its answers are RelocationResults, so one yardstick
# (evaluation/) scores both.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(echoloc_mcl STATIC ${sources})
target_include_directories(echoloc_mcl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(echoloc_mcl PUBLIC echoloc_relocation)
echoloc_warnings(echoloc_mcl)
