// check_plugin PLUGIN_DIR PREFIX: the installed engine finds the out-of-tree
// plugin in PLUGIN_DIR and its own baseline plugins under PREFIX, without
// diagnostics, and both create and run.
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
  if (argc != 3) return fail("usage: check_plugin PLUGIN_DIR PREFIX");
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
    if (trajectory->build(path) != vsnet::PlanStatus::Ok) return fail("polyline build failed");

    const vsnet::Params params =
        registry.make_params(vsnet::PluginKind::Guidance, "goal_seek", {{"v_max", "0.2"}});
    auto guidance = registry.create<vsnet::Guidance>("goal_seek", params);
    guidance->reset();
    vsnet::RobotState state;
    state.tool.translation() = Eigen::Vector3d(0.3, 0, 0.5);
    const vsnet::Reference ref =
        guidance->update(trajectory->curve(), state, Eigen::Quaterniond::Identity(), nullptr);
    if (!(std::abs(ref.v_ref.x() - 0.2) < 1e-12 && ref.v_ref.tail<2>().norm() < 1e-12)) {
      return fail("unexpected v_ref");
    }
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  std::printf("check_plugin: ok\n");
  return 0;
}
