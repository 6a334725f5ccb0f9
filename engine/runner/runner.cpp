#include "vsnet/runner/runner.h"

#include "vsnet/runner/setup.h"
#include "vsnet/runner/simulation.h"

namespace vsnet {

void validate_setup(const Scenario& scenario, const PluginRegistry& registry) {
  load_robot(scenario);
  setup_stages(scenario, registry);
}

RunResult run_scenario(const Scenario& scenario, const PluginRegistry& registry,
                       const RunOptions& options) {
  Simulation simulation(scenario, registry, options);
  simulation.run_to_end();
  return simulation.result();
}

}  // namespace vsnet
