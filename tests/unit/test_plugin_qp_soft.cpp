// Controller qp_soft: its command is the solution of the thesis's QP (KKT
// of the problem written out independently here), every command respects
// every limit on random inputs (judged by the engine's LimitMonitor, the
// Panda-reflex emulation), the joint term pushes a joint away from its
// limit, and an empty box makes it brake, then fail when that persists.
#include <array>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "qp_soft_fixture.h"
#include "stage_harness.h"

#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/sim/monitors.h"

namespace vsnet {
namespace {

using test::Params_;

class QpSoftTest : public test::QpSoftFixture {
 protected:
  Jacobian jacobian(const Eigen::VectorXd& q) const {
    return model_->jacobian(model_->forward_kinematics(q),
                            Frame{model_->link_index("panda_hand_tcp"), Eigen::Isometry3d::Identity()});
  }
  Eigen::VectorXd random_q(std::mt19937& rng, double inset) const {
    std::uniform_real_distribution<double> pos(0, 1);
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) {
      const auto& l = model_->limits()[i];
      q[i] = l.lower + inset + (l.upper - l.lower - 2 * inset) * pos(rng);
    }
    return q;
  }
};

// With zero previous acceleration and modest speeds the box is, per joint,
// the intersection of the documented intervals at epsilon-scaled limits; the
// command must then satisfy the KKT conditions of the QP reduced to qdot
// (v = J_v qdot and w = J_w qdot substituted):
//   grad = 2 gamma J_v'(J_v qd - v_ref) + 2 kappa J_w'(J_w qd - w_ref) + 2 mu qd + chi g
// is zero where the box is inactive, >= 0 at a lower and <= 0 at an upper bound.
TEST_F(QpSoftTest, CommandSolvesTheThesisQp) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  const double dt = 1e-3, gamma = 1.0, mu = 0.002, lambda = 8, c = 1000, eps = 0.95;
  int at_bound = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double kappa = 0.2 + pos(rng);
    char kappa_text[32];
    std::snprintf(kappa_text, sizeof kappa_text, "%.17g", kappa);  // round-trips exactly
    const double progress = 0.3 * pos(rng);  // chi not yet fading
    auto qp = make({{"kappa", kappa_text}, {"kappa_mode", "constant"}});
    RobotState state;
    state.q = random_q(rng, 0.05);
    state.dq_cmd_prev = Eigen::VectorXd::NullaryExpr(7, [&] { return 0.3 * u(rng); });
    state.dq_cmd_prevprev = state.dq_cmd_prev;
    Reference ref;
    ref.v_ref = 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    ref.w_ref = 0.5 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    ref.progress = progress;
    const Jacobian J = jacobian(state.q);
    Eigen::VectorXd dq;
    ASSERT_EQ(test::control(*qp, state, ref, J, model_->limits(), dt, dq), ControlStatus::Ok);

    const Eigen::VectorXd grad =
        2 * gamma * J.topRows<3>().transpose() * (J.topRows<3>() * dq - ref.v_ref) +
        2 * kappa * J.bottomRows<3>().transpose() * (J.bottomRows<3>() * dq - ref.w_ref) +
        2 * mu * dq;
    for (int i = 0; i < 7; ++i) {
      const auto& l = model_->limits()[i];
      const double q = state.q[i], prev = state.dq_cmd_prev[i];
      const double g = c * lambda * dt * (std::exp(-lambda * (l.upper - q)) - std::exp(-lambda * (q - l.lower)));
      const double lo = std::max({(l.lower - q) / dt, -eps * l.velocity, prev - dt * eps * l.acceleration,
                                  prev - dt * dt * eps * l.jerk});
      const double hi = std::min({(l.upper - q) / dt, eps * l.velocity, prev + dt * eps * l.acceleration,
                                  prev + dt * dt * eps * l.jerk});
      SCOPED_TRACE("trial " + std::to_string(trial) + " joint " + std::to_string(i));
      ASSERT_GE(dq[i], lo - 1e-12);
      ASSERT_LE(dq[i], hi + 1e-12);
      const double gi = grad[i] + g;
      const double tol = 1e-8;
      if (dq[i] <= lo + 1e-10) {
        EXPECT_GE(gi, -tol);
        ++at_bound;
      } else if (dq[i] >= hi - 1e-10) {
        EXPECT_LE(gi, tol);
        ++at_bound;
      } else {
        EXPECT_NEAR(gi, 0.0, tol) << "dq " << dq[i] << " lo " << lo << " hi " << hi << " g " << g;
      }
    }
  }
  EXPECT_GT(at_bound, 100);  // the jerk box binds often: both cases are exercised
}

