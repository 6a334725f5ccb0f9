# The engine library: every module folder except app/ (the executable).
set(VSNET_ENGINE_MODULES model world geometry qp sim plugin scenario runner planning)
set(VSNET_ENGINE_SOURCES "")
foreach(module ${VSNET_ENGINE_MODULES})
  file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  list(APPEND VSNET_ENGINE_SOURCES ${module_sources})
endforeach()

# Compiled once, with hidden visibility, into two libraries:
#  - vsnet_engine (SHARED, libvsnet_engine.so): what plugins link against. It
#    exports the plugin SDK (plugin_api.h: the sources below compiled with
#    default visibility, whose headers are the SDK's) and what carries
#    VSNET_API (the plugin registry, for tools such as the out-of-tree test's
#    checker); everything else stays hidden inside it.
#  - vsnet_engine_static: the whole engine, for the vsnet executable, the
#    Python module and the tests, which use its internals.
add_library(vsnet_engine_objects OBJECT ${VSNET_ENGINE_SOURCES})
set_target_properties(vsnet_engine_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
# the implementation files of the SDK headers (plugin_api.h lists them)
set(VSNET_SDK_SOURCES model/robot_model.cpp model/limit_shaping.cpp geometry/shapes.cpp
    world/distance_field.cpp qp/dense_qp.cpp planning/panda_ik.cpp planning/rrt_connect.cpp)
list(TRANSFORM VSNET_SDK_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set_source_files_properties(${VSNET_SDK_SOURCES} TARGET_DIRECTORY vsnet_engine_objects
  PROPERTIES COMPILE_OPTIONS "-fvisibility=default")
target_include_directories(vsnet_engine_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
  $<BUILD_INTERFACE:${OCTOMAP_INCLUDE_DIRS}>)
target_link_libraries(vsnet_engine_objects
  PUBLIC Eigen3::Eigen PkgConfig::BULLET ${OCTOMAP_LIBRARIES}
  PRIVATE urdfdom::urdfdom_model yaml-cpp dl)
target_compile_definitions(vsnet_engine_objects PUBLIC
  VSNET_VERSION="${PROJECT_VERSION}"
  PRIVATE VSNET_PLUGIN_BUILD_DIR="${VSNET_PLUGIN_BUILD_DIR}")
target_compile_options(vsnet_engine_objects PRIVATE -Wall -Wextra)

foreach(kind SHARED STATIC)
  if(kind STREQUAL SHARED)
    set(lib vsnet_engine)
  else()
    set(lib vsnet_engine_static)
  endif()
  add_library(${lib} ${kind} $<TARGET_OBJECTS:vsnet_engine_objects>)
  target_include_directories(${lib} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
    $<BUILD_INTERFACE:${OCTOMAP_INCLUDE_DIRS}>)
  target_link_libraries(${lib}
    PUBLIC Eigen3::Eigen PkgConfig::BULLET ${OCTOMAP_LIBRARIES}
    PRIVATE urdfdom::urdfdom_model yaml-cpp dl)
  target_compile_definitions(${lib} PUBLIC VSNET_VERSION="${PROJECT_VERSION}")
endforeach()
# a static archive's private dependencies are its users' link dependencies
target_link_libraries(vsnet_engine_static PUBLIC urdfdom::urdfdom_model yaml-cpp dl)

file(GLOB VSNET_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
if(NOT VSNET_BUILD_GUI)
  list(FILTER VSNET_APP_SOURCES EXCLUDE REGEX "/app/gui[^/]*\\.cpp$")
endif()
if(VSNET_APP_SOURCES)
  add_executable(vsnet ${VSNET_APP_SOURCES})
  target_link_libraries(vsnet PRIVATE vsnet_engine_static)
  set_target_properties(vsnet PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_compile_options(vsnet PRIVATE -Wall -Wextra)
endif()

# The GUI (engine/app/gui*.cpp, globbed into vsnet above): GLFW, OpenGL 3.3
# core, Dear ImGui with its GLFW + OpenGL3 backends, stb_image_write (all Debian).
if(TARGET vsnet AND NOT VSNET_BUILD_GUI)
  target_compile_definitions(vsnet PRIVATE VSNET_WITHOUT_GUI)
elseif(TARGET vsnet)
  find_package(OpenGL REQUIRED)
  pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  target_link_libraries(vsnet PRIVATE PkgConfig::IMGUI PkgConfig::GLFW OpenGL::GL)
endif()
