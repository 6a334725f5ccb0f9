#pragma once
// Every variant of a scenario file at once, for `vsnet validate`.

#include <string>
#include <vector>

#include "vsnet/scenario/scenario.h"

namespace vsnet {

/// load_scenario(path, v) for v = base and then every variant in file order,
/// the file read and parsed once: a file of many variants loads in time
/// linear in their number (one load each re-parses the whole file).
std::vector<Scenario> load_scenario_variants(const std::string& path);

}  // namespace vsnet
