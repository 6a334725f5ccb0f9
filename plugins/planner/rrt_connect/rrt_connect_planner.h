#pragma once
// Planner "rrt_connect": whole-arm motion planning in joint space. The goal
// pose becomes a set of collision-free configurations (the Panda's analytic
// IK, q7 swept), RRT-Connect joins the start to one of them on edges the
// engine's WorldQuery certified free, shortcutting shortens the result, and
// the Path carries the joint waypoints. Via points are tool positions
// reached in order (with the goal's orientation); an approach (distance > 0)
// plans to a configuration at A and then moves the tool straight from A into
// the goal, every step an IK solution on the same branch and every edge
// certified. See README.md for the parameters and the failure reasons.
//
// The goal-set, via-point, approach and margin logic is shared: the `ompl`
// planner (plugins/planner/ompl) derives from this class and replaces only
// connect(), the query from a start to the goal configurations (its sources
// compile this file too; the entry point is in rrt_connect_plugin.cpp).

#include <string>
#include <vector>

#include "vsnet/planning/panda_ik.h"
#include "vsnet/planning/rrt_connect.h"
#include "vsnet/plugin/plugin_api.h"

namespace vsnet::plugins {

// The parameters of rrt_connect, which the `ompl` planner declares too (the
// constructor reads every one of them).
inline constexpr ParamSpec kRrtConnectParams[] = {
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

class RrtConnectPlanner : public Planner {
 public:
  explicit RrtConnectPlanner(const Params& params);
  PlanStatus plan(const PlannerInput& input, Path& out) override;

 protected:
  // One query from `start` to any of `goals` (each free at `margin`),
  // appended to `path` (without the start), `goal_index` the goal reached;
  // false with `reason` set. Every edge must be certified by
  // WorldQuery::motion_free at `margin`.
  virtual bool connect(const PlannerInput& input, const Eigen::VectorXd& start,
                       const std::vector<Eigen::VectorXd>& goals, double margin, std::vector<Eigen::VectorXd>& path,
                       int& goal_index, std::string& reason);

  planning::RrtOptions rrt_;        // margin, step, budget, seed, shortcuts

 private:
  // One leg from path.back() to a configuration at `target` (then, with
  // `approach`, straight into the task's goal), appended to `path`; false
  // with `reason` set. `what` names the target in reasons; `joint_goal`
  // (the task's goal_q) replaces the IK solutions of the target.
  bool plan_leg(const PlannerInput& input, const planning::PandaIk& ik, const Eigen::Isometry3d& target,
                const std::string& what, bool approach, std::vector<Eigen::VectorXd>& path, std::string& reason,
                const Eigen::VectorXd* joint_goal = nullptr);
  // The IK solutions free at `margin`, nearest to `from` first, at most
  // max_goals; empty with `reason` naming what blocks the least blocked one.
  std::vector<Eigen::VectorXd> free_configurations(const WorldQuery& world,
                                                   const std::vector<Eigen::VectorXd>& solutions,
                                                   const Eigen::VectorXd& from, double margin,
                                                   const std::string& what, std::string& reason) const;
  // The margins tried, largest first: margin, halved down to goal_margin.
  std::vector<double> margins() const;
  // The straight tool motion from the configuration qa (tool at a) to the
  // pose `goal`: IK steps on qa's branch; empty when it cannot be certified.
  std::vector<Eigen::VectorXd> straight_tool_motion(const planning::PandaIk& ik, const WorldQuery& world,
                                                    const Eigen::VectorXd& qa, const Eigen::Isometry3d& goal) const;
  planning::IkOptions ik_;          // q7 samples, limit margin
  double goal_margin_;              // [m] the margin the goal configurations and the approach keep
  double approach_step_;            // [m] tool step of the straight approach
  int max_goals_;                   // IK goal configurations given to the planner
};

}  // namespace vsnet::plugins
