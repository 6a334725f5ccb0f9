// Controller dls: the damped least-squares solution, and every joint limit
// held on random problems, including ones driven into the position limits.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "stage_harness.h"

#include "vsnet/plugin/plugin_registry.h"

namespace vsnet {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

class DlsTest : public ::testing::Test {
 protected:
  PluginRegistry registry_{{VSNET_BINARY_DIR "/plugins"}};

  PluginInstance<Controller> make(std::vector<std::pair<std::string, std::string>> params = {}) {
    return registry_.create_controller("dls",
                                       registry_.make_params(PluginKind::Controller, "dls", params));
  }
};

TEST_F(DlsTest, WithoutActiveLimitsItIsTheDampedLeastSquaresSolution) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  auto dls = make({{"lambda", "0.1"}});
  for (int trial = 0; trial < 20; ++trial) {
    const Jacobian J = Jacobian::NullaryExpr(6, 7, [&] { return u(rng); });
    std::vector<JointLimits> limits(7);  // all infinite
    RobotState state;
    state.q = Eigen::VectorXd::Zero(7);
    Reference ref;
    ref.v_ref = Eigen::Vector3d(u(rng), u(rng), u(rng));
    ref.w_ref = Eigen::Vector3d(u(rng), u(rng), u(rng));
    Eigen::VectorXd dq;
    ASSERT_EQ(test::control(*dls, state, ref, J, limits, 0.001, dq), ControlStatus::Ok);
    Eigen::Matrix<double, 6, 1> x;
    x << ref.v_ref, ref.w_ref;
    const Eigen::VectorXd expected =
        J.transpose() * (J * J.transpose() + 0.01 * Eigen::Matrix<double, 6, 6>::Identity()).inverse() * x;
    EXPECT_TRUE(dq.isApprox(expected, 1e-9));
  }
}

TEST_F(DlsTest, VelocityScalingKeepsTheDirection) {
  const Jacobian J = Jacobian::Identity(6, 7);
  std::vector<JointLimits> limits(7);
  for (auto& l : limits) l.velocity = 1.0;
  RobotState state;
  state.q = Eigen::VectorXd::Zero(7);
  Reference ref;
  ref.v_ref = Eigen::Vector3d(4, 2, 0);
  Eigen::VectorXd dq;
  auto dls = make({{"lambda", "0"}, {"margin", "1"}});
  ASSERT_EQ(test::control(*dls, state, ref, J, limits, 0.001, dq), ControlStatus::Ok);
  EXPECT_TRUE(dq.head<3>().isApprox(Eigen::Vector3d(1, 0.5, 0)));
}

// every limit on random inputs: the controller conformance suite
// (test_plugin_conformance.cpp) checks it for every controller.

TEST_F(DlsTest, ModestReferencesAwayFromTheStopsAreNeverDegraded) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  auto dls = make();
  const Jacobian J = Jacobian::NullaryExpr(6, 7, [&] { return u(rng); });
  std::vector<JointLimits> limits(7, JointLimits{.lower = -2.8, .upper = 2.8, .velocity = 2.0,
                                                  .acceleration = 15.0, .jerk = 7500.0});
  RobotState state;
  state.q = Eigen::VectorXd::Zero(7);
  state.dq_cmd_prev = state.dq_cmd_prevprev = Eigen::VectorXd::Zero(7);
  Reference ref;
  for (int k = 0; k < 2000; ++k) {
    // a slowly turning 0.1 m/s reference, as a guidance would give
    ref.v_ref = 0.1 * Eigen::Vector3d(std::cos(k * 1e-3), std::sin(k * 1e-3), 0);
    Eigen::VectorXd dq;
    ASSERT_EQ(test::control(*dls, state, ref, J, limits, 0.001, dq), ControlStatus::Ok) << "tick " << k;
    state.q += dq * 0.001;
    state.dq_cmd_prevprev = state.dq_cmd_prev;
    state.dq_cmd_prev = dq;
    if (k > 100) EXPECT_LT((J.topRows<3>() * dq - ref.v_ref).norm(), 0.01) << "tick " << k;
  }
}

TEST_F(DlsTest, MarginLeavesHeadroom) {
  const Jacobian J = Jacobian::Identity(6, 7);
  std::vector<JointLimits> limits(7);
  for (auto& l : limits) {
    l.velocity = 1.0;
    l.acceleration = 10.0;
    l.jerk = kInf;
  }
  RobotState state;
  state.q = Eigen::VectorXd::Zero(7);
  state.dq_cmd_prev = state.dq_cmd_prevprev = Eigen::VectorXd::Zero(7);
  Reference ref;
  ref.v_ref = Eigen::Vector3d(5, 0, 0);
  Eigen::VectorXd dq;
  auto dls = make({{"margin", "0.5"}});
  ASSERT_EQ(test::control(*dls, state, ref, J, limits, 0.001, dq), ControlStatus::Ok);
  EXPECT_NEAR(dq[0], 0.5 * 10.0 * 0.001, 1e-12);  // half the acceleration limit
  state.dq_cmd_prev = Eigen::VectorXd::Constant(7, 0.0);
  state.dq_cmd_prev[0] = 0.498;
  state.dq_cmd_prevprev = state.dq_cmd_prev;
  ASSERT_EQ(test::control(*dls, state, ref, J, limits, 0.001, dq), ControlStatus::Ok);
  EXPECT_NEAR(dq[0], 0.5, 1e-12);  // half the velocity limit
}

}  // namespace
}  // namespace vsnet
