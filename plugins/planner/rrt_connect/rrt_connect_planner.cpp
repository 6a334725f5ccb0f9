#include "rrt_connect_planner.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr ParamSpec kParams[] = {
    {.name = "margin", .type = ParamType::Number, .default_value = "0.01", .unit = "m", .min = 0.0, .max = 0.2,
     .doc = "clearance every configuration of the path keeps (lowered towards goal_margin when the start or the "
            "goal is nearer)"},
    {.name = "goal_margin", .type = ParamType::Number, .default_value = "0.002", .unit = "m", .min = 0.0,
     .max = 0.2, .doc = "the least clearance: goal configurations, the approach, a start near an obstacle"},
    {.name = "step", .type = ParamType::Number, .default_value = "1.5", .unit = "rad", .min = 0.01, .max = 10.0,
     .doc = "longest RRT extension (joint-space Euclidean)"},
    {.name = "max_iterations", .type = ParamType::Integer, .default_value = "20000", .unit = "", .min = 1,
     .max = 1e8, .doc = "the planning budget per leg: extensions of either tree (deterministic)"},
    {.name = "max_seconds", .type = ParamType::Number, .default_value = "10", .unit = "s", .min = 0.001,
     .max = 3600.0, .doc = "wall-clock cap per leg, a guard against runaway inputs (not the budget)"},
    {.name = "seed", .type = ParamType::Integer, .default_value = "1", .unit = "", .min = 0, .max = 2147483647,
     .doc = "the sampler's seed: the same seed, the same path"},
    {.name = "shortcut_attempts", .type = ParamType::Integer, .default_value = "20", .unit = "", .min = 0,
     .max = 100000, .doc = "random shortcuts after the greedy simplification"},
    {.name = "q7_samples", .type = ParamType::Integer, .default_value = "32", .unit = "", .min = 1, .max = 4096,
     .doc = "values of the free joint q7 the IK sweeps for goal configurations"},
    {.name = "ik_limit_margin", .type = ParamType::Number, .default_value = "0.02", .unit = "rad", .min = 0.0,
     .max = 0.5, .doc = "goal configurations keep this far inside every joint limit"},
    {.name = "max_goals", .type = ParamType::Integer, .default_value = "32", .unit = "", .min = 1, .max = 4096,
     .doc = "free IK configurations (nearest to the start first) the RRT may reach"},
    {.name = "approach_step", .type = ParamType::Number, .default_value = "0.01", .unit = "m", .min = 1e-4,
     .max = 0.1, .doc = "tool step of the straight approach A -> goal (an IK solution per step)"},
};

// [rad] the most any joint may move between two steps of the straight
// approach: more means the IK jumped to another branch.
constexpr double kBranchJump = 0.25;

Eigen::Isometry3d with_position(const Eigen::Isometry3d& pose, const Eigen::Vector3d& position) {
  Eigen::Isometry3d out = pose;
  out.translation() = position;
  return out;
}

std::string point_text(const Eigen::Vector3d& p) {
  char text[96];
  std::snprintf(text, sizeof(text), "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
  return text;
}

}  // namespace

RrtConnectPlanner::RrtConnectPlanner(const Params& params)
    : goal_margin_(params.number("goal_margin")),
      approach_step_(params.number("approach_step")),
      max_goals_(params.integer("max_goals")) {
  rrt_.margin = params.number("margin");
  rrt_.step_rad = params.number("step");
  rrt_.max_iterations = params.integer("max_iterations");
  rrt_.max_seconds = params.number("max_seconds");
  rrt_.seed = static_cast<unsigned long long>(params.integer("seed"));
  rrt_.shortcut_attempts = params.integer("shortcut_attempts");
  ik_.q7_samples = params.integer("q7_samples");
  ik_.limit_margin = params.number("ik_limit_margin");
  if (goal_margin_ > rrt_.margin) throw std::invalid_argument("goal_margin must not exceed margin");
}

std::vector<double> RrtConnectPlanner::margins() const {
  std::vector<double> out;
  for (double m = rrt_.margin; m > goal_margin_ && out.size() < 3; m *= 0.5) out.push_back(m);
  out.push_back(goal_margin_);
  return out;
}

