# vsnet_add_plugin(<name> KIND <planner|trajectory|guidance|controller>
#                  SOURCES <files>...
#                  [OUTPUT_DIRECTORY <dir>]   # default ${VSNET_PLUGIN_BUILD_DIR}
#                  [NO_INSTALL])              # in-tree only: keep out of `cmake --install`
# Builds one plugin as a shared library libvsnet_<kind>_<name>.so with only its
# entry point exported (the target is vsnet_<kind>_<name>). Works both in this
# tree and, after find_package(vsnet), in a project outside it.
if(NOT DEFINED VSNET_PLUGIN_BUILD_DIR)
  set(VSNET_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/plugins)
endif()

function(vsnet_add_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "KIND;OUTPUT_DIRECTORY" "SOURCES" ${ARGN})
  if(NOT ARG_KIND)
    message(FATAL_ERROR "vsnet_add_plugin(${name}): KIND is required")
  endif()
  if(NOT ARG_KIND MATCHES "^(planner|trajectory|guidance|controller)$")
    message(FATAL_ERROR "vsnet_add_plugin(${name}): KIND must be planner, trajectory, guidance or controller, not '${ARG_KIND}'")
  endif()
  if(NOT name MATCHES "^[a-z0-9_]+$")
    message(FATAL_ERROR "vsnet_add_plugin(${name}): a plugin name is [a-z0-9_]+")
  endif()
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "vsnet_add_plugin(${name}): SOURCES is required")
  endif()
  if(NOT ARG_OUTPUT_DIRECTORY)
    set(ARG_OUTPUT_DIRECTORY ${VSNET_PLUGIN_BUILD_DIR})
  endif()
  # in this tree the engine target is vsnet_engine; outside it, the package's
  if(TARGET vsnet_engine)
    set(engine vsnet_engine)
  else()
    set(engine vsnet::engine)
  endif()

  set(target vsnet_${ARG_KIND}_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${engine})
  set_target_properties(${target} PROPERTIES
    PREFIX "libvsnet_${ARG_KIND}_"
    OUTPUT_NAME ${name}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  # a plugin must resolve every symbol at link time, not at dlopen
  target_link_options(${target} PRIVATE -Wl,--no-undefined)

  if(TARGET vsnet_engine AND NOT ARG_NO_INSTALL)
    # installed plugins live in <libdir>/vsnet/plugins and find the engine two levels up
    set_target_properties(${target} PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
    install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/vsnet/plugins)
    # lets tests depend on every in-tree plugin
    if(NOT TARGET vsnet_plugins)
      add_custom_target(vsnet_plugins)
    endif()
    add_dependencies(vsnet_plugins ${target})
  endif()
endfunction()
