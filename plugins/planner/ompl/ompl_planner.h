#pragma once
// Planner "ompl": whole-arm planning in joint space with OMPL's geometric
// planners (Debian's libompl-dev) on vsnet's checker. Everything around the
// query is rrt_connect's (the class it derives from): the goal pose becomes
// collision-free IK configurations (the SDK's Panda IK, q7 swept), via
// points are legs, an approach written in the scenario ends in a straight
// certified tool motion, the margin shrinks towards goal_margin where an end
// is nearer. Only the query from the start to the goal configurations is
// OMPL's: a RealVectorStateSpace within the joint limits, the engine's
// WorldQuery as the state validity checker (config_free) and as the motion
// validator (motion_free: the sound whole-arm check, not OMPL's sampling at
// a resolution), the goal configurations as GoalStates, the planner chosen
// by name, OMPL's path simplifier, and every returned edge re-checked with
// motion_free. See README.md.

#include <string>
#include <vector>

#include "../rrt_connect/rrt_connect_planner.h"

namespace vsnet::plugins {

class OmplPlanner : public RrtConnectPlanner {
 public:
  explicit OmplPlanner(const Params& params);

 protected:
  bool connect(const PlannerInput& input, const Eigen::VectorXd& start, const std::vector<Eigen::VectorXd>& goals,
               double margin, std::vector<Eigen::VectorXd>& path, int& goal_index, std::string& reason) override;

 private:
  std::string planner_;            // OMPL geometric planner, by its class name
  bool simplify_;                  // OMPL's reduceVertices + shortcutPath
  bool first_solution_;            // stop at the first exact solution (asymptotically optimal planners too)
  double goal_tolerance_rad_;      // a path ending this near a goal configuration is joined to it straight
};

}  // namespace vsnet::plugins
