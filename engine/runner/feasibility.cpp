#include "vsnet/runner/feasibility.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

#include "vsnet/common/format_double.h"
#include "vsnet/planning/panda_ik.h"
#include "vsnet/runner/configuration_check.h"
#include "vsnet/runner/setup.h"
#include "vsnet/runner/world_setup.h"

namespace vsnet {
namespace {

// "panda_link0 / pallet penetrating 72.0 mm, ..." (at most three pairs)
std::string pairs_text(const std::vector<Contact>& contacts) {
  std::string text;
  for (std::size_t i = 0; i < contacts.size() && i < 3; ++i) {
    char depth[64];
    std::snprintf(depth, sizeof depth, " penetrating %.1f mm", 1e3 * contacts[i].depth);
    text += (i ? ", " : "") + contacts[i].link + " / " + contacts[i].obstacle + depth;
  }
  if (contacts.size() > 3) text += " and " + std::to_string(contacts.size() - 3) + " more";
  return text;
}

// The contacts a goal configuration keeps: every one but those with moving obstacles.
std::vector<Contact> static_contacts(ConfigurationCheck& verdict, const Eigen::VectorXd& q) {
  std::vector<Contact> kept;
  for (const Contact& c : verdict.contacts(q, 0.0))
    if (!verdict.with_moving_obstacle(c)) kept.push_back(c);
  return kept;
}

double deepest(const std::vector<Contact>& contacts) {
  double depth = 0.0;
  for (const Contact& c : contacts) depth = std::max(depth, c.depth);
  return depth;
}

// "task" for a file with `task:`, "tasks[k]" for one with `tasks:`.
std::string task_key(const Scenario& scenario, std::size_t k) {
  return scenario.marks.count("tasks") ? "tasks[" + std::to_string(k) + "]" : std::string("task");
}

void check_start(const Scenario& scenario, const RobotModel& model, ConfigurationCheck& verdict) {
  const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(
      scenario.robot.initial_q.data(), static_cast<Eigen::Index>(scenario.robot.initial_q.size()));
  if (q0.size() != model.dof()) return;  // check_against_robot refused it already
  const std::vector<Contact>& contacts = verdict.contacts(q0, 0.0);
  if (contacts.empty()) return;
  throw error_at(scenario, scenario.mark("robot.initial_q"), "robot.initial_q",
                 "expected a start configuration free of contact, got " + pairs_text(contacts) +
                     " (a run would end in a collision at its first tick)");
}

void check_joint_goal(const Scenario& scenario, std::size_t k, ConfigurationCheck& verdict) {
  const TaskConfig& task = scenario.tasks[k];
  const Eigen::VectorXd goal = Eigen::Map<const Eigen::VectorXd>(task.goal_q.data(),
                                                                 static_cast<Eigen::Index>(task.goal_q.size()));
  const std::vector<Contact> contacts = static_contacts(verdict, goal);
  if (contacts.empty()) return;
  const std::string key = task_key(scenario, k) + ".goal_q";
  throw error_at(scenario, scenario.mark(key), key,
                 "expected a goal configuration free of contact, got " + pairs_text(contacts));
}

// The goal pose: some IK solution within the joint limits, and one of them free of contact.
void check_pose_goal(const Scenario& scenario, std::size_t k, const planning::PandaIk& ik,
                     ConfigurationCheck& verdict) {
  const TaskConfig& task = scenario.tasks[k];
  planning::IkOptions options;
  options.q7_samples = kFeasibilityQ7Samples;
  options.limit_margin = 0.0;
  const std::vector<planning::JointVector7> solutions = ik.solve(to_isometry(task.goal), options);
  const std::string key = task_key(scenario, k) + ".goal";
  const Vec3& p = task.goal.xyz;
  const std::string where = "(" + format_double(p[0]) + ", " + format_double(p[1]) + ", " + format_double(p[2]) + ")";
  if (solutions.empty())
    throw error_at(scenario, scenario.mark(key), key,
                   "expected a tool pose within the arm's reach, got " + where +
                       " with this orientation: no inverse kinematics solution within the joint limits");
  std::vector<Contact> least;  // the contacts of the least deep solution
  double least_depth = std::numeric_limits<double>::infinity();
  for (const planning::JointVector7& q : solutions) {
    const Eigen::VectorXd config = q;
    std::vector<Contact> contacts = static_contacts(verdict, config);
    if (contacts.empty()) return;
    if (const double depth = deepest(contacts); depth < least_depth) least_depth = depth, least = std::move(contacts);
  }
  throw error_at(scenario, scenario.mark(key), key,
                 "expected a goal the arm can reach without contact, got " + where + ": every one of " +
                     std::to_string(solutions.size()) + " inverse kinematics solutions has a contact (the least deep: " +
                     pairs_text(least) + ")");
}

}  // namespace

void check_feasible(const Scenario& scenario) {
  const RobotModel model = load_robot(scenario);
  const std::vector<Obstacle> obstacles = build_obstacles(scenario);
  ConfigurationCheck verdict(scenario, model, obstacles);
  check_start(scenario, model, verdict);
  std::unique_ptr<planning::PandaIk> ik;
  try {
    const Frame tool{model.link_index(scenario.robot.tool.parent),
                     to_isometry({scenario.robot.tool.xyz, scenario.robot.tool.rpy})};
    ik = std::make_unique<planning::PandaIk>(model, to_isometry(scenario.robot.base), tool);
  } catch (const std::invalid_argument&) {
    ik.reset();  // not a Panda's chain: no analytic IK to judge reach by
  }
  for (std::size_t k = 0; k < scenario.tasks.size(); ++k) {
    if (scenario.tasks[k].goal_kind == TaskConfig::GoalKind::Joints) {
      check_joint_goal(scenario, k, verdict);
    } else if (ik) {
      check_pose_goal(scenario, k, *ik, verdict);
    }
  }
}

}  // namespace vsnet
