// Controller jacobian_transpose: dq = J^T [K_v v_ref; K_w w_ref] where no
// limit is near, the tool moves along the reference's direction on a
// well-conditioned Jacobian, and no limit is broken on random saturating
// inputs (judged by the engine's LimitMonitor).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/sim/monitors.h"

namespace vsnet {
namespace {

class JacobianTransposeTest : public ::testing::Test {
 protected:
  PluginRegistry registry_{{VSNET_BINARY_DIR "/plugins"}};
  PluginInstance<Controller> make(std::vector<std::pair<std::string, std::string>> params = {}) {
    return registry_.create_controller(
        "jacobian_transpose",
        registry_.make_params(PluginKind::Controller, "jacobian_transpose", params));
  }
};

TEST_F(JacobianTransposeTest, WithoutActiveLimitsItIsTheTransposeLaw) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  auto jt = make({{"gain_linear", "3"}, {"gain_angular", "0.5"}});
  for (int trial = 0; trial < 20; ++trial) {
    const Jacobian J = Jacobian::NullaryExpr(6, 7, [&] { return u(rng); });
    std::vector<JointLimits> limits(7);  // infinite
    RobotState state;
    state.q = Eigen::VectorXd::Zero(7);
    Reference ref;
    ref.v_ref = Eigen::Vector3d(u(rng), u(rng), u(rng));
    ref.w_ref = Eigen::Vector3d(u(rng), u(rng), u(rng));
    Eigen::VectorXd dq;
    ASSERT_EQ(jt->update({&state, &ref, &J, &limits, 1e-3}, dq), ControlStatus::Ok);
    Eigen::Matrix<double, 6, 1> x;
    x << 3 * ref.v_ref, 0.5 * ref.w_ref;
    EXPECT_TRUE(dq.isApprox(J.transpose() * x, 1e-12));
  }
}

TEST_F(JacobianTransposeTest, RespectsEveryLimitOnRandomProblems) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  auto jt = make({{"gain_linear", "50"}});
  const double dt = 1e-3;
  for (int trial = 0; trial < 30; ++trial) {
    Jacobian J = Jacobian::NullaryExpr(6, 7, [&] { return u(rng); });
    std::vector<JointLimits> limits(7);
    RobotState state;
    state.q.resize(7);
    for (int i = 0; i < 7; ++i) {
      auto& l = limits[i];
      l.lower = -1 - 2 * pos(rng);
      l.upper = 1 + 2 * pos(rng);
      l.velocity = 0.5 + 2 * pos(rng);
      l.acceleration = 5 + 15 * pos(rng);
      l.jerk = 1000 + 7000 * pos(rng);
      state.q[i] = trial % 3 == 0 ? l.upper - 1e-3 : l.lower + (l.upper - l.lower) * pos(rng);
    }
    state.dq_cmd_prev = state.dq_cmd_prevprev = Eigen::VectorXd::Zero(7);
    LimitMonitor monitor(limits, dt);
    Reference ref;
    for (int k = 0; k < 3000; ++k) {
      if (k % 500 == 0) {
        ref.v_ref = Eigen::Vector3d(u(rng), u(rng), u(rng));
        ref.w_ref = Eigen::Vector3d(u(rng), u(rng), u(rng));
      }
      Eigen::VectorXd dq;
      ASSERT_NE(jt->update({&state, &ref, &J, &limits, dt}, dq), ControlStatus::Failed);
      monitor.update(k * dt, state.q, dq);
      state.q += dq * dt;
      state.dq_cmd_prevprev = state.dq_cmd_prev;
      state.dq_cmd_prev = dq;
    }
    EXPECT_EQ(monitor.total(), 0) << "trial " << trial << ": " << monitor.first_violation_text();
  }
}

TEST_F(JacobianTransposeTest, BadInputFails) {
  auto jt = make();
  const Jacobian J = Jacobian::Identity(6, 7);
  std::vector<JointLimits> limits(7);
  RobotState state;
  state.q = Eigen::VectorXd::Zero(7);
  Reference ref;
  Eigen::VectorXd dq;
  ref.v_ref.x() = std::nan("");
  EXPECT_EQ(jt->update({&state, &ref, &J, &limits, 1e-3}, dq), ControlStatus::Failed);
  ref.v_ref.x() = 0;
  EXPECT_EQ(jt->update({&state, &ref, &J, &limits, 0.0}, dq), ControlStatus::Failed);
  EXPECT_EQ(jt->update({nullptr, &ref, &J, &limits, 1e-3}, dq), ControlStatus::Failed);
}

}  // namespace
}  // namespace vsnet
