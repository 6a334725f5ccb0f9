// The entry point of the rrt_connect planner (the class is in
// rrt_connect_planner.cpp, which the ompl planner compiles too).
#include "rrt_connect_planner.h"

namespace vsnet::plugins {
VSNET_DEFINE_PLUGIN(RrtConnectPlanner, "rrt_connect", "1.0.0",
    "whole-arm joint-space RRT-Connect to collision-free IK goals, shortcut; joint-space path", kRrtConnectParams)
}  // namespace vsnet::plugins
