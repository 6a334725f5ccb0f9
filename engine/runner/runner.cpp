#include "vsnet/runner/runner.h"

#include "vsnet/runner/setup.h"
#include "vsnet/runner/simulation.h"
#include "vsnet/runner/world_setup.h"

namespace vsnet {

void validate_setup(const Scenario& scenario, const PluginRegistry& registry) {
  load_robot(scenario);
  build_obstacles(scenario);  // reads and checks every .bt file, as a run does
  setup_stages(scenario, registry);
}

RunResult run_scenario(const Scenario& scenario, const PluginRegistry& registry,
                       const RunOptions& options) {
  Simulation simulation(scenario, registry, options);
  simulation.run_to_end();
  return simulation.result();
}

}  // namespace vsnet
