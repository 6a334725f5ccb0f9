# The engine library: every module folder except app/ (the executable).
set(VSNET_ENGINE_MODULES model world geometry qp sim plugin scenario runner planning)
set(VSNET_ENGINE_SOURCES "")
foreach(module ${VSNET_ENGINE_MODULES})
  file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  list(APPEND VSNET_ENGINE_SOURCES ${module_sources})
endforeach()

add_library(vsnet_engine SHARED ${VSNET_ENGINE_SOURCES})
target_include_directories(vsnet_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
  $<BUILD_INTERFACE:${OCTOMAP_INCLUDE_DIRS}>)
target_link_libraries(vsnet_engine
  PUBLIC Eigen3::Eigen PkgConfig::BULLET ${OCTOMAP_LIBRARIES}
  PRIVATE urdfdom::urdfdom_model yaml-cpp dl)
target_compile_definitions(vsnet_engine PUBLIC
  VSNET_VERSION="${PROJECT_VERSION}"
  PRIVATE VSNET_ASSET_DIR="${CMAKE_SOURCE_DIR}/assets"
          VSNET_PLUGIN_BUILD_DIR="${VSNET_PLUGIN_BUILD_DIR}")
target_compile_options(vsnet_engine PRIVATE -Wall -Wextra)

file(GLOB VSNET_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
if(VSNET_APP_SOURCES)
  add_executable(vsnet ${VSNET_APP_SOURCES})
  target_link_libraries(vsnet PRIVATE vsnet_engine)
  set_target_properties(vsnet PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_compile_options(vsnet PRIVATE -Wall -Wextra)
endif()

# The GUI (engine/app/gui*.cpp, globbed into vsnet above): GLFW, OpenGL 3.3
# core, Dear ImGui with its GLFW + OpenGL3 backends, stb_image_write (all Debian).
if(TARGET vsnet)
  find_package(OpenGL REQUIRED)
  pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  target_link_libraries(vsnet PRIVATE PkgConfig::IMGUI PkgConfig::GLFW OpenGL::GL)
endif()
