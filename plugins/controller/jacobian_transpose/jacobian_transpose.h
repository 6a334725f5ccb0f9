#pragma once
// Controller "jacobian_transpose": the classic Jacobian-transpose law
// (thesis eq. 1.5), dq = K J^T [v_ref; w_ref], the floor the other
// controllers are compared against; then shaped per joint into the
// velocity, acceleration, jerk and braking-aware position limits.

#include "vsnet/plugin/plugin_api.h"

namespace vsnet::plugins {

class JacobianTranspose : public Controller {
 public:
  explicit JacobianTranspose(const Params& params);
  void reset() override {}  // stateless: the previous commands come in RobotState
  ControlStatus update(const ControllerInput& input, ControllerOutput& out) override;

 private:
  double gain_linear_;      // K on the linear rows [rad/m^2: (rad/s) per (m/s) per m of J]
  double gain_angular_;     // K on the angular rows
  double margin_;           // fraction of the velocity, acceleration and jerk limits used
  double position_margin_;  // [rad] kept from each position limit
};

}  // namespace vsnet::plugins