// Random Jacobians (real ones at random poses), references large enough to
// saturate the joints and changing every few hundred ticks, starts near the
// position limits: positions never pass a limit in any mode; the
// LimitMonitor sees no velocity violation, and an acceleration or jerk
// violation only on the tick where the controller stopped a joint on its
// position limit (kPositionOverride: with the thesis's bound a joint runs
// into its stop at speed, 4.4.3) and on the tick after it.
TEST_F(QpSoftTest, RespectsEveryLimitOnRandomInputs) {
  const std::vector<Params_> modes = {
      {},
      {{"joint_term", "none"}},
      {{"joint_term", "none"}, {"position_bound", "braking"}},
      {{"position_bound", "braking"}},
      {{"joint_term", "quadratic"}},
      {{"epsilon_mode", "thesis"}},
      {{"epsilon", "1"}, {"joint_term", "none"}},
  };
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  const double dt = 1e-3;
  for (std::size_t m = 0; m < modes.size(); ++m) {
    long ticks = 0, degraded = 0;
    double worst_overshoot = 0.0;
    std::array<long long, 4> violations{0, 0, 0, 0};
    long overrides = 0;
    for (int trial = 0; trial < 8; ++trial) {
      auto qp = make(modes[m]);
      LimitMonitor monitor(model_->limits(), dt);
      int last_override = -10;  // the tick of the last stop forced by a position limit
      RobotState state;
      state.q = random_q(rng, trial % 2 ? 0.02 : 0.3);
      state.dq_cmd_prev = state.dq_cmd_prevprev = Eigen::VectorXd::Zero(7);
      Reference ref;
      double overshoot = 0.0;  // [rad] worst excursion past a position limit
      for (int k = 0; k < 2500; ++k, ++ticks) {
        if (k % 400 == 0) {
          ref.v_ref = 1.5 * Eigen::Vector3d(u(rng), u(rng), u(rng));
          ref.w_ref = 2.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
        }
        ref.progress = std::min(1.0, k / 2500.0);
        const Jacobian J = jacobian(state.q);
        Eigen::VectorXd dq;
        std::string reason;
        const ControlStatus status =
            test::control(*qp, state, ref, J, model_->limits(), dt, dq, nullptr, &reason);
        degraded += status != ControlStatus::Ok;
        ASSERT_TRUE(dq.allFinite());
        if (reason.find(kPositionOverride) != std::string::npos) {
          last_override = k;
          ++overrides;
        }
        const std::array<long long, 4> before = monitor.counts();
        monitor.update(k * dt, state.q, dq);
        ASSERT_EQ(monitor.counts()[1], before[1]) << "mode " << m << " tick " << k << ": velocity";
        if (k > last_override + 1) {
          ASSERT_EQ(monitor.counts()[2], before[2]) << "mode " << m << " tick " << k << ": acceleration";
          ASSERT_EQ(monitor.counts()[3], before[3]) << "mode " << m << " tick " << k << ": jerk";
        }
        for (int i = 0; i < 7; ++i) {
          const auto& l = model_->limits()[i];
          overshoot = std::max({overshoot, state.q[i] - l.upper, l.lower - state.q[i]});
        }
        state.q += dq * dt;
        state.dq_cmd_prevprev = state.dq_cmd_prev;
        state.dq_cmd_prev = dq;
      }
      for (int kind = 0; kind < 4; ++kind) violations[kind] += monitor.counts()[kind];
      SCOPED_TRACE("mode " + std::to_string(m) + " trial " + std::to_string(trial) + ": " +
                   monitor.first_violation_text());
      EXPECT_EQ(monitor.counts()[0], 0);
      EXPECT_LE(overshoot, 1e-12);
      worst_overshoot = std::max(worst_overshoot, overshoot);
    }
    std::printf("mode %zu: %ld ticks, %ld braking, %ld stops on a position limit, acceleration/jerk "
                "violations %lld/%lld, worst %.2e rad past\n",
                m, ticks, degraded, overrides, violations[2], violations[3], worst_overshoot);
  }
}

