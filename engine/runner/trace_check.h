#pragma once
// `vsnet check`: replays a recorded joint trajectory through the contact and
// clearance monitors, kinematically, with sub-steps between rows, so a claim
// of collision-freeness can be re-checked from the trace alone.

#include <string>
#include <vector>

#include "vsnet/runner/result.h"
#include "vsnet/scenario/scenario.h"

namespace vsnet {

struct CheckReport {
  std::string trace_path;
  long long rows = 0, configurations = 0;        // trace rows, configurations checked
  std::vector<ContactRecord> contacts;           // one per (link, obstacle) pair: first time, max depth
  double min_clearance_m = 0.0;
  std::string min_clearance_link, min_clearance_obstacle;
  /// "" or lines "note: obstacle ... from the scenario's motion ...".
  std::string note;
  /// Human-readable report for stdout.
  std::string text() const;
};

/// Reads the trace (columns t, q1..qn; others ignored), interpolates
/// `substeps` configurations per interval linearly in joint space, and checks
/// each; moving obstacles are placed at their true pose at each row's and
/// sub-step's time (t interpolated like q). A trace's obstacle columns
/// (TraceWriter::obstacle_columns), where present, are compared with those
/// poses: CheckReport::note says where they differ (a trace recorded with
/// another motion, or a scenario edited to ask what if). Throws ScenarioError for a bad scenario, std::runtime_error
/// ("FILE:LINE: ...") for a bad trace.
CheckReport check_trace(const Scenario& scenario, const std::string& trace_path, int substeps);

}  // namespace vsnet
