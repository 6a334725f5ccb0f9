# The bundled assets (robots/, scenarios/) are found relative to the engine
# library, the same way in the build tree and after `cmake --install`: the
# engine looks in <its folder>/${VSNET_ASSETS_FROM_LIBDIR}. The build tree
# mirrors the installed layout (the library in <build>/<libdir>, the assets
# linked at <build>/<datadir>/vsnet/assets), so no source path is compiled in
# and an installed vsnet needs nothing but its prefix.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_DATADIR}")
  message(FATAL_ERROR "vsnet: CMAKE_INSTALL_LIBDIR and CMAKE_INSTALL_DATADIR must be relative to the prefix")
endif()
set(VSNET_ASSET_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/vsnet/assets)
# the path from the library folder to the assets, the same under any --prefix
file(RELATIVE_PATH VSNET_ASSETS_FROM_LIBDIR
  ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_PREFIX}/${VSNET_ASSET_INSTALL_DIR})
# the engine's code runs inside libvsnet_engine.so (plugins' hosts) or linked
# statically into vsnet, the Python module and the tests: it looks for the
# prefix above whichever module holds it (vsnet/common/install_layout.h)
target_compile_definitions(vsnet_engine_objects PRIVATE
  VSNET_ASSETS_FROM_LIBDIR="${VSNET_ASSETS_FROM_LIBDIR}"
  VSNET_ASSETS_FROM_PREFIX="${VSNET_ASSET_INSTALL_DIR}"
  VSNET_PLUGINS_FROM_PREFIX="${CMAKE_INSTALL_LIBDIR}/vsnet/plugins")
set_target_properties(vsnet_engine PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/vsnet)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/assets ${CMAKE_BINARY_DIR}/${VSNET_ASSET_INSTALL_DIR} SYMBOLIC)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/assets/ DESTINATION ${VSNET_ASSET_INSTALL_DIR})
