// Contact, clearance and limit monitors.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "vsnet/geometry/distance.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/sim/monitors.h"
#include "vsnet/sim/sim_world.h"

#include "panda_fixture.h"

namespace vsnet {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

using panda_fixture::panda;
using panda_fixture::ready;

Isometry3d at(const Vector3d& p) {
  Isometry3d T = Isometry3d::Identity();
  T.translation() = p;
  return T;
}

// ------------------------------------------------------------------ contact

TEST(ContactMonitor, NoContactsAtReadyOrZero) {
  const RobotModel model = panda();
  SimWorld sim(model, Isometry3d::Identity(), {});
  ContactMonitor monitor(sim);
  EXPECT_TRUE(monitor.check_configuration(ready()).empty());
  EXPECT_TRUE(monitor.check_configuration(VectorXd::Zero(7)).empty());
  // holding still on the ground for a while: the base never counts
  sim.reset(ready());
  for (int i = 0; i < 200; ++i) {
    sim.step(VectorXd::Zero(7));
    ASSERT_TRUE(monitor.update(i * 0.001).empty()) << monitor.contacts().front().link;
  }
}

TEST(ContactMonitor, BoxThroughTheHandIsReportedWithNames) {
  const RobotModel model = panda();
  const Isometry3d base = at(Vector3d(0.2, 0.1, 0.0));
  const Poses fk = model.forward_kinematics(ready());
  // centre on the hand's upper capsule core (hand frame z = 0.1)
  const Vector3d centre = base * (fk[model.link_index("panda_hand")] * Vector3d(0, 0, 0.1));
  SimWorld sim(model, base, {Obstacle{"crate", {Shape::box(Vector3d::Constant(0.03), at(centre))}}});
  ContactMonitor monitor(sim);
  const auto& contacts = monitor.check_configuration(ready(), 0.5);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].link, "panda_hand");
  EXPECT_EQ(contacts[0].obstacle, "crate");
  EXPECT_FALSE(contacts[0].self);
  EXPECT_DOUBLE_EQ(contacts[0].t, 0.5);
  // the core runs through the box centre: 0.015 half size + 0.02 radius
  EXPECT_NEAR(contacts[0].depth, 0.035, 0.004);
  ASSERT_TRUE(monitor.first().has_value());

  // dynamically as well: the arm steps into the same contact
  sim.reset(ready());
  sim.step(VectorXd::Zero(7));
  const auto& stepped = monitor.update(0.001);
  ASSERT_FALSE(stepped.empty());
  EXPECT_EQ(stepped[0].link, "panda_hand");
}

TEST(ContactMonitor, GroundContactOfALink) {
  const RobotModel model = panda();
  // the robot mounted 0.45 m low: link2 (0.333 m up) is below the floor
  SimWorld sim(model, at(Vector3d(0, 0, -0.45)), {});
  ContactMonitor monitor(sim);
  const auto& contacts = monitor.check_configuration(ready());
  ASSERT_FALSE(contacts.empty());
  bool link2 = false;
  for (const Contact& c : contacts) {
    EXPECT_EQ(c.obstacle, "ground");
    // link0 and link1 (turning about the vertical) are exempt by design
    EXPECT_NE(c.link, "panda_link0");
    EXPECT_NE(c.link, "panda_link1");
    link2 |= c.link == "panda_link2";
  }
  EXPECT_TRUE(link2);
}

TEST(ContactMonitor, SelfCollisionOfListedPairsOnly) {
  const RobotModel model = panda();
  SimOptions no_ground;
  no_ground.ground = false;  // random poses may dip below the floor
  SimWorld sim(model, Isometry3d::Identity(), {}, no_ground);
  ContactMonitor monitor(sim);
  VectorXd q(7);
  bool found_listed = false;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 400 && !found_listed; ++trial) {
    for (int j = 0; j < 7; ++j) {
      const JointLimits& lim = model.limits()[j];
      q[j] = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
    }
    for (const Contact& c : monitor.check_configuration(q)) {
      ASSERT_TRUE(c.self);
      ASSERT_TRUE(sim.self_pair(c.link_index, c.obstacle_index)) << c.link << " / " << c.obstacle;
      found_listed = true;
    }
  }
  EXPECT_TRUE(found_listed) << "no random configuration self-collided";
  // an empty pair list turns self-collision off
  SimOptions none = no_ground;
  none.self_collision_pairs = LinkPairs{};
  SimWorld quiet(model, Isometry3d::Identity(), {}, none);
  ContactMonitor quiet_monitor(quiet);
  EXPECT_TRUE(quiet_monitor.check_configuration(q).empty());
}

