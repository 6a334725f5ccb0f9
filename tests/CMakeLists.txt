find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per tests/unit/test_*.cpp, discovered by CTest.
file(GLOB unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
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
foreach(edt_kernel scalar avx2)
  gtest_discover_tests(test_edt TEST_SUFFIX .${edt_kernel} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT VSNET_EDT_KERNEL=${edt_kernel})
endforeach()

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


# Test-only plugins (refused ones in their own folder) and the out-of-tree plugin test.
add_subdirectory(plugins)
add_subdirectory(out_of_tree)

# The plotting scripts on a real run (Debian's python3 with matplotlib, numpy, yaml).
add_test(NAME plot_scripts
  COMMAND bash -c "set -e; out=${CMAKE_BINARY_DIR}/test_plot; rm -rf $out; \
    ${CMAKE_BINARY_DIR}/vsnet run ${CMAKE_SOURCE_DIR}/assets/scenarios/default.yaml --out $out/run >/dev/null; \
    ${CMAKE_SOURCE_DIR}/scripts/plot_run $out/run; test -s $out/run/plots/path3d.png; test -s $out/run/plots/joints.png; \
    ${CMAKE_BINARY_DIR}/vsnet compare ${CMAKE_SOURCE_DIR}/tests/scenarios_cli/batch.yaml --variants base,fast --out $out/cmp >/dev/null; \
    ${CMAKE_SOURCE_DIR}/scripts/plot_compare $out/cmp; test -s $out/cmp/compare.png")
