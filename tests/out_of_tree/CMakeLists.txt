# Installs this build into a temporary prefix, builds project/ (a plugin and a
# small checker) against it with find_package(vsnet), and runs the checker;
# with VSNET_OUT_OF_TREE_RUN, also `vsnet run goal_seek.yaml` with the
# installed vsnet and the project's plugin folder.
option(VSNET_OUT_OF_TREE_RUN "out-of-tree test also runs a scenario with the plugin" ON)
add_test(NAME out_of_tree_plugin
  COMMAND ${CMAKE_COMMAND}
    -DVSNET_BUILD_DIR=${CMAKE_BINARY_DIR}
    -DPROJECT_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DRUN_SCENARIO=${VSNET_OUT_OF_TREE_RUN}
    -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/goal_seek.yaml
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_out_of_tree.cmake)
# it compiles a project: keep it off the other tests' cores
set_tests_properties(out_of_tree_plugin PROPERTIES TIMEOUT 600 PROCESSORS 2 RUN_SERIAL TRUE)
