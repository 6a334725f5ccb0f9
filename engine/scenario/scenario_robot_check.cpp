// The scenario checks that need the robot model; kept apart from loading so
// that `vsnet validate` can report file errors before any URDF is parsed.

#include "vsnet/model/robot_model.h"
#include "vsnet/common/format_double.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/scenario/yaml_reader.h"

namespace vsnet {

namespace {

// One number per joint, each within its position limits; `key` names it in errors.
void check_joint_positions(const Scenario& s, const RobotModel& robot, const std::vector<double>& q,
                           const std::string& key) {
  using scenario_detail::index_path;
  if (static_cast<int>(q.size()) != robot.dof())
    throw error_at(s, s.mark(key), key,
                   "expected " + std::to_string(robot.dof()) + " numbers (one per joint of " +
                       robot.name() + "), got " + std::to_string(q.size()));
  for (std::size_t i = 0; i < q.size(); ++i) {
    const JointLimits& l = robot.limits()[i];
    if (q[i] >= l.lower && q[i] <= l.upper) continue;
    const std::string path = index_path(key, i);
    throw error_at(s, s.mark(path), path,
                   "expected " + robot.joint_names()[i] + " within [" + format_double(l.lower) +
                       ", " + format_double(l.upper) + "] rad, got " + format_double(q[i]));
  }
}

}  // namespace

void check_against_robot(const Scenario& s, const RobotModel& robot) {
  check_joint_positions(s, robot, s.robot.initial_q, "robot.initial_q");
  // a scenario with a single `task:` names it so (its marks are under "task")
  const bool one = s.marks.count("task") > 0;
  for (std::size_t t = 0; t < s.tasks.size(); ++t)
    if (s.tasks[t].goal_kind == TaskConfig::GoalKind::Joints)
      check_joint_positions(s, robot, s.tasks[t].goal_q,
                            (one ? std::string("task") : scenario_detail::index_path("tasks", t)) + ".goal_q");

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
