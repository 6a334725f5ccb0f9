#pragma once
// RRT-Connect in joint space (Kuffner and LaValle, ICRA 2000) on the
// whole-arm checker, then shortcutting.
//
// One tree grows from the start, one from every free goal configuration (a
// set of IK solutions, or one joint goal); each iteration extends one tree
// by at most `step_rad` towards a uniform sample within the joint limits and
// then pulls the other tree towards the new node until it connects or is
// blocked. Every edge is a straight joint segment that WorldQuery::motion_free
// certified at the margin (the engine's is ArmChecker's sound check,
// arm_world_query.h), so the path is as sound as that check.
//
// Deterministic: the sampler is a seeded std::mt19937_64 and the budget is a
// number of iterations, so the outcome depends on the inputs only, never on
// the machine's load; the wall-clock cap only guards against runaway inputs
// (a run that hits it says so).
//
// Simplification: a greedy pass (from each kept node, the farthest later node
// it sees directly), then random shortcuts between two points on the path.
// The final path's edges are re-checked with motion_free before it is
// returned.
//
// Part of the plugin SDK (plugin_api.h's kSdkHeaders): planner plugins run
// it on the WorldQuery the engine gives them.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_kind.h"

namespace vsnet {
class WorldQuery;  // plugin_api.h (which includes this header for its layout hash)
}

namespace vsnet::planning {

struct RrtOptions {
  double margin = 0.0;               // [m] clearance every configuration of the path keeps
  // [rad] longest extension (joint-space Euclidean): on the shelf benchmark 1.5
  // plans 1.3-2.3x faster than 0.6 (a long certified edge costs less than
  // its parts), paths within +5 / -10 % of the length
  double step_rad = 1.5;
  long long max_iterations = 20000;  // the budget: extensions of either tree
  double max_seconds = 30.0;         // [s] wall-clock cap (a guard, not the budget)
  unsigned long long seed = 1;
  double limit_margin = 0.0;         // [rad] samples keep this inside the joint limits
  // random shortcuts after the greedy pass: on the shelf benchmark 60 of them
  // shorten paths by 11-24 % at 3-7 times the planning time, so none by default
  int shortcut_attempts = 0;
};

struct RrtResult {
  enum class Status { Solved, StartInCollision, NoFreeGoal, IterationLimit, TimeLimit };
  Status status = Status::IterationLimit;
  std::vector<Eigen::VectorXd> path;  // start, ..., a goal configuration (Solved only)
  int goal_index = -1;                // which of the goals it reaches
  long long iterations = 0;
  double planning_seconds = 0.0;      // until the trees connected
  double total_seconds = 0.0;         // with simplification and the re-check
  double raw_length_rad = 0.0;        // joint-space length before / after simplification
  double length_rad = 0.0;
  std::string message;                // why it failed, e.g. "start in collision: panda_link5 / shelf_top"
};

VSNET_API const char* to_string(RrtResult::Status status);

class VSNET_API RrtConnect {
 public:
  /// `limits`: one per joint of the robot `world` answers for (the sampling
  /// box). `world` must outlive the planner.
  RrtConnect(const WorldQuery& world, const std::vector<JointLimits>& limits);

  RrtResult plan(const Eigen::VectorXd& start, const std::vector<Eigen::VectorXd>& goals,
                 const RrtOptions& options = {});

 private:
  struct Tree {
    std::vector<double> q;     // node-major, dof doubles per node
    std::vector<int> parent;   // -1 for a root
    std::vector<int> root;     // which goal a node descends from (the start tree: 0)
    int size() const { return static_cast<int>(parent.size()); }
  };
  enum class Extend { Trapped, Advanced, Reached };

  int nearest(const Tree& tree, const double* q) const;
  Extend extend(Tree& tree, const double* target, const RrtOptions& options);
  std::vector<Eigen::VectorXd> join(const Tree& start_tree, int a, const Tree& goal_tree, int b) const;
  void simplify(std::vector<Eigen::VectorXd>& path, const RrtOptions& options);

  const WorldQuery& world_;
  std::vector<JointLimits> limits_;
  int dof_;
  Eigen::VectorXd from_, to_, sample_;  // scratch: the queries take vectors, no allocation per call
};

/// Joint-space length [rad] of a path (sum of Euclidean edge lengths).
VSNET_API double path_length(const std::vector<Eigen::VectorXd>& path);

}  // namespace vsnet::planning
