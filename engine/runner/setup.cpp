#include "vsnet/runner/setup.h"


namespace vsnet {
namespace {

// The scenario's typed value as make_params() takes it: kept typed, never
// printed and re-parsed (a quoted "0.5" stays a string).
ParamInput param_input(const ParamValue& v) {
  ParamInput in;
  switch (v.type) {
    case ParamValue::Type::Number: in.type = ParamInput::Type::Number; break;
    case ParamValue::Type::Bool: in.type = ParamInput::Type::Bool; break;
    case ParamValue::Type::NumberList: in.type = ParamInput::Type::NumberList; break;
    case ParamValue::Type::String: in.type = ParamInput::Type::String; break;
  }
  in.number = v.number;
  in.boolean = v.boolean;
  in.numbers = v.numbers;
  in.string = v.text;
  return in;
}

}  // namespace

RobotModel load_robot(const Scenario& scenario) {
  RobotModel model;
  try {
    model = RobotModel::load_urdf(scenario.robot.urdf);
    if (!scenario.robot.limits.empty()) model.load_limits_yaml(scenario.robot.limits);
  } catch (const ModelError& e) {
    throw error_at(scenario, scenario.mark("robot.urdf"), "robot.urdf", e.what());
  }
  check_against_robot(scenario, model);
  return model;
}

StageSetup setup_stage(const Scenario& scenario, const PluginRegistry& registry, Stage stage) {
  const PluginConfig& config = scenario.pipeline[stage];
  const std::string base = std::string("pipeline.") + to_string(stage);
  StageSetup setup;
  try {
    setup.info = &registry.find(stage, config.plugin);
  } catch (const std::exception& e) {
    throw error_at(scenario, scenario.mark(base + ".plugin"), base + ".plugin", e.what());
  }
  std::vector<std::pair<std::string, ParamInput>> values;
  for (const auto& entry : config.params) values.emplace_back(entry.key, param_input(entry.value));
  try {
    setup.params = make_params(*setup.info, values);
  } catch (const ParamError& e) {
    const ParamEntry* entry = config.find(e.key());
    bool declared = false;
    for (std::size_t i = 0; i < setup.info->param_count; ++i)
      declared = declared || e.key() == setup.info->params[i].name;
    // an unknown key is reported where the key is, a bad value where the value is
    const SourceMark mark = entry ? (declared ? entry->mark : entry->key_mark)
                                  : scenario.mark(base + ".params");
    throw error_at(scenario, mark, base + ".params." + e.key(), e.message());
  }
  return setup;
}

std::array<StageSetup, 4> setup_stages(const Scenario& scenario, const PluginRegistry& registry) {
  std::array<StageSetup, 4> stages;
  for (Stage stage : kStages) stages[static_cast<int>(stage)] = setup_stage(scenario, registry, stage);
  return stages;
}

Eigen::Isometry3d to_isometry(const Pose& p) {
  return make_pose(to_vector(p.xyz), to_vector(p.rpy));
}

Eigen::Vector3d to_vector(const Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

}  // namespace vsnet