TEST(ContactMonitor, DefaultPairsAreFrankas) {
  const LinkPairs pairs = default_self_collision_pairs(panda());
  EXPECT_EQ(pairs.size(), 9u + 1u + 4u);
}

// ---------------------------------------------------------------- clearance

TEST(ClearanceMonitor, BoxFiveCentimetresFromLink5) {
  const RobotModel model = panda();
  const Isometry3d base = at(Vector3d(0.0, 0.0, 0.1));
  const Poses fk = model.forward_kinematics(ready());
  const int link5 = model.link_index("panda_link5");
  // link5 capsule (a): core along z at (0, 0, -0.26), length 0.1, radius 0.06;
  // a box whose -x face is 0.11 from the core, along link5's x axis
  const Isometry3d link5_world = base * fk[link5];
  Isometry3d box_pose = link5_world * at(Vector3d(0.06 + 0.05 + 0.01, 0, -0.26));
  const Obstacle box{"block", {Shape::box(Vector3d(0.02, 0.02, 0.02), box_pose)}};
  ClearanceMonitor monitor(model, base, {box});
  const Clearance& c = monitor.update(fk);
  std::printf("clearance %.6f m, %s / %s\n", c.distance, c.link.c_str(), c.obstacle.c_str());
  EXPECT_NEAR(monitor.per_link()[link5].distance, 0.050, 0.002);
  EXPECT_NEAR(c.distance, 0.050, 0.002);
  EXPECT_EQ(c.link, "panda_link5");
  EXPECT_EQ(c.obstacle, "block");
  EXPECT_NEAR((c.point_robot - c.point_obstacle).norm(), c.distance, 1e-9);
}

TEST(ClearanceMonitor, PrunedSearchEqualsBruteForce) {
  const RobotModel model = panda();
  std::mt19937 rng(9);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::vector<Obstacle> obstacles;
  for (int o = 0; o < 4; ++o) {
    Obstacle ob{"ob" + std::to_string(o), {}};
    for (int i = 0; i < 500; ++i) {
      Isometry3d pose = Isometry3d::Identity();
      pose.linear() = Eigen::Quaterniond(u(-1, 1), u(-1, 1), u(-1, 1), u(-1, 1)).normalized().toRotationMatrix();
      pose.translation() = Vector3d(u(-1, 1), u(-1, 1), u(0, 1.3));
      switch (i % 3) {
        case 0: ob.shapes.push_back(Shape::box(Vector3d(u(0.01, 0.05), u(0.01, 0.05), u(0.01, 0.05)), pose)); break;
        case 1: ob.shapes.push_back(Shape::sphere(u(0.01, 0.04), pose)); break;
        case 2: ob.shapes.push_back(Shape::cylinder(u(0.01, 0.03), u(0.02, 0.08), pose)); break;
      }
    }
    obstacles.push_back(ob);
  }
  ClearanceMonitor monitor(model, Isometry3d::Identity(), obstacles);
  for (int trial = 0; trial < 20; ++trial) {
    VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = u(model.limits()[j].lower, model.limits()[j].upper);
    const Poses fk = model.forward_kinematics(q);
    const Clearance& c = monitor.update(fk);
    // brute force over every pair
    double best = std::numeric_limits<double>::infinity();
    std::vector<double> per_link(model.links().size(), std::numeric_limits<double>::infinity());
    for (std::size_t l = 0; l < model.links().size(); ++l)
      for (const Shape& s : model.links()[l].collision) {
        const Capsule cap = to_capsule(s, fk[l]);
        for (const Obstacle& ob : obstacles)
          for (const Shape& o : ob.shapes) per_link[l] = std::min(per_link[l], capsule_shape(cap, o).distance);
        best = std::min(best, per_link[l]);
      }
    ASSERT_DOUBLE_EQ(c.distance, best);
    for (std::size_t l = 0; l < per_link.size(); ++l) ASSERT_DOUBLE_EQ(monitor.per_link()[l].distance, per_link[l]);
  }
}

