#pragma once
// Guidance "joint_track": follows a trajectory's joint reference q(t) (the
// joint_profile trajectory) and hands the controller both forms of it: the
// joint reference (q_ref, dq_ref) and the tool twist that moves the arm
// along it, J(q) (dq_ref + k (q_ref - q)).
//
// The reference runs on its own clock, which slows when the arm lags: at a
// tracking error (largest joint) below `lag_start` it runs in real time, at
// `lag_stop` it stands, linearly in between, so the reference waits for an
// arm that the controller's whole-arm dampers hold back instead of running
// away from it (and the arm never cuts a corner of the certified path to
// catch up).

#include "vsnet/plugin/plugin_api.h"

namespace vsnet::plugins {

class JointTrack : public Guidance {
 public:
  explicit JointTrack(const Params& params);
  void reset() override { started_ = false, has_s_star_ = false; }
  GuidanceStatus update(const GuidanceInput& input, GuidanceOutput& out) override;

 private:
  double gain_;       // [1/s] k of the position feedback in the tool twist
  double lag_start_;  // [rad] the clock slows from this tracking error on
  double lag_stop_;   // [rad] and stands from this one
  bool started_ = false;
  double last_t_ = 0.0;  // [s] the previous call's simulated time
  double clock_ = 0.0;   // [s] the reference's own time
  bool has_s_star_ = false;
  double s_star_ = 0.0;  // [m] the tool's closest curve point: the next search's hint
  Eigen::VectorXd q_, dq_, ddq_, dq_des_;  // scratch
  Poses poses_;
  Jacobian J_;
};

}  // namespace vsnet::plugins
