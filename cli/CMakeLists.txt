# cli/: the echoloc command line; the only code that knows argv, files and streams. Each
# command parses its options, runs a library call and writes the answer.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER sources EXCLUDE REGEX ".*/main\\.cc$")
add_library(echoloc_cli STATIC ${sources})
target_include_directories(echoloc_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(echoloc_cli PUBLIC echoloc_report Boost::program_options)
echoloc_warnings(echoloc_cli)
if(TARGET MPI::MPI_CXX)  # cli/distribute.cc spreads segments over an MPI job
  target_link_libraries(echoloc_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(echoloc_cli PRIVATE ECHOLOC_HAVE_MPI)
endif()

add_executable(echoloc main.cc)
target_link_libraries(echoloc PRIVATE echoloc_cli)
echoloc_warnings(echoloc)
