cmake_minimum_required(VERSION 3.22)
project(vsnet VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(VSNET_BUILD_TESTS "Build unit tests (and, with VSNET_BUILD_BENCHMARKS, benchmarks)" ON)
option(VSNET_BUILD_BENCHMARKS "Build the Google Benchmark programs of tests/bench/" ON)
option(VSNET_BUILD_GUI "Build `vsnet gui` into the vsnet executable (GLFW, OpenGL, Dear ImGui)" ON)
option(VSNET_BUILD_PYTHON "Build the `vsnet` Python module" ON)
# The whole tree (engine, plugins, tests) with AddressSanitizer +
# UndefinedBehaviorSanitizer: what ./scripts/test_sanitized builds.
option(VSNET_SANITIZE "Instrument everything with -fsanitize=address,undefined" OFF)
if(VSNET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)

# Where plugins land in the build tree; the loader searches it last.
set(VSNET_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/plugins)
# Headers are included as <vsnet/...>: expose engine/ under that name.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/include)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/engine ${CMAKE_BINARY_DIR}/include/vsnet SYMBOLIC)

include(GNUInstallDirs)
include(cmake/vsnet_plugin.cmake)

add_subdirectory(engine)
add_subdirectory(plugins)
# `vsnet` is useless without its plugins: building it builds them.
add_dependencies(vsnet vsnet_plugins)
include(cmake/vsnet_assets.cmake)
include(cmake/vsnet_install.cmake)

if(VSNET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python module; skips itself without pybind11-dev, python3-dev, python3-numpy.
if(VSNET_BUILD_PYTHON)
  add_subdirectory(engine/python)
endif()
