#pragma once
// The moving-world scenes run to their end, for test_moving_obstacles.cpp
// and test_dynamic_replan.cpp.
#include <string>

#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/simulation.h"
#include "vsnet/scenario/scenario.h"

namespace dynamic_scene {

inline const std::string kDynamic = VSNET_SOURCE_DIR "/assets/scenarios/dynamic/";

/// The default plugins, loaded once per test process.
inline const vsnet::PluginRegistry& registry() {
  static const vsnet::PluginRegistry r(vsnet::PluginRegistry::default_search_path());
  return r;
}

/// `file`'s `variant` run to its end, writing its outputs into `out` (none when "").
inline vsnet::RunResult run(const std::string& file, const std::string& variant, const std::string& out = "") {
  const vsnet::Scenario s = vsnet::load_scenario(file, variant);
  vsnet::RunOptions options;
  options.out_dir = out;
  vsnet::Simulation sim(s, registry(), options);
  sim.run_to_end();
  return sim.result();
}

}  // namespace dynamic_scene
