# Every plugins/<kind>/<name>/CMakeLists.txt is one plugin.
file(GLOB plugin_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*/CMakeLists.txt)
foreach(plugin_list ${plugin_lists})
  get_filename_component(plugin_dir ${plugin_list} DIRECTORY)
  add_subdirectory(${plugin_dir})
endforeach()
