find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per tests/unit/test_*.cpp, discovered by CTest.
file(GLOB unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
foreach(test_source ${unit_tests})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE vsnet_engine GTest::gtest_main)
  target_compile_definitions(${test_name} PRIVATE
    VSNET_SOURCE_DIR="${CMAKE_SOURCE_DIR}" VSNET_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${test_name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endforeach()

# Benchmarks: built, never run by ctest (performance is measured, not asserted).
find_package(benchmark REQUIRED)
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_*.cpp)
foreach(bench_source ${benches})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(${bench_name} ${bench_source})
  target_link_libraries(${bench_name} PRIVATE vsnet_engine benchmark::benchmark_main)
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

# Test-only plugins (refused ones in their own folder) and the out-of-tree plugin test.
add_subdirectory(plugins)
add_subdirectory(out_of_tree)
