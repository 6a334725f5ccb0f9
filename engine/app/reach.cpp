#include "vsnet/app/reach.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "vsnet/app/cli_args.h"
#include "vsnet/planning/reach.h"
#include "vsnet/runner/json_writer.h"
#include "vsnet/runner/setup.h"
#include "vsnet/runner/world_setup.h"
#include "vsnet/scenario/scenario.h"

namespace vsnet {
namespace {

// One goal to report on: a tool pose, or a joint goal (checked as it is).
struct ReachGoal {
  std::string what;  // "task 1", "--pose"
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  bool joint = false;
  planning::JointVector7 q = planning::JointVector7::Zero();
};

// The robot, the world and the goals `vsnet reach` checks.
struct ReachProblem {
  RobotModel model;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  Frame tool;
  std::vector<Obstacle> obstacles;
  bool ground = true;
  std::vector<ReachGoal> goals;
};

std::vector<double> parse_numbers(const std::string& text, std::size_t count, const std::string& option) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(value))
      throw UsageError("--" + option + " " + text + ": '" + item + "' is not a number");
    out.push_back(value);
    start = comma + 1;
  }
  if (out.size() != count)
    throw UsageError("--" + option + " " + text + ": expected " + std::to_string(count) + " comma-separated numbers");
  return out;
}

double parse_margin(const Args& args) {
  if (!args.has("margin")) return planning::ReachOptions{}.margin;
  const double m = parse_numbers(args.get("margin"), 1, "margin")[0];
  if (m < 0.0) throw UsageError("--margin " + args.get("margin") + ": expected a clearance >= 0 [m]");
  return m;
}

ReachProblem problem_of(const Args& args) {
  ReachProblem p{RobotModel::load_urdf(bundled_urdf_path()), Eigen::Isometry3d::Identity(), Frame{}, {}, true, {}};
  ToolConfig tool;
  if (!args.positional.empty()) {
    const Scenario scenario = load_scenario(args.positional[0], args.get("variant"), args.all("set"));
    p.model = load_robot(scenario);
    p.base = to_isometry(scenario.robot.base);
    p.obstacles = build_obstacles(scenario);
    p.ground = scenario.world.ground;
    tool = scenario.robot.tool;
    for (std::size_t k = 0; k < scenario.tasks.size(); ++k) {
      const TaskConfig& task = scenario.tasks[k];
      ReachGoal goal{"task " + std::to_string(k + 1), to_isometry(task.goal)};
      if (task.goal_kind == TaskConfig::GoalKind::Joints) {
        goal.joint = true;
        for (int i = 0; i < 7 && i < static_cast<int>(task.goal_q.size()); ++i) goal.q[i] = task.goal_q[i];
      }
      p.goals.push_back(goal);
    }
  }
  p.tool = Frame{p.model.link_index(tool.parent), to_isometry({tool.xyz, tool.rpy})};
  for (ReachGoal& goal : p.goals)  // a joint goal's tool pose, as the engine computes it
    if (goal.joint) goal.pose = p.base * p.model.frame_pose(p.model.forward_kinematics(Eigen::VectorXd(goal.q)), p.tool);
  if (args.has("pose")) {
    const std::vector<double> v = parse_numbers(args.get("pose"), 6, "pose");
    p.goals = {{"--pose", to_isometry({{v[0], v[1], v[2]}, {v[3], v[4], v[5]}})}};
  }
  if (p.goals.empty()) throw UsageError("reach needs a scenario with a task, or --pose X,Y,Z,ROLL,PITCH,YAW");
  return p;
}

std::string vector_text(const planning::JointVector7& q) {
  std::string s = "[";
  char item[32];
  for (int i = 0; i < 7; ++i) {
    std::snprintf(item, sizeof(item), "%s%.4f", i ? ", " : "", q[i]);
    s += item;
  }
  return s + "]";
}

