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
install(DIRECTORY ${CMAKE_SOURCE_DIR}/engine/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vsnet
  FILES_MATCHING PATTERN "*.h"
  PATTERN "app" EXCLUDE PATTERN "python" EXCLUDE)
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
