#pragma once
// The whole-arm suite (every scenario under assets/scenarios/whole_arm/), for
// the tests that run each of its scenes: test_whole_arm.cpp (the issue 15
// pipeline) and test_ompl_planner.cpp (the `ompl` variant).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "vsnet/plugin/plugin_registry.h"

namespace whole_arm_suite {

inline const std::string kSuite = std::string(VSNET_SOURCE_DIR) + "/assets/scenarios/whole_arm";

/// The default plugins, loaded once per test process.
inline const vsnet::PluginRegistry& registry() {
  static const vsnet::PluginRegistry r(vsnet::PluginRegistry::default_search_path());
  return r;
}

/// The suite's scenario files, sorted (the parameters of its tests).
inline std::vector<std::string> suite() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(kSuite))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

/// A parameter's test name: the scenario's file name without .yaml.
inline std::string stem(const ::testing::TestParamInfo<std::string>& info) {
  return std::filesystem::path(info.param).stem().string();
}

}  // namespace whole_arm_suite