void print_text(const ReachGoal& goal, const planning::ReachReport& report, const planning::IkOptions& ik,
                int rows) {
  const Eigen::Vector3d p = goal.pose.translation();
  std::printf("%s (%.3f, %.3f, %.3f)%s: %s\n", goal.what.c_str(), p.x(), p.y(), p.z(),
              goal.joint ? " [goal_q]" : "", report.verdict(ik).c_str());
  if (report.solutions.empty()) return;
  std::printf("  %3s  %-4s  %11s  %-32s %s\n", "#", "free", "clearance_m", "nearest", "q [rad]");
  const int shown = std::min<int>(rows, static_cast<int>(report.solutions.size()));
  for (int k = 0; k < shown; ++k) {
    const planning::ReachSolution& s = report.solutions[k];
    std::printf("  %3d  %-4s  %11.4f  %-32s %s\n", k + 1, s.free ? "yes" : "no", s.clearance_m,
                s.nearest.empty() ? "-" : s.nearest.c_str(), vector_text(s.q).c_str());
  }
  if (shown < static_cast<int>(report.solutions.size()))
    std::printf("  ... %zu more (--rows N)\n", report.solutions.size() - shown);
}

void write_json(JsonWriter& json, const ReachGoal& goal, const planning::ReachReport& report,
                const planning::IkOptions& ik) {
  const Eigen::Vector3d p = goal.pose.translation();
  json.begin_object().key("goal").value(goal.what).key("position").begin_array();
  for (int i = 0; i < 3; ++i) json.value(p[i]);
  json.end_array().key("joint_goal").value(goal.joint);
  json.key("reachable").value(report.reachable()).key("collision_free").value(report.collision_free());
  json.key("margin_m").value(report.margin).key("free_count").value(report.free_count);
  json.key("verdict").value(report.verdict(ik)).key("solutions").begin_array();
  for (const planning::ReachSolution& s : report.solutions) {
    json.begin_object().key("free").value(s.free).key("clearance_m").value(s.clearance_m);
    json.key("nearest").value(s.nearest).key("q").begin_array();
    for (int i = 0; i < 7; ++i) json.value(s.q[i]);
    json.end_array().end_object();
  }
  json.end_array().end_object();
}

}  // namespace

int reach_command(int argc, char** argv) {
  const Args args = parse_args(argc, argv, 2, {"variant", "set", "pose", "margin", "q7-samples", "rows", "plugin-path"},
                               {"json"});
  if (args.positional.size() > 1) throw UsageError("reach takes at most one scenario file");
  const ReachProblem problem = problem_of(args);
  planning::ReachOptions options;
  options.margin = parse_margin(args);
  options.ik.q7_samples = parse_positive_int(args, "q7-samples", options.ik.q7_samples);
  options.checker.ground = problem.ground;
  const int rows = parse_positive_int(args, "rows", 8);
  JsonWriter json;
  json.begin_array();
  bool all_free = true;
  for (const ReachGoal& goal : problem.goals) {
    planning::ReachReport report;
    try {
      if (goal.joint) {
        planning::ArmChecker checker(problem.model, problem.base, problem.obstacles, options.checker);
        report.margin = options.margin;
        report.solutions = {planning::check_configuration(checker, goal.q, options.margin)};
        report.free_count = report.solutions.front().free;
      } else {
        report = planning::reach(problem.model, problem.base, problem.tool, problem.obstacles, goal.pose, options);
      }
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("reach needs a Panda: ") + e.what());
    }
    all_free = all_free && report.collision_free();
    if (args.has("json"))
      write_json(json, goal, report, options.ik);
    else
      print_text(goal, report, options.ik, rows);
  }
  if (args.has("json")) std::printf("%s\n", json.end_array().str().c_str());
  return all_free ? 0 : 1;
}

}  // namespace vsnet

namespace vsnet {

const char* const kReachHelp =
    "usage: vsnet reach [SCENARIO.yaml] [--pose X,Y,Z,ROLL,PITCH,YAW] [--variant V] [--set KEY=VALUE]...\n"
    "                   [--margin M] [--q7-samples N] [--rows N] [--json]\n"
    "For each task goal of the scenario (or the --pose, world frame [m] and roll-pitch-yaw\n"
    "[rad], in the scenario's world or, without one, the bundled Panda with no obstacles):\n"
    "every IK solution of the tool pose (q7 swept over N values, default 32, within the\n"
    "joint limits less 0.02 rad), whether it is collision-free at margin M [m] (default\n"
    "0.002, rrt_connect's goal_margin; obstacles, the ground, the self-collision pairs),\n"
    "its nearest pair and that pair's exact distance, free solutions first, then by\n"
    "clearance. A joint goal (task.goal_q) is checked as it is. --rows: solutions listed\n"
    "per goal (default 8); --json: every solution as JSON.\n"
    "exit: 0 every goal has a collision-free solution, 1 some goal has none, 2 bad input\n";

}  // namespace vsnet
