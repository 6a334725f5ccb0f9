#pragma once
// `vsnet reach`: is a goal pose reachable by the whole arm? Every IK solution
// (the Panda's analytic IK, q7 swept), whether it is collision-free at the
// margin, its nearest pair and that pair's exact distance (engine/planning/reach.h).

namespace vsnet {

int reach_command(int argc, char** argv);

extern const char* const kReachHelp;

}  // namespace vsnet
