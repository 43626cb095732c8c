# Builds and runs a consumer project against sloop: MODE=package installs
# sloop into WORK/prefix first and points find_package there; MODE=subdirectory
# adds the source tree directly.
file(REMOVE_RECURSE ${WORK})
if(MODE STREQUAL "package")
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/sloop-build -G ${GENERATOR}
                          -DSLOOP_BUILD_TESTS=OFF -DSLOOP_BUILD_EXAMPLES=OFF -DSLOOP_BUILD_BENCHMARKS=OFF
                          -DSLOOP_INSTALL=ON -DCMAKE_INSTALL_PREFIX=${WORK}/prefix
                  RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "configuring sloop failed")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --install ${WORK}/sloop-build RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "installing sloop failed")
  endif()
  set(extra -DCMAKE_PREFIX_PATH=${WORK}/prefix)
  set(project_dir ${SOURCE}/tests/consumer/package)
else()
  set(extra -DSLOOP_SOURCE=${SOURCE})
  set(project_dir ${SOURCE}/tests/consumer/subdirectory)
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${project_dir} -B ${WORK}/build -G ${GENERATOR}
                        -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release ${extra}
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/build RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer failed")
endif()
execute_process(COMMAND ${WORK}/build/contract OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the consumer program failed")
endif()
message("consumer output: ${out}")
