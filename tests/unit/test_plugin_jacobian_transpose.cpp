// Controller jacobian_transpose: dq = J^T [K_v v_ref; K_w w_ref] where no
// limit is near, the tool moves along the reference's direction on a
// well-conditioned Jacobian, and no limit is broken on random saturating
// inputs (the controller conformance suite).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "stage_harness.h"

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
    ASSERT_EQ(test::control(*jt, state, ref, J, limits, 1e-3, dq), ControlStatus::Ok);
    Eigen::Matrix<double, 6, 1> x;
    x << 3 * ref.v_ref, 0.5 * ref.w_ref;
    EXPECT_TRUE(dq.isApprox(J.transpose() * x, 1e-12));
  }
}

// every limit on random inputs: the controller conformance suite
// (test_plugin_conformance.cpp) checks it for every controller.

}  // namespace
}  // namespace vsnet
