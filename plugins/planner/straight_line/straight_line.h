#pragma once
// Planner "straight_line": straight legs from the tool start through the via
// points to the approach point A and on to the goal, ignoring obstacles. The
// baseline that shows what avoidance buys.

#include "vsnet/plugin/plugin_api.h"

namespace vsnet::plugins {

class StraightLine : public Planner {
 public:
  explicit StraightLine(const Params& params);
  PlanStatus plan(const PlannerInput& input, Path& out) override;

 private:
  double spacing_;  // [m] largest distance between consecutive waypoints
};

}  // namespace vsnet::plugins
