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

#include <string>

#include "vsnet/plugin/plugin_api.h"
#include "vsnet/qp/dense_qp.h"

namespace vsnet::plugins {

class QpSoft : public Controller {
 public:
  enum class JointTerm { Exponential, Quadratic, None };
  enum class KappaMode { Constant, SqrtProgress };
  enum class EpsilonMode { Limits, Thesis };
  enum class PositionBound { Thesis, Braking };

  explicit QpSoft(const Params& params);
  void reset() override;
  ControlStatus update(const ControllerInput& input, Eigen::VectorXd& dq_cmd) override;

 private:
  struct Interval {
    double lo, hi;
    bool empty() const { return lo > hi; }
    double clamp(double v) const { return v < lo ? lo : (v > hi ? hi : v); }
  };
  // The QP's box on joint i's next command (may be empty).
  Interval box(const JointLimits& lim, double q, double prev, double prevprev, double dt) const;
  // The fall-back: towards rest as fast as the full acceleration and jerk
  // limits allow, inside the velocity limit.
  double brake(const JointLimits& lim, double prev, double prevprev, double dt) const;
  void resize(int n);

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

  int n_ = -1;
  int brake_ticks_ = 0;
  qp::DenseQp qp_;
  qp::QpSolver solver_;
};

}  // namespace vsnet::plugins
