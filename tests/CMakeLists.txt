find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per tests/unit/test_*.cpp, discovered by CTest.
file(GLOB unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
if(NOT VSNET_BUILD_GUI)
  list(FILTER unit_tests EXCLUDE REGEX "/test_gui[^/]*\\.cpp$")
endif()
foreach(test_source ${unit_tests})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE vsnet_engine_static GTest::gtest_main)
  target_compile_definitions(${test_name} PRIVATE
    VSNET_SOURCE_DIR="${CMAKE_SOURCE_DIR}" VSNET_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${test_name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endforeach()
# The EDT once more with each narrower kernel (what CPUs without AVX-512 run);
# on a CPU without AVX2 the avx2 run takes the scalar scan.
foreach(edt_test test_edt test_edt_incremental)
  foreach(edt_kernel scalar avx2)
    gtest_discover_tests(${edt_test} TEST_SUFFIX .${edt_kernel} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
      DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT VSNET_EDT_KERNEL=${edt_kernel})
  endforeach()
endforeach()

# test_input_bounds sets console_bridge's log level (urdfdom's logger) itself.
target_link_libraries(test_input_bounds PRIVATE urdfdom::urdfdom_model)

if(VSNET_BUILD_BENCHMARKS)
  # Benchmarks: built, never run by ctest (performance is measured, not asserted).
  find_package(benchmark REQUIRED)
  file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_*.cpp)
  foreach(bench_source ${benches})
    get_filename_component(bench_name ${bench_source} NAME_WE)
    add_executable(${bench_name} ${bench_source})
    target_link_libraries(${bench_name} PRIVATE vsnet_engine_static benchmark::benchmark_main)
    target_compile_definitions(${bench_name} PRIVATE VSNET_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    set_target_properties(${bench_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  endforeach()

  # MuJoCo beside vsnet's tick (tests/bench/peer_mujoco.cpp), when Debian's
  # libmujoco-dev is installed; built, never run by ctest. Its CMake package
  # names a missing qhull include directory, so header and library are found
  # directly.
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(MUJOCO_LIBRARY mujoco)
  if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
    add_executable(peer_mujoco bench/peer_mujoco.cpp)
    target_include_directories(peer_mujoco PRIVATE ${MUJOCO_INCLUDE_DIR})
    target_link_libraries(peer_mujoco PRIVATE vsnet_engine_static ${MUJOCO_LIBRARY})
    target_compile_definitions(peer_mujoco PRIVATE
      VSNET_SOURCE_DIR="${CMAKE_SOURCE_DIR}" VSNET_BINARY_DIR="${CMAKE_BINARY_DIR}")
    set_target_properties(peer_mujoco PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  endif()
endif()

# ALGLIB (minqp) is the QP solver's test oracle, linked only into its test and bench.
foreach(qp_target test_qp bench_qp)
  if(TARGET ${qp_target})
    target_link_libraries(${qp_target} PRIVATE alglib)
    target_include_directories(${qp_target} PRIVATE /usr/include/libalglib)
  endif()
endforeach()

# DynamicEDT3D beside our EDT in bench_edt (scripts/bench_edt.py), when installed.
find_package(dynamicEDT3D QUIET)
if(dynamicEDT3D_FOUND AND TARGET bench_edt)
  target_link_libraries(bench_edt PRIVATE ${DYNAMICEDT3D_LIBRARIES} ${OCTOMAP_LIBRARIES})
  target_include_directories(bench_edt PRIVATE ${DYNAMICEDT3D_INCLUDE_DIRS})
  target_compile_definitions(bench_edt PRIVATE VSNET_HAVE_DYNAMICEDT3D=1)
endif()


# Test-only plugins (refused ones in their own folder), the out-of-tree plugin test and
# the installed vsnet.
add_subdirectory(plugins)
add_subdirectory(out_of_tree)
add_subdirectory(install)

# The plotting scripts on a real run (Debian's python3 with matplotlib, numpy, yaml).
add_test(NAME plot_scripts
  COMMAND bash -c "set -e; out=${CMAKE_BINARY_DIR}/test_plot; rm -rf $out; \
    ${CMAKE_BINARY_DIR}/vsnet run ${CMAKE_SOURCE_DIR}/assets/scenarios/default.yaml --out $out/run >/dev/null; \
    ${CMAKE_SOURCE_DIR}/scripts/plot_run $out/run; test -s $out/run/plots/path3d.png; test -s $out/run/plots/path_views.png; test -s $out/run/plots/joints.png; \
    ${CMAKE_BINARY_DIR}/vsnet compare ${CMAKE_SOURCE_DIR}/tests/scenarios_cli/batch.yaml --variants base,fast,crash \
      --plugin-path ${CMAKE_BINARY_DIR}/test_plugins/faulty --out $out/cmp >/dev/null || test $? -eq 1; \
    ${CMAKE_SOURCE_DIR}/scripts/plot_compare $out/cmp; test -s $out/cmp/compare.png")

# Every snippet of README.md, run as written (tests/readme/run_snippets.py).
add_test(NAME readme_snippets
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme/run_snippets.py
    --source ${CMAKE_SOURCE_DIR} --build ${CMAKE_BINARY_DIR})
# Its ./scripts/run snippets build the tree: one test at a time builds or
# installs it (RESOURCE_LOCK vsnet_build_tree, tests/ctest_locks.py).
set_tests_properties(readme_snippets PROPERTIES TIMEOUT 600 RESOURCE_LOCK vsnet_build_tree)

# The README's Slurm and GNU parallel recipes, run as written on a one-node
# cluster on localhost (skipped, exit 77, where slurm-wlm/munge/parallel
# cannot be installed). It runs the thesis sweep three times: keep it alone.
add_test(NAME batch_recipes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/batch/run_recipes.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(batch_recipes PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

# ./scripts/run with nothing to rebuild: quiet (no make chatter) and straight to the command.
add_test(NAME scripts_run_quiet
  COMMAND bash -c "set -eo pipefail; export VSNET_BUILD=${CMAKE_BINARY_DIR}; \
    ${CMAKE_SOURCE_DIR}/scripts/run --version >/dev/null 2>&1; \
    err=$(${CMAKE_SOURCE_DIR}/scripts/run --version 2>&1 >/dev/null); \
    if [ -n \"$err\" ]; then echo \"scripts/run printed on a no-op build:\"; echo \"$err\"; exit 1; fi; \
    ${CMAKE_SOURCE_DIR}/scripts/run --version | grep -q '^vsnet '")
# Builds the tree (a no-op only while nothing else builds or installs it).
set_tests_properties(scripts_run_quiet PROPERTIES RESOURCE_LOCK vsnet_build_tree)

# Every test that builds or installs the tree holds the lock above.
add_test(NAME ctest_locks
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ctest_locks.py ${CMAKE_CTEST_COMMAND} ${CMAKE_BINARY_DIR})

# scripts/random_whole_arm (issue 15's random shelf / box / cage / table /
# under-table / trap problems) cannot rot: six scenes (one of each kind) pass
# vsnet validate, scene i does not depend on --n, and the script's
# independent capsule checker agrees with vsnet check on the start configurations.
add_test(NAME random_whole_arm_scenes
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/random_whole_arm_check.py
    ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(random_whole_arm_scenes PROPERTIES TIMEOUT 300)
