#pragma once
// Shared set-up steps of a run: the robot, each stage's plugin with its
// validated parameters. Every input fault is a ScenarioError at its key.

#include <array>

#include <Eigen/Geometry>

#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/scenario/scenario.h"

namespace vsnet {

struct StageSetup {
  const PluginInfo* info = nullptr;
  Params params;
};

/// The scenario's Stage is PluginKind: this is the identity, kept for callers
/// written when they were two enums.
constexpr PluginKind to_kind(Stage stage) { return stage; }
/// The URDF (and limits file) of the scenario, checked against initial_q and the tool.
RobotModel load_robot(const Scenario& scenario);
/// The plugin named for `stage` and its parameters checked against its schema.
StageSetup setup_stage(const Scenario& scenario, const PluginRegistry& registry, Stage stage);
std::array<StageSetup, 4> setup_stages(const Scenario& scenario, const PluginRegistry& registry);

Eigen::Isometry3d to_isometry(const Pose& pose);
Eigen::Vector3d to_vector(const Vec3& v);

}  // namespace vsnet
