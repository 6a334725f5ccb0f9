// The scenario checks that need the robot model; kept apart from loading so
// that `vsnet validate` can report file errors before any URDF is parsed.

#include "vsnet/model/robot_model.h"
#include "vsnet/common/format_double.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/scenario/yaml_reader.h"

namespace vsnet {

void check_against_robot(const Scenario& s, const RobotModel& robot) {
  using scenario_detail::index_path;
  const std::vector<double>& q = s.robot.initial_q;
  if (static_cast<int>(q.size()) != robot.dof())
    throw error_at(s, s.mark("robot.initial_q"), "robot.initial_q",
                   "expected " + std::to_string(robot.dof()) + " numbers (one per joint of " +
                       robot.name() + "), got " + std::to_string(q.size()));
  for (std::size_t i = 0; i < q.size(); ++i) {
    const JointLimits& l = robot.limits()[i];
    if (q[i] >= l.lower && q[i] <= l.upper) continue;
    const std::string path = index_path("robot.initial_q", i);
    throw error_at(s, s.mark(path), path,
                   "expected " + robot.joint_names()[i] + " within [" + format_double(l.lower) +
                       ", " + format_double(l.upper) + "] rad, got " + format_double(q[i]));
  }

  std::string links;
  for (const Link& link : robot.links()) {
    if (link.name == s.robot.tool.parent) return;
    links += (links.empty() ? "" : ", ") + link.name;
  }
  throw error_at(s, s.mark("robot.tool.parent"), "robot.tool.parent",
                 "expected a link of " + robot.name() + " (" + links + "), got \"" +
                     s.robot.tool.parent + "\"");
}

}  // namespace vsnet
