# `cmake --install` of the library as a CMake package: another project's
#   find_package(echoloc REQUIRED)
#   target_link_libraries(app PRIVATE echoloc::echoloc)
# gets every library folder (geometry .. report; not cli/, which is the command line) as static
# libraries, their headers under include/echoloc/<folder>/ (included as "relocation/relocate.h",
# as inside this tree), and their dependencies found by echolocConfig.cmake. The `echoloc`
# executable goes to bin/.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ECHOLOC_LIBRARY_FOLDERS geometry maps data relocation local_mapping pipeline baselines/mcl evaluation report)
set(ECHOLOC_LIBRARY_TARGETS echoloc_geometry echoloc_maps echoloc_data echoloc_relocation echoloc_local_mapping
                            echoloc_pipeline echoloc_mcl echoloc_evaluation echoloc_report)
set(ECHOLOC_INCLUDE_DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/echoloc)

# The folders' CMakeLists give their targets the source tree as include directory; an installed
# target has the installed headers instead.
foreach(target ${ECHOLOC_LIBRARY_TARGETS})
  get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  list(TRANSFORM dirs REPLACE "^${PROJECT_SOURCE_DIR}$"
       "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>;$<INSTALL_INTERFACE:${ECHOLOC_INCLUDE_DESTINATION}>")
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${dirs}")
endforeach()

# echoloc::echoloc: every library at once.
add_library(echoloc_library INTERFACE)
set_target_properties(echoloc_library PROPERTIES EXPORT_NAME echoloc)
target_link_libraries(echoloc_library INTERFACE ${ECHOLOC_LIBRARY_TARGETS})
add_library(echoloc::echoloc ALIAS echoloc_library)

install(TARGETS ${ECHOLOC_LIBRARY_TARGETS} echoloc_library EXPORT echolocTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${ECHOLOC_INCLUDE_DESTINATION})
install(TARGETS echoloc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(folder ${ECHOLOC_LIBRARY_FOLDERS})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${ECHOLOC_INCLUDE_DESTINATION}/${folder}
          FILES_MATCHING PATTERN "*.h")
endforeach()

set(ECHOLOC_CMAKE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/echoloc)
install(EXPORT echolocTargets NAMESPACE echoloc:: DESTINATION ${ECHOLOC_CMAKE_DESTINATION})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/echolocConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/echolocConfig.cmake
                              INSTALL_DESTINATION ${ECHOLOC_CMAKE_DESTINATION})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/echolocConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/echolocConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/echolocConfigVersion.cmake
        DESTINATION ${ECHOLOC_CMAKE_DESTINATION})
