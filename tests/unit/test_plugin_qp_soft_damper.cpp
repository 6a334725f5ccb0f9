// qp_soft's whole-arm velocity dampers (issue 9): on random configurations,
// references and link-obstacle pairs every damper row holds,
// -n' J_p qdot <= xi (d - d_s) / (d_i - d_s); pairs beyond d_i and the
// `none` mode change nothing; pairs already inside d_s, which ask for more
// than the acceleration limits allow in one tick, keep the QP feasible
// through the slack (status Ok, every limit kept, the links move out);
// the plugin declares that it needs the engine's pairs. With a moving
// obstacle (NEO's form, issue 16): a ball coming at the hand is met by a hand
// that gives way and never touches it, where the same dampers without the
// ball's velocity let it in.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "qp_soft_fixture.h"
#include "random_inputs.h"
#include "stage_harness.h"

#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/sim/monitors.h"
#include "vsnet/sim/proximity.h"

namespace vsnet {
namespace {

using test::Params_;

constexpr double kDi = 0.3, kDs = 0.05, kXi = 1.0;  // the defaults [m], [m], [-]
constexpr double kDt = 0.001;                       // [s] the control period

struct Encounter {
  double min_clearance = 0.0, hand_retreat = 0.0;
};

class QpSoftDamperTest : public test::QpSoftFixture {
 protected:
  // A ball of 4 cm radius comes at the hand horizontally at 0.4 m/s from
  // 0.45 m away and stops where the hand's centre was; the controller is told
  // to hold the tool still (v_ref = w_ref = 0). The arm moves kinematically,
  // as commanded, every 1 ms; the engine's ProximityQuery gives the pairs,
  // with the ball's velocity when `with_velocity` (the finite difference of
  // its last two poses, as the engine forms it from camera frames). Returns
  // the smallest clearance of the arm to the ball [m] and how far the hand
  // moved away from the ball's path [m].
  Encounter ball_meets_hand(bool with_velocity) {
    const RobotModel& model = *model_;
    auto qp = make();
    const int hand = model.link_index("panda_hand");
    RobotState state;
    state.q = Eigen::VectorXd(7);
    state.q << 0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4;  // ready
    state.dq = state.dq_cmd_prev = state.dq_cmd_prevprev = Eigen::VectorXd::Zero(7);
    const Eigen::Vector3d hand_start = model.forward_kinematics(state.q)[hand].translation();
    const double speed = 0.4, travel = 0.45;  // [m/s], [m]
    Obstacle ball{"ball", {Shape::sphere(0.04, Eigen::Isometry3d(Eigen::Translation3d(hand_start + Eigen::Vector3d(0, travel, 0))))}};
    ball.movable = true;
    const std::vector<Obstacle> world = {ball};
    ProximityQuery query(model, Eigen::Isometry3d::Identity(), world, false, kDi);
    auto displacement = [&](double t) {
      return Eigen::Isometry3d(Eigen::Translation3d(0, -speed * std::min(t, travel / speed), 0));
    };
    Reference hold;
    hold.progress = 0.5;
    std::vector<ProximityPair> pairs;
    Encounter out;
    out.min_clearance = std::numeric_limits<double>::infinity();
    Eigen::VectorXd dq(7);
    for (int tick = 0; tick < 2000; ++tick) {
      const double t = tick * kDt;
      query.set_obstacle_pose(0, displacement(t));
      query.set_obstacle_motion(0, displacement(t - kDt), with_velocity && t > 0.0 ? kDt : 0.0);
      const Poses poses = model.forward_kinematics(state.q);
      query.update(poses, pairs);
      for (const ProximityQuery::LinkNearest& n : query.per_link()) out.min_clearance = std::min(out.min_clearance, n.distance);
      Jacobian J;
      model.jacobian(poses, model.link_index("panda_hand_tcp"), Eigen::Vector3d::Zero(), J);
      EXPECT_NE(test::control(*qp, state, hold, J, model.limits(), kDt, dq, &pairs), ControlStatus::Failed);
      state.dq_cmd_prevprev = state.dq_cmd_prev;
      state.dq_cmd_prev = dq;
      state.dq = dq;
      state.q += kDt * dq;
    }
    out.hand_retreat = hand_start.y() - model.forward_kinematics(state.q)[hand].translation().y();
    return out;
  }
  // A random configuration away from the limits, the previous commands
  // zero: 0 satisfies every damper with d > d_s.
  RobotState random_state_at_rest(std::mt19937& rng) const {
    RobotState state;
    state.q = test::random_configuration(*model_, rng, 0.1, 0.9);
    state.dq_cmd_prev = Eigen::VectorXd::Zero(7);
    state.dq_cmd_prevprev = Eigen::VectorXd::Zero(7);
    return state;
  }
  // A vector with entries uniform in [-1, 1].
  static Eigen::Vector3d random_vector(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    return Eigen::Vector3d(u(rng), u(rng), u(rng));
  }
  // A reference halfway along the path with v_ref of up to `speed` [m/s]
  // a component, random.
  static Reference halfway_reference(std::mt19937& rng, double speed) {
    Reference ref;
    ref.v_ref = speed * random_vector(rng);
    ref.progress = 0.5;
    return ref;
  }
  // Pairs on random links at random points with random normals; distances
  // drawn from [d_lo, d_hi].
  std::vector<ProximityPair> random_pairs(std::mt19937& rng, const Poses& poses, int count,
                                          double d_lo, double d_hi) const {
    std::uniform_int_distribution<int> link(2, model_->link_index("panda_hand"));
    std::uniform_real_distribution<double> d(d_lo, d_hi), off(-0.05, 0.05);
    std::normal_distribution<double> g;
    std::vector<ProximityPair> pairs;
    Jacobian J;
    for (int k = 0; k < count; ++k) {
      ProximityPair p;
      p.link = link(rng);
      p.obstacle = k;
      p.distance = d(rng);
      p.normal = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      const Eigen::Vector3d in_link(off(rng), off(rng), off(rng));
      p.point_robot = poses[p.link] * in_link;
      p.point_obstacle = p.point_robot - p.distance * p.normal;
      model_->jacobian(poses, p.link, in_link, J);
      p.J_point = J.topRows<3>();
      pairs.push_back(p);
    }
    std::sort(pairs.begin(), pairs.end(),
              [](const ProximityPair& a, const ProximityPair& b) { return a.distance < b.distance; });
    return pairs;
  }
  Jacobian tool_jacobian(const Poses& poses) const {
    Jacobian J;
    model_->jacobian(poses, model_->link_index("panda_hand_tcp"), Eigen::Vector3d::Zero(), J);
    return J;
  }
};

TEST_F(QpSoftDamperTest, AsksForPairsWithinItsInfluenceDistanceOnlyWithDampers) {
  const auto damper = registry_.create_controller(
      "qp_soft", registry_.make_params(PluginKind::Controller, "qp_soft", {{"d_i", "0.25"}}));
  EXPECT_DOUBLE_EQ(damper->proximity_cutoff(), 0.25);
  const auto thesis = registry_.create_controller(
      "qp_soft", registry_.make_params(PluginKind::Controller, "qp_soft", {{"collision_avoidance", "none"}}));
  EXPECT_EQ(thesis->proximity_cutoff(), 0.0);
}

// From a moving state (the previous commands a feasible damped motion), every
// damper row holds on the next command, to the solver's tolerance.
TEST_F(QpSoftDamperTest, AnApproachingBallIsMetByAHandThatGivesWay) {
  const Encounter neo = ball_meets_hand(true);
  EXPECT_GT(neo.min_clearance, 0.02) << "the dampers with the ball's velocity keep the arm clear";
  EXPECT_GT(neo.hand_retreat, 0.1) << "the hand moved out of the ball's way";
  // the same dampers blind to the ball's motion wait until it is inside d_s:
  // too late for a ball faster than xi d_s / (d_i - d_s) = 0.2 m/s
  const Encounter blind = ball_meets_hand(false);
  EXPECT_LT(blind.min_clearance, 0.0) << "without the velocity term the ball reaches the arm";
}

TEST_F(QpSoftDamperTest, EveryDamperRowHoldsOnRandomInputs) {
  std::mt19937 rng(21);
  int binding = 0, rows = 0;
  for (int trial = 0; trial < 300; ++trial) {
    auto qp = make();
    // previous commands zero, so the rows are feasible and the exact
    // penalty must leave the slack at 0
    const RobotState state = random_state_at_rest(rng);
    const Poses poses = model_->forward_kinematics(state.q);
    const Jacobian J = tool_jacobian(poses);
    Reference ref = halfway_reference(rng, 0.5);
    ref.w_ref = 0.5 * random_vector(rng);
    // distances just above d_s make the rows bind within one tick's box
    const std::vector<ProximityPair> pairs =
        random_pairs(rng, poses, 1 + trial % 30, kDs + 1e-5, kDs + 2e-3);
    Eigen::VectorXd dq(7);
    ASSERT_EQ(test::control(*qp, state, ref, J, model_->limits(), kDt, dq, &pairs), ControlStatus::Ok);
    for (const ProximityPair& p : pairs) {
      const double approach = -p.normal.dot(p.J_point * dq);
      const double rhs = kXi * (p.distance - kDs) / (kDi - kDs);
      EXPECT_LE(approach, rhs + 1e-9) << "trial " << trial;
      binding += approach > rhs - 1e-9;
      ++rows;
    }
  }
  EXPECT_GT(binding, 50) << "of " << rows << " rows: the test should make dampers bind";
}

TEST_F(QpSoftDamperTest, FarPairsAndNoneModeChangeNothing) {
  std::mt19937 rng(22);
  for (int trial = 0; trial < 50; ++trial) {
    const RobotState state = random_state_at_rest(rng);
    const Poses poses = model_->forward_kinematics(state.q);
    const Jacobian J = tool_jacobian(poses);
    const Reference ref = halfway_reference(rng, 0.3);
    const auto near = random_pairs(rng, poses, 10, kDs, kDs + 1e-3);
    const auto far = random_pairs(rng, poses, 10, kDi + 1e-6, 0.5);
    Eigen::VectorXd plain(7), with_far(7), none_near(7);
    auto a = make({{"collision_avoidance", "none"}});
    ASSERT_EQ(test::control(*a, state, ref, J, model_->limits(), kDt, plain, nullptr), ControlStatus::Ok);
    auto b = make();
    ASSERT_EQ(test::control(*b, state, ref, J, model_->limits(), kDt, with_far, &far), ControlStatus::Ok);
    auto c = make({{"collision_avoidance", "none"}});
    ASSERT_EQ(test::control(*c, state, ref, J, model_->limits(), kDt, none_near, &near), ControlStatus::Ok);
    EXPECT_LT((plain - with_far).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(plain, none_near);
  }
}

// Pairs inside d_s ask to move out faster than one tick's acceleration box
// allows: without the slack the QP would be infeasible and the controller
// would brake. With it: Ok, within every limit, and each such link moves out
// (or at least not in) as fast as the box lets it.
TEST_F(QpSoftDamperTest, SlackKeepsTheQpFeasibleInsideTheStoppingDistance) {
  std::mt19937 rng(23);
  int moving_out = 0, total = 0;
  for (int trial = 0; trial < 100; ++trial) {
    auto qp = make();
    RobotState state = random_state_at_rest(rng);
    const Reference ref = halfway_reference(rng, 0.3);
    LimitMonitor monitor(model_->limits(), kDt);
    Eigen::VectorXd dq(7);
    // a few ticks, penetrating pairs re-sampled at the current configuration
    for (int tick = 0; tick < 20; ++tick) {
      const Poses poses = model_->forward_kinematics(state.q);
      const Jacobian J = tool_jacobian(poses);
      std::mt19937 pair_rng(1000 + trial);  // the same pairs each tick
      const auto pairs = random_pairs(pair_rng, poses, 1 + trial % 3, -0.01, kDs - 0.01);
      ASSERT_EQ(test::control(*qp, state, ref, J, model_->limits(), kDt, dq, &pairs), ControlStatus::Ok)
          << "trial " << trial << " tick " << tick;
      EXPECT_EQ(monitor.update(tick * kDt, state.q, dq), 0);
      if (tick == 19) {
        for (const ProximityPair& p : pairs) {
          moving_out += p.normal.dot(p.J_point * dq) > 0.0;
          ++total;
        }
      }
      state.q += kDt * dq;
      state.dq_cmd_prevprev = state.dq_cmd_prev;
      state.dq_cmd_prev = dq;
    }
  }
  // conflicting random normals on one link cannot all be served; most are
  EXPECT_GT(moving_out, 0.8 * total) << moving_out << " of " << total;
}

TEST_F(QpSoftDamperTest, StoppingDistanceMustBeBelowInfluence) {
  EXPECT_THROW(make({{"d_i", "0.1"}, {"d_s", "0.2"}}), std::exception);
  EXPECT_NO_THROW(make({{"d_i", "0.1"}, {"d_s", "0.2"}, {"collision_avoidance", "none"}}));
}

}  // namespace
}  // namespace vsnet
