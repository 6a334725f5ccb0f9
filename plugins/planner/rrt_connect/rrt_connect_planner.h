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

#include <string>
#include <vector>

#include "vsnet/planning/panda_ik.h"
#include "vsnet/planning/rrt_connect.h"
#include "vsnet/plugin/plugin_api.h"

namespace vsnet::plugins {

class RrtConnectPlanner : public Planner {
 public:
  explicit RrtConnectPlanner(const Params& params);
  PlanStatus plan(const PlannerInput& input, Path& out) override;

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
  // One RRT-Connect query from `start` to any of `goals`, appended to `path`
  // (without the start); false with `reason` set.
  bool connect(const PlannerInput& input, const Eigen::VectorXd& start, const std::vector<Eigen::VectorXd>& goals,
               double margin, std::vector<Eigen::VectorXd>& path, int& goal_index, std::string& reason);

  planning::RrtOptions rrt_;        // margin, step, budget, seed, shortcuts
  planning::IkOptions ik_;          // q7 samples, limit margin
  double goal_margin_;              // [m] the margin the goal configurations and the approach keep
  double approach_step_;            // [m] tool step of the straight approach
  int max_goals_;                   // IK goal configurations given to the planner
};

}  // namespace vsnet::plugins
