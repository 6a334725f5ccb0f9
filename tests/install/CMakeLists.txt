# After `cmake --install`, vsnet runs from its prefix alone: its assets and
# plugins are found beside it (also once the prefix is moved), and the
# default scenario run from the installed copy, from another folder, gives
# the build tree's result.
add_test(NAME installed_vsnet
  COMMAND ${CMAKE_COMMAND}
    -DVSNET_BUILD_DIR=${CMAKE_BINARY_DIR}
    -DVSNET_SOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_installed.cmake)
# cmake --install reads the build tree: not while another test builds it
set_tests_properties(installed_vsnet PROPERTIES TIMEOUT 300 RESOURCE_LOCK vsnet_build_tree)