std::vector<Eigen::VectorXd> RrtConnectPlanner::free_configurations(const WorldQuery& world,
                                                                    const std::vector<Eigen::VectorXd>& solutions,
                                                                    const Eigen::VectorXd& from, double margin,
                                                                    const std::string& what,
                                                                    std::string& reason) const {
  std::vector<Eigen::VectorXd> free;
  const Eigen::VectorXd* least_blocked = nullptr;
  double best_clearance = -kInf;
  for (const Eigen::VectorXd& q : solutions) {
    if (world.config_free(q, margin)) {
      free.push_back(q);
    } else if (const double c = world.clearance(q); least_blocked == nullptr || c > best_clearance) {
      best_clearance = c, least_blocked = &q;
    }
  }
  if (free.empty()) {
    reason = "every IK solution collides: " + world.closest_pair(*least_blocked) + " (" +
             std::to_string(solutions.size()) + " solutions of the " + what + " pose, margin " +
             std::to_string(margin) + " m)";
    return {};
  }
  std::stable_sort(free.begin(), free.end(), [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return (a - from).squaredNorm() < (b - from).squaredNorm();
  });
  if (static_cast<int>(free.size()) > max_goals_) free.resize(max_goals_);
  return free;
}

std::vector<Eigen::VectorXd> RrtConnectPlanner::straight_tool_motion(const planning::PandaIk& ik,
                                                                     const WorldQuery& world,
                                                                     const Eigen::VectorXd& qa,
                                                                     const Eigen::Isometry3d& goal) const {
  planning::JointVector7 previous = qa.head<7>();
  const Eigen::Vector3d a = ik.forward(previous).translation(), b = goal.translation();
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / approach_step_ - 1e-9)));
  std::vector<Eigen::VectorXd> motion;
  std::vector<planning::JointVector7> candidates;
  for (int k = 1; k <= steps; ++k) {
    const Eigen::Vector3d p = k == steps ? b : Eigen::Vector3d(a + (b - a) * (static_cast<double>(k) / steps));
    candidates.clear();
    // q7 held: the branch the IK continues is the one of qa
    ik.solve_with_q7(with_position(goal, p), previous[6], ik_, candidates);
    const planning::JointVector7* next = nullptr;
    for (const planning::JointVector7& c : candidates)
      if (next == nullptr || (c - previous).squaredNorm() < (*next - previous).squaredNorm()) next = &c;
    if (next == nullptr || (*next - previous).cwiseAbs().maxCoeff() > kBranchJump) return {};
    const Eigen::VectorXd from = previous, to = *next;
    if (!world.motion_free(from, to, goal_margin_)) return {};
    motion.push_back(to);
    previous = *next;
  }
  return motion;
}

bool RrtConnectPlanner::connect(const PlannerInput& input, const Eigen::VectorXd& start,
                                const std::vector<Eigen::VectorXd>& goals, double margin,
                                std::vector<Eigen::VectorXd>& path, int& goal_index, std::string& reason) {
  planning::RrtConnect rrt(input.world.query, input.robot.model.limits());
  planning::RrtOptions options = rrt_;
  options.margin = margin;
  options.seed = rrt_.seed + path.size();  // deterministic, and each leg its own stream
  const planning::RrtResult result = rrt.plan(start, goals, options);
  if (result.status != planning::RrtResult::Status::Solved) {
    reason = result.message;
    return false;
  }
  path.insert(path.end(), result.path.begin() + 1, result.path.end());
  goal_index = result.goal_index;
  return true;
}

bool RrtConnectPlanner::plan_leg(const PlannerInput& input, const planning::PandaIk& ik,
                                 const Eigen::Isometry3d& target, const std::string& what, bool approach,
                                 std::vector<Eigen::VectorXd>& path, std::string& reason,
                                 const Eigen::VectorXd* joint_goal) {
  const WorldQuery& world = input.world.query;
  std::vector<Eigen::VectorXd> solutions;
  if (joint_goal != nullptr) {
    solutions.push_back(*joint_goal);  // the task's goal_q: the one goal configuration
  } else {
    const std::vector<planning::JointVector7> solved = ik.solve(target, ik_);
    if (solved.empty()) {
      reason = what + " pose out of reach: no IK solution for " + point_text(target.translation()) +
               " within the joint limits less " + std::to_string(ik_.limit_margin) + " rad";
      return false;
    }
    solutions.assign(solved.begin(), solved.end());
  }
  const Eigen::VectorXd start = path.back();
  // the largest margin the start and some goal configuration keep (a goal
  // among shelf boards or cage bars may have only millimetres)
  for (const double margin : margins()) {
    if (!world.config_free(start, margin)) {
      reason = "the start is nearer than " + std::to_string(margin) + " m: " + world.closest_pair(start);
      continue;
    }
    std::vector<Eigen::VectorXd> goals = free_configurations(world, solutions, start, margin, what, reason);
    if (goals.empty() && joint_goal != nullptr)
      reason = "the goal configuration (goal_q) collides: " + world.closest_pair(*joint_goal);
    std::vector<std::vector<Eigen::VectorXd>> approaches;
    if (approach) {  // keep the configurations at A from which the tool moves straight into the goal
      std::vector<Eigen::VectorXd> kept;
      for (const Eigen::VectorXd& qa : goals) {
        std::vector<Eigen::VectorXd> motion = straight_tool_motion(ik, world, qa, input.task.goal);
        if (motion.empty()) continue;
        kept.push_back(qa);
        approaches.push_back(std::move(motion));
      }
      if (kept.empty() && !goals.empty())
        reason = "no straight approach from A into the goal is certified free at goal_margin " +
                 std::to_string(goal_margin_) + " m on any of " + std::to_string(goals.size()) +
                 " configurations at A";
      goals = std::move(kept);
    }
    if (goals.empty()) continue;
    int reached = -1;
    if (!connect(input, start, goals, margin, path, reached, reason)) {
      reason = what + ": " + reason;
      return false;
    }
    if (approach) path.insert(path.end(), approaches[reached].begin(), approaches[reached].end());
    return true;
  }
  return false;
}

