// The engine's WorldQuery (ClearanceWorldQuery): clearance equals the
// clearance monitor's, and motion_free is sound against dense sampling: it
// never says free where a sample of the segment is nearer than the margin.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "panda_fixture.h"
#include "vsnet/runner/world_query.h"
#include "vsnet/sim/monitors.h"

namespace vsnet {
namespace {

using panda_fixture::panda;
using panda_fixture::ready;

// A shelf-like scene in front of the Panda: a top board, a post and a ball.
std::vector<Obstacle> scene() {
  auto at = [](double x, double y, double z) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() = Eigen::Vector3d(x, y, z);
    return p;
  };
  return {Obstacle{"shelf_top", {Shape::box(Eigen::Vector3d(0.3, 0.6, 0.02), at(0.55, 0.0, 0.45))}},
          Obstacle{"post", {Shape::box(Eigen::Vector3d(0.04, 0.04, 0.8), at(0.35, 0.35, 0.4))}},
          Obstacle{"ball", {Shape::sphere(0.06, at(0.3, -0.35, 0.6))}}};
}

Eigen::VectorXd random_q(const RobotModel& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const JointLimits& l = model.limits()[i];
    q[i] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
  }
  return q;
}

TEST(WorldQuery, ClearanceIsTheMonitorsAndNamesThePair) {
  const RobotModel model = panda();
  const Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  const std::vector<Obstacle> obstacles = scene();
  const ClearanceWorldQuery query(model, base, obstacles);
  ClearanceMonitor monitor(model, base, obstacles);
  std::mt19937 rng(7);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd q = random_q(model, rng);
    const Clearance& c = monitor.update(model.forward_kinematics(q));
    EXPECT_EQ(query.clearance(q), c.distance);
    EXPECT_EQ(query.config_free(q, 0.05), c.distance >= 0.05);
    EXPECT_EQ(query.closest_pair(q), c.link + " / " + c.obstacle);
  }
  const std::vector<Obstacle> none;
  const ClearanceWorldQuery empty(model, base, none);
  EXPECT_TRUE(std::isinf(empty.clearance(ready())));
  EXPECT_EQ(empty.closest_pair(ready()), "");
  EXPECT_TRUE(empty.motion_free(ready(), random_q(model, rng), 0.1));
}

// The reach bound r_i is never smaller than the true distance of a shape
// point from joint i's axis (checked on the shapes' centres and cap ends at
// random configurations: the bound must hold at every q).
TEST(WorldQuery, ReachBoundsEveryDownstreamShapeFromItsAxis) {
  const RobotModel model = panda();
  const ClearanceWorldQuery query(model, Eigen::Isometry3d::Identity(), scene());
  std::mt19937 rng(11);
  int checked = 0;
  for (int k = 0; k < 100; ++k) {
    const Poses poses = model.forward_kinematics(random_q(model, rng));
    for (int i = 0; i < model.dof(); ++i) {
      const int joint_link = model.joint_links()[i];
      const Link& jl = model.links()[joint_link];
      const Eigen::Vector3d origin = poses[joint_link].translation();
      const Eigen::Vector3d axis = (poses[joint_link].linear() * jl.axis).normalized();
      for (std::size_t l = joint_link; l < model.links().size(); ++l) {
        // downstream of joint i: joint_link is an ancestor of l (or l itself)
        int a = static_cast<int>(l);
        while (a >= 0 && a != joint_link) a = model.links()[a].parent;
        if (a != joint_link) continue;
        for (const Shape& s : model.links()[l].collision) {
          const Eigen::Vector3d p = poses[l] * s.pose.translation();
          const Eigen::Vector3d r = (p - origin) - (p - origin).dot(axis) * axis;
          EXPECT_LE(r.norm(), query.reach()[i]) << "joint " << i << " link " << model.links()[l].name;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

// The soundness oracle: 400 samples along each segment with the exact
// clearance; wherever motion_free says free, every sample keeps the margin.
// It must also say free often enough to be of use.
TEST(WorldQuery, MotionFreeIsNeverContradictedByDenseSampling) {
  const RobotModel model = panda();
  const ClearanceWorldQuery query(model, Eigen::Isometry3d::Identity(), scene());
  const ClearanceWorldQuery oracle(model, Eigen::Isometry3d::Identity(), scene());
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> step(-0.6, 0.6);
  int free = 0, blocked = 0, sampled_blocked = 0;
  for (int k = 0; k < 300; ++k) {
    const double margin = k % 3 == 0 ? 0.0 : 0.02;
    const Eigen::VectorXd qa = random_q(model, rng);
    Eigen::VectorXd qb = qa;
    for (int i = 0; i < model.dof(); ++i) qb[i] += step(rng);
    double lowest = std::numeric_limits<double>::infinity();
    constexpr int kSamples = 400;
    for (int j = 0; j <= kSamples; ++j) lowest = std::min(lowest, oracle.clearance(qa + (qb - qa) * (double(j) / kSamples)));
    const bool says_free = query.motion_free(qa, qb, margin);
    if (says_free) {
      ++free;
      EXPECT_GE(lowest, margin) << "segment " << k << ": free, yet a sample has clearance " << lowest;
    } else {
      ++blocked;
    }
    sampled_blocked += lowest < margin;
  }
  std::printf("motion_free: %d free, %d not (%d with a sample below the margin), %lld evaluations\n", free,
              blocked, sampled_blocked, query.evaluations());
  EXPECT_GT(free, 30) << "motion_free is sound but too conservative to use";
  EXPECT_GE(blocked, sampled_blocked);
  EXPECT_GT(sampled_blocked, 10) << "the scene should block some segments";
}

TEST(WorldQuery, AStartBelowTheMarginIsNotFree) {
  const RobotModel model = panda();
  const ClearanceWorldQuery query(model, Eigen::Isometry3d::Identity(), scene());
  const Eigen::VectorXd q = ready();
  const double c = query.clearance(q);
  ASSERT_TRUE(std::isfinite(c));
  EXPECT_FALSE(query.motion_free(q, q, c + 1e-6));
  EXPECT_TRUE(query.motion_free(q, q, c - 1e-6));
}

}  // namespace
}  // namespace vsnet