TEST_F(QpSoftTest, JointTermPushesAwayFromALimit) {
  const double dt = 1e-3;
  for (int joint = 0; joint < 7; ++joint) {
    for (int side = 0; side < 2; ++side) {
      const auto& l = model_->limits()[joint];
      RobotState state;
      state.q = Eigen::VectorXd(7);
      for (int i = 0; i < 7; ++i) state.q[i] = 0.5 * (model_->limits()[i].lower + model_->limits()[i].upper);
      state.q[joint] = side == 0 ? l.upper - 0.05 : l.lower + 0.05;
      state.dq_cmd_prev = state.dq_cmd_prevprev = Eigen::VectorXd::Zero(7);
      const Jacobian J = jacobian(state.q);
      Reference ref;  // hold still
      ref.progress = 0.5;
      auto with = make();
      auto without = make({{"joint_term", "none"}});
      Eigen::VectorXd dq_with, dq_without;
      RobotState s_with = state, s_without = state;
      for (int k = 0; k < 200; ++k) {
        ASSERT_NE(test::control(*with, s_with, ref, J, model_->limits(), dt, dq_with), ControlStatus::Failed)
            << "joint " << joint << " side " << side << " tick " << k << " q " << s_with.q.transpose()
            << " prev " << s_with.dq_cmd_prev.transpose();
        ASSERT_NE(test::control(*without, s_without, ref, J, model_->limits(), dt, dq_without),
                  ControlStatus::Failed);
        for (RobotState* s : {&s_with, &s_without}) {
          const Eigen::VectorXd& dq = s == &s_with ? dq_with : dq_without;
          s->q += dq * dt;
          s->dq_cmd_prevprev = s->dq_cmd_prev;
          s->dq_cmd_prev = dq;
        }
      }
      SCOPED_TRACE("joint " + std::to_string(joint + 1) + (side == 0 ? " upper" : " lower"));
      const double away = side == 0 ? -1.0 : 1.0;
      EXPECT_GT(away * dq_with[joint], 1e-3);  // moving away from the limit
      EXPECT_NEAR(dq_without[joint], 0.0, 1e-9);  // nothing asks it to move
      EXPECT_GT(away * (s_with.q[joint] - state.q[joint]), 1e-4);
    }
  }
}

TEST_F(QpSoftTest, ChiFadesOutAtTheEndOfThePath) {
  RobotState state;
  state.q = Eigen::VectorXd(7);
  state.q << 2.8, -0.5, 0.3, -2.0, 0.2, 1.5, 0.4;  // joint 1 close to its upper limit
  state.dq_cmd_prev = state.dq_cmd_prevprev = Eigen::VectorXd::Zero(7);
  const Jacobian J = jacobian(state.q);
  Reference ref;
  ref.v_ref = Eigen::Vector3d(0.01, 0, 0);
  auto with = make({{"chi_off_fraction", "0.2"}});
  auto without = make({{"joint_term", "none"}});
  Eigen::VectorXd a, b;
  ref.progress = 1.0;
  ASSERT_EQ(test::control(*with, state, ref, J, model_->limits(), 1e-3, a), ControlStatus::Ok);
  ASSERT_EQ(test::control(*without, state, ref, J, model_->limits(), 1e-3, b), ControlStatus::Ok);
  EXPECT_LE((a - b).lpNorm<Eigen::Infinity>(), 1e-12);
  ref.progress = 0.5;
  ASSERT_EQ(test::control(*with, state, ref, J, model_->limits(), 1e-3, a), ControlStatus::Ok);
  EXPECT_GT((a - b).lpNorm<Eigen::Infinity>(), 1e-4);
}