PlanStatus RrtConnectPlanner::plan(const PlannerInput& input, Path& out) {
  const TaskSpec& task = input.task;
  const WorldQuery& world = input.world.query;
  std::unique_ptr<planning::PandaIk> ik;
  try {
    ik = std::make_unique<planning::PandaIk>(input.robot.model, input.robot.base, input.robot.tool);
  } catch (const std::invalid_argument& e) {
    out.reason = std::string("rrt_connect plans for the Panda only: ") + e.what();
    return PlanStatus::InvalidInput;
  }
  const double approach_norm = task.approach_direction.norm();
  if (task.approach_distance < 0.0 || (task.approach_distance > 0.0 && !(approach_norm > 1e-9))) {
    out.reason = task.approach_distance < 0.0 ? "a negative approach distance"
                                              : "zero approach direction with a positive approach distance";
    return PlanStatus::InvalidInput;
  }
  if (!world.config_free(input.start_q, 0.0)) {
    out.reason = "start in collision: " + world.closest_pair(input.start_q);
    return PlanStatus::NoPath;
  }
  // via points first (the goal's orientation), one leg each
  std::vector<Eigen::VectorXd> path{input.start_q};
  for (std::size_t k = 0; k < task.via.size(); ++k)
    if (!plan_leg(input, *ik, with_position(task.goal, task.via[k]), "via point " + std::to_string(k + 1), false,
                  path, out.reason))
      return PlanStatus::NoPath;
  // then the goal: through the written approach point A; where the arm
  // cannot be at A (the tool point's clearance says nothing of the arm's)
  // or move straight from it, A moves halfway in, twice, then the goal is
  // planned to directly; the first reason is the one reported
  // none invented; a joint goal (goal_q) is planned to directly
  const bool approach = task.approach_given && task.approach_distance > 0.0 && task.goal_q.size() == 0;
  const Eigen::VectorXd* joint_goal = task.goal_q.size() > 0 ? &task.goal_q : nullptr;
  std::string first_reason;
  for (const double fraction : {1.0, 0.5, 0.25, 0.0}) {
    if (!approach && fraction > 0.0) continue;
    const double distance = fraction * task.approach_distance;
    const Eigen::Isometry3d target =
        distance > 0.0 ? with_position(task.goal, task.goal.translation() - distance * task.approach_direction / approach_norm)
                       : task.goal;
    std::string reason;
    if (plan_leg(input, *ik, target, distance > 0.0 ? "approach point" : "goal", distance > 0.0, path, reason,
                 distance > 0.0 ? nullptr : joint_goal)) {
      first_reason.clear();
      break;
    }
    if (first_reason.empty()) first_reason = reason;
  }
  if (!first_reason.empty()) {
    out.reason = first_reason;
    return PlanStatus::NoPath;
  }
  out.joint_waypoints = std::move(path);
  out.goal_orientation = Eigen::Quaterniond(task.goal.rotation()).normalized();
  return PlanStatus::Ok;
}

VSNET_DEFINE_PLUGIN(RrtConnectPlanner, "rrt_connect", "1.0.0",
    "whole-arm joint-space RRT-Connect to collision-free IK goals, shortcut; joint-space path", kParams)

}  // namespace vsnet::plugins
