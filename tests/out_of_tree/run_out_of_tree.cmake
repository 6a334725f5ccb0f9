# cmake -DVSNET_BUILD_DIR=... -DPROJECT_SOURCE=... -DWORK_DIR=... -P run_out_of_tree.cmake
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "out-of-tree test: ${step} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${step}: ok\n${out}")
endfunction()

run("install vsnet" ${CMAKE_COMMAND} --install ${VSNET_BUILD_DIR} --prefix ${prefix})
run("configure" ${CMAKE_COMMAND} -S ${PROJECT_SOURCE} -B ${WORK_DIR}/build
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
run("build" ${CMAKE_COMMAND} --build ${WORK_DIR}/build -j2)
# the checker gets only the project's plugin folder; the installed baseline
# plugins must come from the installed engine's own default path
run("check" ${WORK_DIR}/build/check_plugin ${WORK_DIR}/build/plugins ${prefix} ${WORK_DIR}/build/legacy)
if(RUN_SCENARIO)
  run("run scenario" ${prefix}/bin/vsnet run ${SCENARIO}
      --plugin-path ${WORK_DIR}/build/plugins --out ${WORK_DIR}/run --no-trace)
  file(READ ${WORK_DIR}/run/result.json result)
  if(NOT result MATCHES "\"name\": \"goal_seek\"")
    message(FATAL_ERROR "out-of-tree test: result.json does not name goal_seek:\n${result}")
  endif()
endif()
