#pragma once
// Replanning. Two kinds, both from where the robot is now with the tasks not
// yet reached:
//  - a front end's (the GUI, the Python module): after an edit of the world
//    or the pipeline, a new run at rest. A Simulation is never patched: the
//    caller builds a new one from the scenario made here (replan_start),
//    then asks whether its start is free;
//  - the net's own, during a run in a moving world (the scenario's `replan`
//    block): ReplanTrigger below decides when the current plan is blocked
//    or the arm held, and the running Simulation plans its current task
//    again from the measured state with the same planner and trajectory it
//    planned with, so the clock, the moving obstacles and the outputs go on.
//
//   ReplanStart next = replan_start(*sim, first_task, edited);
//   auto fresh = std::make_unique<Simulation>(next.scenario, registry);
//   check_replan_start(*fresh);  // throws ReplanError: start in collision
//   sim = std::move(fresh), first_task = next.first_task;

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "vsnet/plugin/plugin_api.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/world/obstacle.h"

namespace vsnet {

class Simulation;

/// A replan that cannot start: every task is reached, or the start pose is
/// in collision in the edited world. An invalid_argument (Python: ValueError)
/// because it is the request that is wrong, not the engine.
class ReplanError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct ReplanStart {
  /// `edited` with robot.initial_q = the running robot's q clamped into the
  /// joint limits (physics can leave q a hair outside one) and only the tasks
  /// from `first_task` on.
  Scenario scenario;
  /// Index into `edited.tasks` of the new run's first task.
  std::size_t first_task = 0;
};

/// What a replan does once every task is reached.
enum class AfterLastTask {
  Refuse,     // ReplanError (Python: nothing is left to run)
  RepeatLast  // the last task again, to its goal as edited (the GUI: the goal was just moved)
};

/// The scenario of a replan of `running`. `running_first_task` is the index
/// into `edited.tasks` of `running`'s task 0 (0 unless it is itself a
/// replan); `edited` holds every task, as the first run had them. Throws
/// ReplanError when every task is reached and `after_last` is Refuse.
ReplanStart replan_start(const Simulation& running, std::size_t running_first_task, const Scenario& edited,
                         AfterLastTask after_last = AfterLastTask::Refuse);

/// The reason a freshly built Simulation's start pose is in collision (exact
/// clearance of the robot's shapes to the obstacles <= 0), or "" when free.
std::string start_collision(const Simulation& fresh);

/// Throws ReplanError with start_collision()'s reason when it is not "".
void check_replan_start(const Simulation& fresh);

class ClearanceWorldQuery;

/// When a running net replans by itself (ReplanConfig, scenario.h): the
/// remaining plan blocked by a moving obstacle where the net sees it, or the
/// arm held, at most max_replans times, min_interval apart. Only the moving
/// obstacles count: the plan was made in the static world and stays free of
/// it. The Simulation asks at each tick and replans when told why.
class ReplanTrigger {
 public:
  /// `obstacles` as loaded, `moving` the indices of those that move.
  ReplanTrigger(const ReplanConfig& config, const RobotModel& model, const Eigen::Isometry3d& base,
                const std::vector<Obstacle>& obstacles, const std::vector<int>& moving);
  ~ReplanTrigger();

  bool enabled() const { return config_.when_blocked && !moving_.empty(); }
  /// Places the moving obstacles where the net sees them now (WorldView's poses).
  void see(const std::vector<ObstaclePose>& view);

  /// The timed joint reference that runs from now on (the trajectory's,
  /// after every build; null for none; kept by the caller). blocked() is
  /// asked at every camera frame, the reference changes only when a
  /// trajectory is built: its samples are taken once, at the first
  /// blocked() that needs them after this call.
  void follow(const JointReference* reference);

  /// Why the plan's rest is blocked in the net's view ("" when it is not):
  /// a joint path (path.joint_waypoints) from the edge nearest to q on is
  /// not certified at margin from the moving obstacles (whole arm), or the
  /// tool path (`curve` from s_star on, sampled every centimetre) comes
  /// within margin of one. Either only where it gets closer than the robot
  /// or tool is now (1 mm), so that a robot a damper keeps near an obstacle
  /// is not blocked by where it already is.
  /// The timed joint reference last follow()ed, when there is one, stands
  /// for the joint path: what runs, sampled every 10 ms, blended corners and all.
  std::string blocked(const Path& path, const Curve* curve, double s_star, const Eigen::Vector3d& tool,
                      const Eigen::VectorXd& q) const;

  /// Feeds one tick: the tool position, its distance to the goal, SSM's
  /// speed scale. Returns why the arm is held ("" while it is not): its
  /// tool within 1 cm for hold_time, 1 cm or more from the goal, not slowed.
  std::string held(double t, const Eigen::Vector3d& tool, double goal_distance, double speed_scale);

  /// Whether a replan may start at t: fewer than max_replans so far and
  /// min_interval since the last.
  bool may_replan(double t) const;
  /// Counts a replan (attempt) at t and restarts the held clock.
  void replanning(double t);

 private:
  const std::vector<Eigen::VectorXd>& reference_samples() const;
  std::string tool_path_blocked(const Curve& curve, double s_star, const Eigen::Vector3d& tool) const;
  // joints: the path's waypoints, or a reference's samples sample_dt [s] apart (0: waypoints)
  std::string joint_path_blocked(const std::vector<Eigen::VectorXd>& joints, const Eigen::VectorXd& q,
                                 double sample_dt) const;

  ReplanConfig config_;
  std::vector<int> moving_;
  std::vector<Obstacle> shapes_at_start_;  // the moving obstacles at t = 0
  std::vector<Obstacle> seen_;             // ... where the net sees them
  std::unique_ptr<ClearanceWorldQuery> arm_;  // whole-arm queries against them alone
  const JointReference* reference_ = nullptr;  // follow()'s
  // its samples, reference_dt_ [s] apart, once sampled
  mutable std::vector<Eigen::VectorXd> reference_samples_;
  mutable double reference_dt_ = 0.0;
  mutable bool sampled_ = false;
  long long replans_ = 0;
  double last_replan_ = -1e300;
  Eigen::Vector3d anchor_ = Eigen::Vector3d::Constant(1e300);  // [m] tool where the held clock started
  double anchor_t_ = 0.0;
};

}  // namespace vsnet