TEST(ClearanceMonitor, NoObstaclesIsInfinite) {
  const RobotModel model = panda();
  ClearanceMonitor monitor(model, Isometry3d::Identity(), {});
  EXPECT_TRUE(std::isinf(monitor.update(model.forward_kinematics(ready())).distance));
}

// ------------------------------------------------------------------- limits

// A discrete jerk-limited ramp of one joint's command from 0 to about
// `v_target` and back, built from the jerk so that the monitor's finite
// differences reproduce the intended acceleration and jerk.
// With `exact_jerk` the jerk is j_max itself and the peak acceleration the
// largest multiple of j_max * dt within a_peak; otherwise the peak is a_peak
// and the jerk the smallest that reaches it in whole steps (<= j_max).
std::vector<double> ramp(double v_target, double a_peak, double j_max, double dt, int hold,
                         bool exact_jerk) {
  int n1 = static_cast<int>(std::ceil(a_peak / (j_max * dt) - 1e-9));
  double j = a_peak / (n1 * dt);
  if (exact_jerk) {
    n1 = std::max(1, static_cast<int>(std::floor(a_peak / (j_max * dt))));
    j = j_max;
  }
  std::vector<double> jerks;
  // the velocity reached with n2 steps of constant acceleration
  auto reached = [&](int n2) {
    double a = 0, v = 0;
    for (int k = 0; k < n1; ++k) v += (a += j * dt) * dt;
    v += n2 * a * dt;
    for (int k = 0; k < n1; ++k) v += (a -= j * dt) * dt;
    return v;
  };
  int n2 = 0;
  while (reached(n2 + 1) <= v_target) ++n2;
  auto phase = [&](double jerk, int steps) { jerks.insert(jerks.end(), steps, jerk); };
  phase(j, n1), phase(0, n2), phase(-j, n1), phase(0, hold);
  phase(-j, n1), phase(0, n2), phase(j, n1), phase(0, 5);
  std::vector<double> v;
  double a = 0, vel = 0;
  for (double jk : jerks) {
    a += jk * dt;
    vel += a * dt;
    v.push_back(vel);
  }
  return v;
}

struct LimitRun {
  std::array<long long, 4> counts;
  std::optional<LimitViolation> first;
};

// Every joint follows a ramp scaled by `factor[kind]` of its limits; the
// positions are the integrated commands from mid-range, offset by `q_offset`.
LimitRun run_limits(const std::vector<JointLimits>& limits, double v_f, double a_f, double j_f,
               double q_end_fraction) {
  const double dt = 0.001;
  LimitMonitor monitor(limits, dt);
  std::vector<std::vector<double>> profiles;
  std::size_t length = 0;
  for (const JointLimits& lim : limits) {
    profiles.push_back(ramp(v_f * lim.velocity, a_f * lim.acceleration, j_f * lim.jerk, dt, 20, j_f > 1.0));
    length = std::max(length, profiles.back().size());
  }
  const int n = static_cast<int>(limits.size());
  VectorXd q(n), cmd(n);
  for (int j = 0; j < n; ++j) q[j] = 0.5 * (limits[j].lower + limits[j].upper);
  for (std::size_t k = 0; k < length + 5; ++k) {
    for (int j = 0; j < n; ++j) cmd[j] = k < profiles[j].size() ? profiles[j][k] : 0.0;
    monitor.update(k * dt, q, cmd);
    q += cmd * dt;
  }
  // then the positions walk to the given fraction of the way to the upper limit
  VectorXd zero = VectorXd::Zero(n);
  for (int j = 0; j < n; ++j) q[j] = limits[j].upper + (q_end_fraction - 1.0) * 1e-3;
  monitor.update((length + 6) * dt, q, zero);
  return {monitor.counts(), monitor.first_violation()};
}

TEST(LimitMonitor, JustInsideEveryLimitTriggersNothing) {
  const RobotModel model = panda();
  const LimitRun r = run_limits(model.limits(), 0.99, 0.99, 0.99, 0.0);  // q 1 mrad inside the upper bound
  EXPECT_EQ(r.counts, (std::array<long long, 4>{0, 0, 0, 0}));
  EXPECT_FALSE(r.first.has_value());
}

