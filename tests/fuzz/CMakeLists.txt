# libFuzzer targets for every reader of user files (issue 17). A project of
# its own, built with clang by scripts/fuzz: the readers' sources compiled
# with ASan + UBSan + fuzzer instrumentation, nothing else of the engine.
cmake_minimum_required(VERSION 3.22)
project(vsnet_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)

get_filename_component(VSNET_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/include)
file(CREATE_LINK ${VSNET_SOURCE_DIR}/engine ${CMAKE_BINARY_DIR}/include/vsnet SYMBOLIC)

set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
set(engine ${VSNET_SOURCE_DIR}/engine)
add_library(vsnet_readers STATIC
  ${engine}/scenario/scenario.cpp ${engine}/scenario/scenario_writer.cpp ${engine}/scenario/scenario_reader.cpp
  ${engine}/scenario/yaml_reader.cpp ${engine}/scenario/scenario_limits.cpp
  ${engine}/world/distance_field.cpp ${engine}/world/obstacle.cpp ${engine}/geometry/shapes.cpp
  ${engine}/model/robot_model.cpp
  ${engine}/runner/json_reader.cpp ${engine}/runner/results_check.cpp ${engine}/runner/batch.cpp
  ${engine}/runner/trace_writer.cpp)
target_include_directories(vsnet_readers PUBLIC ${CMAKE_BINARY_DIR}/include ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(vsnet_readers PUBLIC VSNET_ASSET_DIR="${VSNET_SOURCE_DIR}/assets"
                           VSNET_VERSION="fuzz")
target_compile_options(vsnet_readers PUBLIC ${sanitize} -fsanitize=fuzzer-no-link -g -O1)
target_link_options(vsnet_readers PUBLIC ${sanitize})
target_link_libraries(vsnet_readers PUBLIC Eigen3::Eigen urdfdom::urdfdom_model yaml-cpp ${OCTOMAP_LIBRARIES})

file(GLOB targets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source ${targets})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE vsnet_readers)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
