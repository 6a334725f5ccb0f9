// A planner that plans in joint space only (the shape whole-arm planners
// will have): its Path carries joint waypoints and no tool waypoints, so the
// runner must hand it on and today's trajectories must refuse it with a reason.
#include "vsnet/plugin/plugin_api.h"

namespace {

struct JointPlanner : vsnet::Planner {
  explicit JointPlanner(const vsnet::Params&) {}
  vsnet::PlanStatus plan(const vsnet::PlannerInput& in, vsnet::Path& out) override {
    // stay where it is, checked free against the engine's world query
    if (!in.world.query.motion_free(in.start_q, in.start_q, 0.0)) {
      out.reason = "the start is in collision: " + in.world.query.closest_pair(in.start_q);
      return vsnet::PlanStatus::InvalidInput;
    }
    out.joint_waypoints = {in.start_q, in.start_q};
    return vsnet::PlanStatus::Ok;
  }
};

constexpr vsnet::PluginInfo kInfo = vsnet::make_plugin_info<JointPlanner>(
    "joint_planner", "0.0.1", "test: joint waypoints only");

}  // namespace

VSNET_PLUGIN(kInfo)
