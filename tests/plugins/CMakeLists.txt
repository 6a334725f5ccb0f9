# Test-only plugins. The broken ones live in their own folder, never in the
# build's plugin folder, so that `vsnet plugins` and the conformance test see
# only real plugins.
set(VSNET_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins/refused)
file(MAKE_DIRECTORY ${VSNET_TEST_PLUGIN_DIR})

# built against another API version, other headers (info size), or exporting nothing
vsnet_add_plugin(wrong_api KIND planner SOURCES wrong_api.cpp
  OUTPUT_DIRECTORY ${VSNET_TEST_PLUGIN_DIR} NO_INSTALL)
vsnet_add_plugin(wrong_size KIND planner SOURCES wrong_size.cpp
  OUTPUT_DIRECTORY ${VSNET_TEST_PLUGIN_DIR} NO_INSTALL)
vsnet_add_plugin(no_entry KIND planner SOURCES no_entry.cpp
  OUTPUT_DIRECTORY ${VSNET_TEST_PLUGIN_DIR} NO_INSTALL)
# what a build against plugin API 4 exports (the out-of-tree test builds the same file)
add_library(vsnet_guidance_legacy_api4 MODULE ${CMAKE_CURRENT_SOURCE_DIR}/../out_of_tree/project/legacy_api4.cpp)
set_target_properties(vsnet_guidance_legacy_api4 PROPERTIES PREFIX "libvsnet_guidance_"
  OUTPUT_NAME legacy_api4 LIBRARY_OUTPUT_DIRECTORY ${VSNET_TEST_PLUGIN_DIR} CXX_VISIBILITY_PRESET hidden)
# a default that fails its own schema
vsnet_add_plugin(bad_default KIND controller SOURCES bad_default.cpp
  OUTPUT_DIRECTORY ${VSNET_TEST_PLUGIN_DIR} NO_INSTALL)
# two libraries declaring guidance "twin": the first by file name wins
vsnet_add_plugin(twin_a KIND guidance SOURCES twin.cpp
  OUTPUT_DIRECTORY ${VSNET_TEST_PLUGIN_DIR} NO_INSTALL)
target_compile_definitions(vsnet_guidance_twin_a PRIVATE TWIN_VERSION="a")
vsnet_add_plugin(twin_b KIND guidance SOURCES twin.cpp
  OUTPUT_DIRECTORY ${VSNET_TEST_PLUGIN_DIR} NO_INSTALL)
target_compile_definitions(vsnet_guidance_twin_b PRIVATE TWIN_VERSION="b")
# accepted, but its constructor throws
vsnet_add_plugin(throwing KIND controller SOURCES throwing.cpp
  OUTPUT_DIRECTORY ${VSNET_TEST_PLUGIN_DIR} NO_INSTALL)
# not a shared library at all
file(WRITE ${VSNET_TEST_PLUGIN_DIR}/libvsnet_planner_garbage.so "this is not an ELF file\n")

add_custom_target(vsnet_test_plugins)
add_dependencies(vsnet_test_plugins
  vsnet_planner_wrong_api vsnet_planner_wrong_size vsnet_planner_no_entry vsnet_guidance_legacy_api4
  vsnet_controller_bad_default vsnet_guidance_twin_a vsnet_guidance_twin_b
  vsnet_controller_throwing)

# the plugin tests load .so files: build them first
file(GLOB plugin_tests ${CMAKE_CURRENT_SOURCE_DIR}/../unit/test_plugin*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../unit/test_cli*.cpp)
foreach(test_source ${plugin_tests})
  get_filename_component(test_name ${test_source} NAME_WE)
  if(TARGET ${test_name})
    add_dependencies(${test_name} vsnet_plugins vsnet_test_plugins)
  endif()
endforeach()

# Plugins that load but misbehave when run (the runner must fail cleanly, exit 3).
set(VSNET_FAULTY_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins/faulty)
vsnet_add_plugin(nan_controller KIND controller SOURCES faulty.cpp
  OUTPUT_DIRECTORY ${VSNET_FAULTY_PLUGIN_DIR} NO_INSTALL)
target_compile_definitions(vsnet_controller_nan_controller PRIVATE FAULTY_NAN_CONTROLLER)
vsnet_add_plugin(throwing_planner KIND planner SOURCES faulty.cpp
  OUTPUT_DIRECTORY ${VSNET_FAULTY_PLUGIN_DIR} NO_INSTALL)
vsnet_add_plugin(crashing_controller KIND controller SOURCES faulty.cpp
  OUTPUT_DIRECTORY ${VSNET_FAULTY_PLUGIN_DIR} NO_INSTALL)
target_compile_definitions(vsnet_controller_crashing_controller PRIVATE FAULTY_CRASHING_CONTROLLER)
vsnet_add_plugin(hanging_controller KIND controller SOURCES faulty.cpp
  OUTPUT_DIRECTORY ${VSNET_FAULTY_PLUGIN_DIR} NO_INSTALL)
target_compile_definitions(vsnet_controller_hanging_controller PRIVATE FAULTY_HANGING_CONTROLLER)
# plans in joint space only (Path::joint_waypoints)
vsnet_add_plugin(joint_planner KIND planner SOURCES joint_planner.cpp
  OUTPUT_DIRECTORY ${VSNET_FAULTY_PLUGIN_DIR} NO_INSTALL)
add_dependencies(vsnet_test_plugins vsnet_planner_joint_planner)
add_dependencies(vsnet_test_plugins vsnet_controller_nan_controller vsnet_planner_throwing_planner
  vsnet_controller_crashing_controller vsnet_controller_hanging_controller)
# the CLI tests run the vsnet executable
file(GLOB cli_tests ${CMAKE_CURRENT_SOURCE_DIR}/../unit/test_cli*.cpp)
foreach(test_source ${cli_tests})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_dependencies(${test_name} vsnet)
endforeach()
