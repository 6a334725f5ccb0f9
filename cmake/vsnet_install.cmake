# `cmake --install`: the engine library, its public headers, the vsnet
# command, the in-tree plugins (installed by vsnet_add_plugin) and a CMake
# package so that find_package(vsnet) + vsnet_add_plugin() build plugins
# outside this tree.
include(CMakePackageConfigHelpers)

set(VSNET_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/vsnet)

target_include_directories(vsnet_engine PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(vsnet_engine PROPERTIES EXPORT_NAME engine)
install(TARGETS vsnet_engine EXPORT vsnetTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The SDK's headers (kSdkHeaders in plugin_api.h; a plugin may include only
# these) and, for tools that load plugins, the registry's.
set(VSNET_SDK_HEADERS plugin/plugin_api.h plugin/plugin_kind.h model/robot_model.h geometry/shapes.h
    geometry/rotation.h model/limit_shaping.h world/distance_field.h world/large_buffer.h qp/dense_qp.h
    planning/panda_ik.h planning/rrt_connect.h)
foreach(header ${VSNET_SDK_HEADERS} plugin/plugin_registry.h)
  get_filename_component(header_dir ${header} DIRECTORY)
  install(FILES ${CMAKE_SOURCE_DIR}/engine/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vsnet/${header_dir})
endforeach()
if(TARGET vsnet)
  set_target_properties(vsnet PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS vsnet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

install(EXPORT vsnetTargets NAMESPACE vsnet:: FILE vsnetTargets.cmake
  DESTINATION ${VSNET_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/vsnetConfig.cmake.in
  ${CMAKE_BINARY_DIR}/cmake/vsnetConfig.cmake
  INSTALL_DESTINATION ${VSNET_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/vsnetConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_BINARY_DIR}/cmake/vsnetConfig.cmake
  ${CMAKE_BINARY_DIR}/cmake/vsnetConfigVersion.cmake
  ${CMAKE_SOURCE_DIR}/cmake/vsnet_plugin.cmake
  DESTINATION ${VSNET_INSTALL_CMAKEDIR})
