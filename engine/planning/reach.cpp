#include "vsnet/planning/reach.h"

#include <algorithm>
#include <cstdio>

namespace vsnet::planning {

ReachSolution check_configuration(ArmChecker& checker, const JointVector7& q, double margin) {
  const Eigen::VectorXd qx = q;
  ReachSolution s;
  s.q = q;
  s.free = checker.config_free(qx, margin);
  const NearestPair nearest = checker.nearest(qx);
  s.clearance_m = nearest.distance;
  s.nearest = nearest.text;
  return s;
}

ReachReport reach(const RobotModel& model, const Eigen::Isometry3d& base, const Frame& tool,
                  const std::vector<Obstacle>& obstacles, const Eigen::Isometry3d& goal,
                  const ReachOptions& options) {
  const PandaIk ik(model, base, tool);
  ArmChecker checker(model, base, obstacles, options.checker);
  ReachReport report;
  report.margin = options.margin;
  for (const JointVector7& q : ik.solve(goal, options.ik)) {
    report.solutions.push_back(check_configuration(checker, q, options.margin));
    report.free_count += report.solutions.back().free;
  }
  std::stable_sort(report.solutions.begin(), report.solutions.end(),
                   [](const ReachSolution& a, const ReachSolution& b) {
                     if (a.free != b.free) return a.free;
                     return a.clearance_m > b.clearance_m;
                   });
  return report;
}

std::string ReachReport::verdict(const IkOptions& ik) const {
  char text[320];
  if (!reachable()) {
    std::snprintf(text, sizeof(text), "out of reach: no IK solution within the joint limits less %.3g rad",
                  ik.limit_margin);
  } else {
    const ReachSolution& best = solutions.front();
    const std::string pair = best.nearest.empty() ? "nothing near" : best.nearest;
    if (collision_free())
      std::snprintf(text, sizeof(text), "reachable: %d of %zu IK solutions free at margin %.4g m, best clearance %.4f m (%s)",
                    free_count, solutions.size(), margin, best.clearance_m, pair.c_str());
    else
      std::snprintf(text, sizeof(text), "every IK solution collides (%zu at margin %.4g m): the least blocked, %s at %.4f m",
                    solutions.size(), margin, pair.c_str(), best.clearance_m);
  }
  return text;
}

}  // namespace vsnet::planning
