# The ompl planner: OMPL (Debian's libompl-dev, installed by scripts/setup.sh)
# with vsnet's whole-arm checker. It shares rrt_connect's goal-set, via-point,
# approach and margin logic by compiling that planner's class (not its entry
# point) and replacing the query from a start to the goal configurations.
#
# Debian's omplConfig.cmake lists boost libraries by their unversioned .so
# names, which only the -dev packages of those boost libraries provide (not
# pulled in by libompl-dev); libompl.so records its own dependencies, so the
# plugin links it alone.
find_path(VSNET_OMPL_INCLUDE_DIR ompl/geometric/SimpleSetup.h PATH_SUFFIXES ompl-1.5 ompl-1.6 ompl-1.7)
find_library(VSNET_OMPL_LIBRARY ompl)
if(NOT VSNET_OMPL_INCLUDE_DIR OR NOT VSNET_OMPL_LIBRARY)
  message(FATAL_ERROR "the ompl planner needs OMPL (Debian: libompl-dev; scripts/setup.sh installs it)")
endif()
vsnet_add_plugin(ompl KIND planner SOURCES ompl_planner.cpp ../rrt_connect/rrt_connect_planner.cpp)
target_include_directories(vsnet_planner_ompl SYSTEM PRIVATE ${VSNET_OMPL_INCLUDE_DIR})
target_link_libraries(vsnet_planner_ompl PRIVATE ${VSNET_OMPL_LIBRARY})
