#pragma once
// What a run with moving obstacles adds to the control tick, in one place:
// the truth moved into the simulated world and the monitors, the net's
// (camera's) view refreshed, speed and separation monitoring, and the
// optional speed scale of the reference (ISO/TS 15066 SSM, sim/ssm.h).

#include <string>
#include <vector>

#include "vsnet/plugin/plugin_api.h"
#include "vsnet/runner/moving_world.h"
#include "vsnet/runner/result.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/sim/monitors.h"
#include "vsnet/sim/sim_world.h"
#include "vsnet/sim/ssm.h"

namespace vsnet {

class DynamicRun {
 public:
  DynamicRun(const Scenario& scenario, const RobotModel& model, const Eigen::Isometry3d& base,
             const std::vector<Obstacle>& obstacles);

  bool active() const { return world_.active(); }
  const MovingWorld& world() const { return world_; }
  /// The true poses at the last move_truth() (ObstaclePose per obstacle).
  const std::vector<ObstaclePose>& truth() const { return truth_; }

  /// The moving obstacles' names, in scenario order (the trace's columns).
  std::vector<std::string> moving_names() const;
  /// Their world poses at t (each primitive's `pose` as its keyframes move
  /// it), in the same order: the trace's obstacle columns.
  void true_poses(double t, std::vector<Eigen::Isometry3d>& out) const;

  /// Moves every moving obstacle to its true pose at t in `sim` and `clearance`.
  void move_truth(double t, SimWorld& sim, ClearanceMonitor& clearance);
  /// The net's view at t into `view` (WorldView's poses); true when it changed.
  bool sense(double t, std::vector<ObstaclePose>& view);

  /// The reference scale in [0, 1] for this tick (1 without speed_scaling):
  /// from the separation to the obstacles where the net sees them, less
  /// what a person may have walked since that frame was taken.
  /// `nearest`: each obstacle's nearest robot shape at these poses and
  /// exactly `view`, from a pass already made this tick (the dampers' or the
  /// clearance monitor's); null: SSM's own pass over every shape pair.
  double speed_scale(double t, const Poses& root_poses, const Eigen::VectorXd& dq,
                     const std::vector<ObstaclePose>& view,
                     const std::vector<ProximityQuery::ObstacleNearest>* nearest = nullptr);

  /// The monitors against the truth after a step at t: separations, SSM
  /// violations, time slowed or stopped (with the scale the tick used).
  /// `nearest`: each obstacle's nearest robot shape at these poses and the
  /// truth, from the clearance monitor's pass (ClearanceMonitor::track_movable):
  /// SSM computes no distance of its own.
  void monitor(double t, const Poses& root_poses, const Eigen::VectorXd& dq, double scale,
               const std::vector<ProximityQuery::ObstacleNearest>& nearest, DynamicWorldResult& out);

 private:
  MovingWorld world_;
  const std::vector<JointLimits>& limits_;
  const RobotModel& model_;
  SsmParams params_;
  SsmConfig config_;
  double dt_;
  std::vector<ObstaclePose> truth_;
  SeparationMonitor truth_separation_, net_separation_;
  double last_scale_ = 1.0;
  std::vector<int> open_episode_;  // per SeparationMonitor entry: index in ssm_violations, -1 none
};

}  // namespace vsnet
