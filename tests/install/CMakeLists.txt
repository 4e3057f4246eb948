# The installed package works for another project: install this build into a staging prefix,
# configure, build and run tests/install/consumer/ against it (tests/install/check.cmake).
# Labelled `install` (ctest -LE install skips it).
add_test(NAME InstalledPackage.AConsumerFindsBuildsAndRuns
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSTAGING=${CMAKE_CURRENT_BINARY_DIR}/staging
                 -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DCONSUMER_BUILD=${CMAKE_CURRENT_BINARY_DIR}/consumer-build
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DCXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 -DCXX_FLAGS=${CMAKE_CXX_FLAGS}
                 -DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -DDATA=${PROJECT_SOURCE_DIR}/tests/data
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check.cmake)
set_tests_properties(InstalledPackage.AConsumerFindsBuildsAndRuns PROPERTIES LABELS install TIMEOUT 300
                     RESOURCE_LOCK echoloc_install)
