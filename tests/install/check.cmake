# cmake -P: install BUILD_DIR into STAGING, then configure, build and run the consumer against
# it alone (CMAKE_PREFIX_PATH=STAGING; the source tree is not on any path it is given).
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${STAGING} ${CONSUMER_BUILD})
run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${STAGING})
if(NOT EXISTS ${STAGING}/include/echoloc/relocation/relocate.h)
  message(FATAL_ERROR "headers not installed under include/echoloc/")
endif()
run("configure" ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE} -B ${CONSUMER_BUILD} -DCMAKE_PREFIX_PATH=${STAGING}
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_COMPILER_LAUNCHER} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}")
run("build" ${CMAKE_COMMAND} --build ${CONSUMER_BUILD})
run("run" ${CONSUMER_BUILD}/consumer ${DATA}/good-map.json ${DATA}/good-log.json)
if(NOT output MATCHES "^[0-9]+ solutions")
  message(FATAL_ERROR "unexpected consumer output: ${output}")
endif()
message(STATUS "consumer: ${output}")
