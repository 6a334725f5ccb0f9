#pragma once
// The scenario runner: scenario -> world -> plan -> curve -> the 1 kHz loop
// (guidance, controller, Bullet step, monitors, trace row) -> result.json.

#include <string>

#include "vsnet/runner/result.h"
#include "vsnet/scenario/scenario.h"

namespace vsnet {

class PluginRegistry;

struct RunOptions {
  std::string out_dir;       // where result.json, trace.csv, effective_scenario.yaml go; "" = nowhere
  bool write_trace = true;   // trace.csv
};

/// Runs one scenario to its end. Input faults found while setting up (a bad
/// URDF, an unknown plugin, a bad plugin parameter, initial_q outside the
/// limits) throw ScenarioError before anything is written. Plugin faults
/// (exceptions, NaN) end the run with planning_failed / controller_failed,
/// RunResult::fault set and a message starting "fault: "; result.json and the
/// trace so far are written.
RunResult run_scenario(const Scenario& scenario, const PluginRegistry& registry,
                       const RunOptions& options);

/// The checks of a run's set-up without running it (`vsnet validate`): robot,
/// plugins and their parameters. Throws ScenarioError.
void validate_setup(const Scenario& scenario, const PluginRegistry& registry);

}  // namespace vsnet
