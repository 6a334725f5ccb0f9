#include "vsnet/runner/setup.h"

#include <cmath>

#include "vsnet/runner/json_writer.h"

namespace vsnet {
namespace {

// A whole number as an integer ("100000", not the shorter "1e+05"), so that
// an Integer parameter can read it; anything else in its shortest form.
std::string number_text(double x) {
  const bool whole = std::trunc(x) == x && std::abs(x) < 9e15 && !(x == 0 && std::signbit(x));
  return whole ? std::to_string(static_cast<long long>(x)) : format_double(x);
}

// The YAML text make_params() parses, from the scenario's typed value.
std::string param_text(const ParamValue& v) {
  switch (v.type) {
    case ParamValue::Type::Number: return number_text(v.number);
    case ParamValue::Type::Bool: return v.boolean ? "true" : "false";
    case ParamValue::Type::NumberList: {
      std::string s = "[";
      for (std::size_t i = 0; i < v.numbers.size(); ++i)
        s += (i ? ", " : "") + format_double(v.numbers[i]);
      return s + "]";
    }
    case ParamValue::Type::String: return v.text;
  }
  return v.text;
}

}  // namespace

PluginKind to_kind(Stage stage) {
  switch (stage) {
    case Stage::Planner: return PluginKind::Planner;
    case Stage::Trajectory: return PluginKind::Trajectory;
    case Stage::Guidance: return PluginKind::Guidance;
    case Stage::Controller: return PluginKind::Controller;
  }
  return PluginKind::Planner;
}

RobotModel load_robot(const Scenario& scenario) {
  RobotModel model;
  try {
    model = RobotModel::load_urdf(scenario.robot.urdf);
  } catch (const ModelError& e) {
    throw error_at(scenario, scenario.mark("robot.urdf"), "robot.urdf", e.what());
  }
  try {
    if (!scenario.robot.limits.empty()) model.load_limits_yaml(scenario.robot.limits);
  } catch (const ModelError& e) {
    throw error_at(scenario, scenario.mark("robot.limits"), "robot.limits", e.what());
  }
  check_against_robot(scenario, model);
  return model;
}

StageSetup setup_stage(const Scenario& scenario, const PluginRegistry& registry, Stage stage) {
  const PluginConfig& config = scenario.pipeline[stage];
  const std::string base = std::string("pipeline.") + to_string(stage);
  StageSetup setup;
  try {
    setup.info = &registry.find(to_kind(stage), config.plugin);
  } catch (const std::exception& e) {
    throw error_at(scenario, scenario.mark(base + ".plugin"), base + ".plugin", e.what());
  }
  std::vector<std::pair<std::string, std::string>> raw;
  for (const auto& entry : config.params) raw.emplace_back(entry.key, param_text(entry.value));
  try {
    setup.params = make_params(*setup.info, raw);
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
