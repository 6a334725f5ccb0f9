#pragma once
// Controller "dls": damped-least-squares resolved-rate control,
//   dq = J^T (J J^T + lambda^2 I)^-1 [v_ref; w_ref],
// then shaped to the joint velocity, acceleration, jerk and position limits.

#include "vsnet/plugin/plugin_api.h"

namespace vsnet::plugins {

class Dls : public Controller {
 public:
  explicit Dls(const Params& params);
  void reset() override {}  // stateless: the previous commands come in RobotState
  ControlStatus update(const ControllerInput& input, ControllerOutput& out) override;

 private:
  // damping, in the units of J's singular values: trades tracking for
  // bounded joint speed near singularities
  double lambda_;
  double margin_;           // fraction of the velocity, acceleration and jerk limits used
  double position_margin_;  // [rad] kept from each position limit
};

}  // namespace vsnet::plugins
