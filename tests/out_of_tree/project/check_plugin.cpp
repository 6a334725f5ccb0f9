// check_plugin PLUGIN_DIR PREFIX LEGACY_DIR: the installed engine finds the
// out-of-tree plugin in PLUGIN_DIR and its own baseline plugins under PREFIX,
// without diagnostics, and both create and run; the plugin in LEGACY_DIR,
// built against plugin API 4, is refused with a clear message.
#include <cstdio>
#include <string>

#include "vsnet/plugin/plugin_registry.h"

namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "check_plugin: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) return fail("usage: check_plugin PLUGIN_DIR PREFIX LEGACY_DIR");
  const std::string prefix = argv[2];
  try {
    vsnet::PluginRegistry registry(vsnet::PluginRegistry::default_search_path({argv[1]}));
    std::printf("%s", vsnet::to_text(registry).c_str());
    if (!registry.diagnostics().empty()) return fail("unexpected diagnostics");

    const vsnet::LoadedPlugin& mine = registry.find_plugin(vsnet::PluginKind::Guidance, "goal_seek");
    if (mine.path.rfind(argv[1], 0) != 0) return fail("goal_seek loaded from " + mine.path);
    const vsnet::LoadedPlugin& baseline = registry.find_plugin(vsnet::PluginKind::Trajectory, "polyline");
    if (baseline.path.rfind(prefix, 0) != 0) {
      return fail("polyline should come from the install prefix, came from " + baseline.path);
    }

    auto trajectory = registry.create<vsnet::Trajectory>("polyline");
    vsnet::Path path;
    path.waypoints = {Eigen::Vector3d(0.3, 0, 0.5), Eigen::Vector3d(0.5, 0, 0.5)};
    // a robot and a world for the stage inputs: one prismatic joint, no obstacles
    const vsnet::RobotModel model = vsnet::RobotModel::parse_urdf(
        "<robot name='r'><link name='a'/><link name='b'/>"
        "<joint name='j' type='prismatic'><parent link='a'/><child link='b'/>"
        "<limit lower='-1' upper='1' velocity='1' effort='1'/></joint></robot>",
        "check_plugin");
    const Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    const vsnet::Frame tool{1, Eigen::Isometry3d::Identity()};
    const vsnet::RobotView robot{model, base, tool};
    const vsnet::EmptyWorldQuery query;
    const std::vector<vsnet::ObstaclePose> no_obstacles;
    const vsnet::WorldView world{query, no_obstacles};
    vsnet::TrajectoryOutput built;
    if (trajectory->build({path, robot, world}, built) != vsnet::PlanStatus::Ok || built.curve == nullptr)
      return fail("polyline build failed: " + built.reason);

    const vsnet::Params params =
        registry.make_params(vsnet::PluginKind::Guidance, "goal_seek", {{"v_max", "0.2"}});
    auto guidance = registry.create<vsnet::Guidance>("goal_seek", params);
    guidance->reset();
    vsnet::RobotState state;
    state.q = state.dq = state.dq_cmd_prev = state.dq_cmd_prevprev = Eigen::VectorXd::Zero(1);
    state.tool.translation() = Eigen::Vector3d(0.3, 0, 0.5);
    const Eigen::Quaterniond goal = Eigen::Quaterniond::Identity();
    const vsnet::GuidanceInput in{*built.curve, nullptr, state, goal, robot, world};
    if (const std::string breach = vsnet::check_input(in); !breach.empty()) return fail("input: " + breach);
    vsnet::GuidanceOutput out;
    if (guidance->update(in, out) != vsnet::GuidanceStatus::Ok) return fail("goal_seek failed: " + out.reason);
    const vsnet::Reference& ref = out.reference;
    if (!(std::abs(ref.v_ref.x() - 0.2) < 1e-12 && ref.v_ref.tail<2>().norm() < 1e-12)) {
      return fail("unexpected v_ref");
    }
    // a plugin built against API 4 is refused, and says why
    const vsnet::PluginRegistry legacy({argv[3]});
    const std::string expected = "built for plugin API version 4, this engine implements version " +
                                 std::to_string(vsnet::kPluginApiVersion) +
                                 "; rebuild the plugin against this engine";
    if (legacy.diagnostics().size() != 1 || legacy.diagnostics()[0].find(expected) == std::string::npos) {
      return fail("the API 4 plugin was not refused with \"" + expected + "\"");
    }
    if (!legacy.plugins().empty()) return fail("the API 4 plugin was loaded");
    std::printf("refused as expected: %s\n", legacy.diagnostics()[0].c_str());
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  std::printf("check_plugin: ok\n");
  return 0;
}
