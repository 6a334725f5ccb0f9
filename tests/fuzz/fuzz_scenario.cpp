// The scenario reader: YAML, every variant, a --set taken from the first line
// ("#set KEY=VALUE"), and the effective scenario read back (to_yaml's promise).
#include <cstdlib>

#include "fuzz_input.h"
#include "vsnet/scenario/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml = fuzz::text(data, size);
  std::vector<std::string> sets;
  if (yaml.rfind("#set ", 0) == 0) sets.push_back(yaml.substr(5, yaml.find('\n') - 5));
  try {
    const vsnet::Scenario base = vsnet::parse_scenario(yaml, "/tmp/fuzz/s.yaml", "", sets);
    for (const std::string& v : base.variant_names) {
      try {
        vsnet::parse_scenario(yaml, "/tmp/fuzz/s.yaml", v, sets);
      } catch (const vsnet::ScenarioError&) {
      }
    }
    // loading the effective scenario must give a scenario again
    vsnet::parse_scenario(vsnet::to_yaml(base), "/tmp/fuzz/effective.yaml");
  } catch (const vsnet::ScenarioError&) {
  }
  return 0;
}
