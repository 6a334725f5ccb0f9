#pragma once
// Controller "qp_soft": the thesis's soft motion controller (eq. 3.1,
// 4.19-4.42). Every tick it solves, over z = [v; w; qdot],
//
//   min  z' Q z + q0' z
//   s.t. [I6, -J] z = 0,   qdot_min <= qdot <= qdot_max
//
// Q = diag(gamma I3, kappa I3, mu), q0 = [-2 gamma v_ref; -2 kappa w_ref;
// chi g], g the joint-limit term, and the box the intersection of the
// position, velocity, acceleration and jerk limits one tick ahead. When the
// box is empty or the QP has no solution it brakes within the acceleration
// and jerk limits instead (Degraded), and reports Failed when that persists.
//
// Whole-arm avoidance (`collision_avoidance: velocity_damper`, the default;
// beyond the thesis, issue 9): for each of the engine's link-obstacle pairs
// nearer than d_i, the velocity damper of Faverjon and Tournassoud as NEO
// uses it (Haviland and Corke, RA-L 2021),
//
//   -n' (J_p qdot - v_o) - delta <= xi (d - d_s) / (d_i - d_s),   delta >= 0,
//
// v_o the obstacle point's velocity as the net perceives it
// (ProximityPair::obstacle_velocity, 0 for static obstacles): an obstacle
// approaching the link at n' v_o tightens the bound by as much, so the
// link stops, or retreats, before the obstacle reaches d_s (NEO's d' with
// the obstacle's motion).
// with one slack delta shared by the rows and an exact penalty w (delta +
// delta^2) in the cost: delta stays 0 whenever the dampers can be met, so
// the QP is always feasible and never trades a damper for tracking.
// `collision_avoidance: none` is the thesis's QP, unchanged.
//
// Joint reference (issue 15): when the guidance gives q_ref and dq_ref (the
// joint_track guidance of a whole-arm plan), the cost also holds
// joint_weight |qdot - dq_ref - joint_gain (q_ref - q)|^2, so the arm
// follows the planned configurations, not only the tool; the dampers stay
// constraints, the reactive layer for what the plan did not know. Without a
// joint reference nothing changes.

#include <algorithm>
#include <string>

#include "vsnet/model/limit_shaping.h"
#include "vsnet/plugin/plugin_api.h"
#include "vsnet/qp/dense_qp.h"

namespace vsnet::plugins {

class QpSoft : public Controller {
 public:
  enum class JointTerm { Exponential, Quadratic, None };
  enum class KappaMode { Constant, SqrtProgress };
  enum class EpsilonMode { Limits, Thesis };
  enum class PositionBound { Thesis, Braking };
  enum class CollisionAvoidance { None, VelocityDamper };

  explicit QpSoft(const Params& params);
  void reset() override;
  ControlStatus update(const ControllerInput& input, ControllerOutput& out) override;
  /// The larger of d_i and d_i_planned with the dampers (pairs farther away
  /// get no row), 0 with `none`.
  double proximity_cutoff() const override {
    return collision_avoidance_ == CollisionAvoidance::VelocityDamper ? std::max(d_i_, d_i_planned_) : 0.0;
  }

 private:
  using Interval = CommandInterval;  // vsnet/model/limit_shaping.h
  // The QP's box on joint i's next command (may be empty).
  Interval box(const JointLimits& lim, double q, double prev, double prevprev, double dt) const;
  // The fall-back: towards rest as fast as the full acceleration and jerk
  // limits allow, inside the velocity limit.
  double brake(const JointLimits& lim, double prev, double prevprev, double dt) const;
  void resize(int n);
  // Fills the damper rows from the pairs nearer than d_i; the rest stay 0 <= 1.
  void fill_dampers(const std::vector<ProximityPair>& pairs, double d_i, double d_s);

  double gamma_, kappa_, kappa_min_, mu_;
  std::vector<double> mu_joints_;  // per joint, overrides mu_ when given
  double chi_, lambda_, c_, chi_off_fraction_;
  JointTerm joint_term_;
  KappaMode kappa_mode_;
  EpsilonMode epsilon_mode_;
  PositionBound position_bound_;
  double epsilon_;
  double position_margin_;  // [rad] kept from each position limit
  int failure_ticks_;       // consecutive braking ticks before Failed
  CollisionAvoidance collision_avoidance_;
  double d_i_, d_s_;        // [m] influence and stopping distances
  double d_i_planned_, d_s_planned_;  // [m] the same while tracking a joint reference
  double xi_;               // [-] damper gain (after them: the constructor's order)
  int max_pairs_;           // damper rows of the QP: the nearest pairs
  double slack_weight_;     // w of the slack's penalty w (delta + delta^2)
  double joint_weight_;     // [s^2/rad^2] rho of the joint reference term (issue 15)
  double joint_gain_;       // [1/s] its position feedback
  int active_pairs_ = 0;    // rows filled this tick
  Eigen::RowVectorXd row_;  // scratch: one damper row over qdot

  int n_ = -1;
  int brake_ticks_ = 0;
  qp::DenseQp qp_;
  qp::QpSolver solver_;
};

}  // namespace vsnet::plugins
