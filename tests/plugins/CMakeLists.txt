# Test-only plugins. The broken ones live in their own folder, never in the
# build's plugin folder, so that `vsnet plugins` and the conformance test see
# only real plugins.
# vsnet_add_test_plugin(NAME KIND SOURCE DIR [DEFINITION]): a plugin that is
# never installed, written to DIR; DEFINITION selects what a source shared by
# several of them builds.
function(vsnet_add_test_plugin name kind source dir)
  vsnet_add_plugin(${name} KIND ${kind} SOURCES ${source} OUTPUT_DIRECTORY ${dir} NO_INSTALL)
  if(ARGC GREATER 4)
    target_compile_definitions(vsnet_${kind}_${name} PRIVATE ${ARGV4})
  endif()
endfunction()

set(VSNET_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins/refused)
file(MAKE_DIRECTORY ${VSNET_TEST_PLUGIN_DIR})

# built against another API version, other headers (info size), or exporting nothing
vsnet_add_test_plugin(wrong_api planner mismatched_info.cpp ${VSNET_TEST_PLUGIN_DIR} MISMATCHED_API_VERSION)
vsnet_add_test_plugin(wrong_size planner mismatched_info.cpp ${VSNET_TEST_PLUGIN_DIR} MISMATCHED_INFO_SIZE)
vsnet_add_test_plugin(no_entry planner no_entry.cpp ${VSNET_TEST_PLUGIN_DIR})
# what a build against plugin API 4 exports (the out-of-tree test builds the same file)
add_library(vsnet_guidance_legacy_api4 MODULE ${CMAKE_CURRENT_SOURCE_DIR}/../out_of_tree/project/legacy_api4.cpp)
set_target_properties(vsnet_guidance_legacy_api4 PROPERTIES PREFIX "libvsnet_guidance_"
  OUTPUT_NAME legacy_api4 LIBRARY_OUTPUT_DIRECTORY ${VSNET_TEST_PLUGIN_DIR} CXX_VISIBILITY_PRESET hidden)
# a default that fails its own schema
vsnet_add_test_plugin(bad_default controller bad_default.cpp ${VSNET_TEST_PLUGIN_DIR})
# two libraries declaring guidance "twin": the first by file name wins
vsnet_add_test_plugin(twin_a guidance twin.cpp ${VSNET_TEST_PLUGIN_DIR} TWIN_VERSION="a")
vsnet_add_test_plugin(twin_b guidance twin.cpp ${VSNET_TEST_PLUGIN_DIR} TWIN_VERSION="b")
# accepted, but its constructor throws
vsnet_add_test_plugin(throwing controller throwing.cpp ${VSNET_TEST_PLUGIN_DIR})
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
vsnet_add_test_plugin(nan_controller controller faulty.cpp ${VSNET_FAULTY_PLUGIN_DIR} FAULTY_NAN_CONTROLLER)
vsnet_add_test_plugin(throwing_planner planner faulty.cpp ${VSNET_FAULTY_PLUGIN_DIR})
vsnet_add_test_plugin(crashing_controller controller faulty.cpp ${VSNET_FAULTY_PLUGIN_DIR} FAULTY_CRASHING_CONTROLLER)
vsnet_add_test_plugin(hanging_controller controller faulty.cpp ${VSNET_FAULTY_PLUGIN_DIR} FAULTY_HANGING_CONTROLLER)
# plans in joint space only (Path::joint_waypoints)
vsnet_add_test_plugin(joint_planner planner joint_planner.cpp ${VSNET_FAULTY_PLUGIN_DIR})
add_dependencies(vsnet_test_plugins vsnet_planner_joint_planner)
add_dependencies(vsnet_test_plugins vsnet_controller_nan_controller vsnet_planner_throwing_planner
  vsnet_controller_crashing_controller vsnet_controller_hanging_controller)
# the CLI tests run the vsnet executable
file(GLOB cli_tests ${CMAKE_CURRENT_SOURCE_DIR}/../unit/test_cli*.cpp)
foreach(test_source ${cli_tests})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_dependencies(${test_name} vsnet)
endforeach()
