# A plugin project outside the vsnet tree: all it needs is the package.
cmake_minimum_required(VERSION 3.22)
project(vsnet_goal_seek LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(vsnet 0.1 REQUIRED)

vsnet_add_plugin(goal_seek KIND guidance SOURCES goal_seek.cpp)

# only for the test: loads the plugin through the installed engine
add_executable(check_plugin check_plugin.cpp)
target_link_libraries(check_plugin PRIVATE vsnet::engine)

# A plugin as a build against plugin API 4 left it: its own folder, refused
# by the engine (check_plugin's third argument).
add_library(legacy_api4 MODULE legacy_api4.cpp)
set_target_properties(legacy_api4 PROPERTIES PREFIX "libvsnet_guidance_" OUTPUT_NAME legacy_api4
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/legacy CXX_VISIBILITY_PRESET hidden)