TEST_F(QpSoftTest, EmptyBoxBrakesThenFails) {
  const double dt = 1e-3;
  RobotState state;
  state.q = Eigen::VectorXd(7);
  state.q << 0, -0.5, 0, -2.0, 0, 1.5, 0.4;
  const auto& l = model_->limits()[0];
  state.q[0] = l.upper - 0.0005;  // 0.5 mrad from the limit at 1 rad/s: too late to stop
  state.dq_cmd_prev = state.dq_cmd_prevprev = Eigen::VectorXd::Zero(7);
  state.dq_cmd_prev[0] = state.dq_cmd_prevprev[0] = 1.0;
  const Jacobian J = jacobian(state.q);
  Reference ref;
  auto qp = make({{"joint_term", "none"}, {"failure_ticks", "5"}});
  Eigen::VectorXd dq;
  std::string reason;
  for (int k = 1; k <= 5; ++k) {
    ASSERT_EQ(test::control(*qp, state, ref, J, model_->limits(), dt, dq, nullptr, &reason),
              ControlStatus::Degraded);
    // braking at once; within the acceleration and jerk limits it would pass
    // the limit (1 - jerk dt^2 rad/s for 1 ms is 1 mrad), so the position
    // limit wins: the joint stops on it (limit_shaping.h)
    EXPECT_DOUBLE_EQ(dq[0], (l.upper - state.q[0]) / dt);
    EXPECT_LE(state.q[0] + dq[0] * dt, l.upper);
    EXPECT_EQ(reason, std::string("braking: ") + kPositionOverride);
    for (int i = 1; i < 7; ++i) EXPECT_EQ(dq[i], 0.0);
  }
  EXPECT_EQ(test::control(*qp, state, ref, J, model_->limits(), dt, dq), ControlStatus::Failed);
  // a feasible tick resets the count
  qp->reset();
  state.q[0] = 0.0;
  EXPECT_EQ(test::control(*qp, state, ref, J, model_->limits(), dt, dq), ControlStatus::Ok);
}

// Sizes and finiteness are the engine's guarantee (test_plugin_stage_checks);
// what only this controller can judge fails with a reason.
TEST_F(QpSoftTest, PerJointWeightsOfTheWrongLengthFailWithAReason) {
  RobotState state;
  state.q = Eigen::VectorXd::Zero(7);
  const Jacobian J = jacobian(state.q);
  Reference ref;
  Eigen::VectorXd dq;
  std::string reason;
  auto wrong_mu = make({{"mu_joints", "[0.1, 0.2]"}});
  EXPECT_EQ(test::control(*wrong_mu, state, ref, J, model_->limits(), 1e-3, dq, nullptr, &reason),
            ControlStatus::Failed);
  EXPECT_EQ(reason, "mu_joints has 2 entries for 7 joints");
  EXPECT_THROW(make({{"joint_term", "cubic"}}), std::exception);
}

TEST_F(QpSoftTest, TracksAModestReferenceWithoutDegrading) {
  auto qp = make({{"kappa_mode", "constant"}});
  RobotState state;
  state.q = Eigen::VectorXd(7);
  state.q << 0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398;
  state.dq_cmd_prev = state.dq_cmd_prevprev = Eigen::VectorXd::Zero(7);
  Reference ref;
  ref.progress = 0.5;
  for (int k = 0; k < 2000; ++k) {
    ref.v_ref = 0.1 * Eigen::Vector3d(std::cos(k * 1e-3), std::sin(k * 1e-3), 0);
    const Jacobian J = jacobian(state.q);
    Eigen::VectorXd dq;
    ASSERT_EQ(test::control(*qp, state, ref, J, model_->limits(), 1e-3, dq), ControlStatus::Ok) << k;
    // mu |qdot|^2 trades a little tracking for small joint speeds: a bias, not a lag
    if (k > 300) EXPECT_LT((J.topRows<3>() * dq - ref.v_ref).norm(), 0.3 * ref.v_ref.norm()) << "tick " << k;
    state.q += dq * 1e-3;
    state.dq_cmd_prevprev = state.dq_cmd_prev;
    state.dq_cmd_prev = dq;
  }
}

}  // namespace
}  // namespace vsnet