TEST(LimitMonitor, PositionJustOutside) {
  const RobotModel model = panda();
  const LimitRun r = run_limits(model.limits(), 0.5, 0.5, 0.5, 2.0);  // 1 mrad beyond
  EXPECT_EQ(r.counts, (std::array<long long, 4>{7, 0, 0, 0}));
  ASSERT_TRUE(r.first);
  EXPECT_EQ(r.first->kind, LimitKind::Position);
  EXPECT_EQ(r.first->joint, 0);
  EXPECT_NEAR(r.first->value - r.first->limit, 1e-3, 1e-9);
}

TEST(LimitMonitor, VelocityJustOutside) {
  const RobotModel model = panda();
  const LimitRun r = run_limits(model.limits(), 1.01, 0.99, 0.99, 0.0);
  EXPECT_GT(r.counts[1], 0);
  EXPECT_EQ(r.counts[0] + r.counts[2] + r.counts[3], 0);
  ASSERT_TRUE(r.first);
  EXPECT_EQ(r.first->kind, LimitKind::Velocity);
  EXPECT_GT(std::abs(r.first->value), r.first->limit);
  EXPECT_LT(std::abs(r.first->value), 1.011 * r.first->limit);
}

TEST(LimitMonitor, AccelerationJustOutside) {
  const RobotModel model = panda();
  const LimitRun r = run_limits(model.limits(), 0.99, 1.01, 0.99, 0.0);
  EXPECT_GT(r.counts[2], 0);
  EXPECT_EQ(r.counts[0] + r.counts[1] + r.counts[3], 0);
  ASSERT_TRUE(r.first);
  EXPECT_EQ(r.first->kind, LimitKind::Acceleration);
  EXPECT_NEAR(std::abs(r.first->value) / r.first->limit, 1.01, 1e-6);
}

TEST(LimitMonitor, JerkJustOutside) {
  const RobotModel model = panda();
  const LimitRun r = run_limits(model.limits(), 0.99, 0.99, 1.01, 0.0);
  EXPECT_GT(r.counts[3], 0);
  EXPECT_EQ(r.counts[0] + r.counts[1] + r.counts[2], 0);
  ASSERT_TRUE(r.first);
  EXPECT_EQ(r.first->kind, LimitKind::Jerk);
  EXPECT_GT(std::abs(r.first->value), r.first->limit);
  EXPECT_FALSE(LimitMonitor(model.limits(), 0.001).first_violation().has_value());
}

TEST(LimitMonitor, DriftPastALimitIsForgivenOnlyWhenNotCommandedOutward) {
  const RobotModel model = panda();
  const double upper = model.limits()[0].upper;
  VectorXd q = ready(), inward = VectorXd::Zero(7), outward = VectorXd::Zero(7);
  inward[0] = -1e-3;
  outward[0] = 1e-3;
  auto flags = [&](const VectorXd& previous_command, double past_by) {
    LimitMonitor monitor(model.limits(), 0.001);  // 1 mrad/s steps: within every other limit
    monitor.update(0.0, q, previous_command);
    q[0] = upper + past_by;
    const long long before = monitor.counts()[0];
    monitor.update(0.001, q, VectorXd::Zero(7));
    q[0] = ready()[0];
    return monitor.counts()[0] - before;
  };
  EXPECT_EQ(flags(inward, 0.5 * kPositionDrift), 0);   // the soft constraint's drift
  EXPECT_EQ(flags(inward, 2.0 * kPositionDrift), 1);   // more than drift: always
  EXPECT_EQ(flags(outward, 0.5 * kPositionDrift), 1);  // driven there: always
}

TEST(LimitMonitor, StartsFromRest) {
  const RobotModel model = panda();
  LimitMonitor monitor(model.limits(), 0.001);
  VectorXd cmd = VectorXd::Zero(7);
  cmd[0] = 0.01;  // a step from rest: 10 rad/s^2, 1e4 rad/s^3 on the first tick
  EXPECT_EQ(monitor.update(0.0, ready(), cmd), 1);
  EXPECT_EQ(monitor.counts()[3], 1);
  EXPECT_NEAR(monitor.acceleration()[0], 10.0, 1e-9);
  EXPECT_NE(monitor.first_violation_text().find("joint 1 jerk"), std::string::npos)
      << monitor.first_violation_text();
}

}  // namespace
}  // namespace vsnet
