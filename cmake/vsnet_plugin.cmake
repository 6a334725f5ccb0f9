# vsnet_add_plugin(NAME KIND <planner|trajectory|guidance|controller> SOURCES ...)
# Builds one plugin as a shared library with only its entry point exported.
function(vsnet_add_plugin name)
  cmake_parse_arguments(ARG "" "KIND" "SOURCES" ${ARGN})
  if(NOT ARG_KIND)
    message(FATAL_ERROR "vsnet_add_plugin(${name}): KIND is required")
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE vsnet_engine)
  set_target_properties(${name} PROPERTIES
    PREFIX "libvsnet_${ARG_KIND}_"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${VSNET_PLUGIN_BUILD_DIR})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()
