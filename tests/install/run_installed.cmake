# cmake -DVSNET_BUILD_DIR=... -DVSNET_SOURCE_DIR=... -DWORK_DIR=... -P run_installed.cmake
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/elsewhere)

function(run step)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK_DIR}/elsewhere
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "installed vsnet: ${step} failed (${rc}):\n${out}\n${err}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

function(expect_in text wanted what)
  string(FIND "${text}" "${wanted}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "installed vsnet: ${what}: expected \"${wanted}\" in:\n${text}")
  endif()
endfunction()

# result.json without its timing block (the only part allowed to differ)
function(comparable_result file out_var)
  file(READ ${file} json)
  string(JSON json REMOVE "${json}" timing)
  set(${out_var} "${json}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
run("install" ${CMAKE_COMMAND} --install ${VSNET_BUILD_DIR} --prefix ${prefix})

# the installed copy names its own prefix for assets and plugins
run("--version" ${prefix}/bin/vsnet --version)
expect_in("${output}" "assets: ${prefix}/share/vsnet/assets\n" "--version")
expect_in("${output}" "plugins: ${prefix}/lib/vsnet/plugins\n" "--version")

# moved elsewhere, it still finds them beside itself, nothing from the build
set(moved ${WORK_DIR}/moved)
file(RENAME ${prefix} ${moved})
run("--version (moved)" ${moved}/bin/vsnet --version)
expect_in("${output}" "assets: ${moved}/share/vsnet/assets\n" "--version after moving the prefix")
expect_in("${output}" "plugins: ${moved}/lib/vsnet/plugins\n" "--version after moving the prefix")

# the bundled default scenario, from another folder: the build tree's result
run("run the installed default scenario"
    ${moved}/bin/vsnet run ${moved}/share/vsnet/assets/scenarios/default.yaml --out installed_run)
run("run the build tree's default scenario"
    ${VSNET_BUILD_DIR}/vsnet run ${VSNET_SOURCE_DIR}/assets/scenarios/default.yaml --out build_run)
comparable_result(${WORK_DIR}/elsewhere/installed_run/result.json installed)
comparable_result(${WORK_DIR}/elsewhere/build_run/result.json built)
if(NOT installed STREQUAL built)
  message(FATAL_ERROR "installed vsnet: result.json differs from the build tree's:\n${installed}\n---\n${built}")
endif()
# and its effective scenario names the bundled robot, not a path
file(READ ${WORK_DIR}/elsewhere/installed_run/effective_scenario.yaml effective)
expect_in("${effective}" "urdf: \"bundled:robots/panda.urdf\"" "effective_scenario.yaml")
message(STATUS "installed vsnet: ok")
