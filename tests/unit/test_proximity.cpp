// ProximityQuery, the engine's link-obstacle pairs for whole-arm avoidance:
// the tree search equals the brute force over every shape pair on random
// configurations in cluttered and voxel worlds, each pair's distance agrees
// with Bullet's GJK, its normal and witness points are consistent, its
// Jacobian is the finite difference of the witness point, and the ground
// gives pairs only to links whose height can change. The per-link nearest
// obstacle the same evaluation gives (the clearance monitor's measure) is
// the brute-force minimum, with the pairs or without them. A moving
// obstacle's pairs carry its point's velocity (a rigid motion's v + w x r).
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "panda_fixture.h"
#include "panda_suite.h"
#include "random_inputs.h"

#include "vsnet/geometry/gjk.h"
#include "vsnet/sim/proximity.h"

namespace vsnet {
namespace {

class ProximityTest : public test::PandaSuite {
 protected:
  Eigen::VectorXd random_q(std::mt19937& rng) const { return test::random_configuration(*model_, rng); }

  // Primitives scattered around the arm's reach, every kind.
  static std::vector<Obstacle> clutter(std::mt19937& rng, int count) {
    std::uniform_real_distribution<double> pos(-0.8, 0.8), z(0.0, 1.1), size(0.02, 0.25), ang(-3, 3);
    std::vector<Obstacle> out;
    for (int k = 0; k < count; ++k) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = Eigen::Vector3d(pos(rng), pos(rng), z(rng));
      pose.linear() = (Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
      out.push_back(test::numbered_primitive(k, pose, size, rng, 4));
    }
    return out;
  }

  // A voxel obstacle: a slab of 2 cm boxes with holes, as an octomap gives.
  static Obstacle voxels(std::mt19937& rng) {
    std::bernoulli_distribution keep(0.6);
    Obstacle o;
    o.name = "scan";
    for (int i = 0; i < 30; ++i)
      for (int j = 0; j < 30; ++j)
        for (int k = 0; k < 3; ++k)
          if (keep(rng)) {
            const Eigen::Vector3d c(0.1 + 0.02 * i, -0.3 + 0.02 * j, 0.3 + 0.02 * k);
            o.shapes.push_back(Shape::box(Eigen::Vector3d::Constant(0.02),
                                          Eigen::Isometry3d(Eigen::Translation3d(c))));
          }
    return o;
  }

  static std::map<std::pair<int, int>, ProximityPair> by_key(const std::vector<ProximityPair>& pairs) {
    std::map<std::pair<int, int>, ProximityPair> m;
    for (const ProximityPair& p : pairs) {
      EXPECT_TRUE(m.emplace(std::make_pair(p.link, p.obstacle), p).second) << "duplicate pair";
    }
    return m;
  }

  static void expect_same(const std::vector<ProximityPair>& fast, const std::vector<ProximityPair>& slow) {
    const auto a = by_key(fast), b = by_key(slow);
    ASSERT_EQ(a.size(), b.size());
    for (const auto& [key, p] : b) {
      const auto it = a.find(key);
      ASSERT_NE(it, a.end()) << "missing link " << key.first << " obstacle " << key.second;
      EXPECT_NEAR(it->second.distance, p.distance, 1e-12);
      EXPECT_LT((it->second.J_point - p.J_point).cwiseAbs().maxCoeff(), 1e-9);
    }
    for (std::size_t i = 1; i < fast.size(); ++i) EXPECT_LE(fast[i - 1].distance, fast[i].distance);
  }

  // The tree search's pairs at `poses` against the brute force's; returns
  // how many pairs there were.
  static int compare_with_brute_force(ProximityQuery& query, const Poses& poses) {
    std::vector<ProximityPair> fast, slow;
    query.update(poses, fast);
    query.update_brute_force(poses, slow);
    expect_same(fast, slow);
    return static_cast<int>(fast.size());
  }
};

// Issue 19: a tilted pole's box holds half the workcell, so the box bound
// lets it through to nearly every robot shape; its exact distance (an
// iteration) is then skipped when the capsule around its axis is already
// farther than the search's bound. Here every link sits inside a box (the
// nearest, at a negative distance) and the pole is beyond the cutoff: the
// pass computes the box's distances and no pole distance at all, and its
// pairs are still the brute force's.
TEST_F(ProximityTest, ACylinderFartherThanTheBoundCostsNoExactDistance) {
  const Eigen::Vector3d from(1.0, -1.0, 0.9), to(-1.0, 1.0, 1.9);
  const Eigen::Vector3d axis = (to - from).normalized();
  Eigen::Isometry3d pole_pose = Eigen::Isometry3d::Identity();
  pole_pose.translation() = 0.5 * (from + to);
  pole_pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  const Shape pole = Shape::cylinder(0.03, (to - from).norm(), pole_pose);
  const std::vector<Obstacle> obstacles = {
      {"room", {Shape::box(Eigen::Vector3d::Constant(3.0), Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.5)))}},
      {"pole", {pole}}};
  const double cutoff = 0.5;
  ProximityQuery query(*model_, Eigen::Isometry3d::Identity(), obstacles, false, cutoff);
  const Poses poses = model_->forward_kinematics(panda_fixture::ready());
  std::size_t shapes = 0;
  int through_the_box_bound = 0;
  for (std::size_t l = 0; l < model_->links().size(); ++l)
    for (const Shape& s : model_->links()[l].collision) {
      ++shapes;
      const Capsule c = to_capsule(s, poses[l]);
      EXPECT_GT(capsule_shape(c, pole).distance, cutoff);  // no pair, never a link's nearest
      through_the_box_bound += box_lower_bound(capsule_aabb(c), world_aabb(pole)) < cutoff;
    }
  ASSERT_GT(through_the_box_bound, 3);  // the box bound alone would compute these
  std::vector<ProximityPair> pairs, slow;
  query.update(poses, pairs);
  EXPECT_EQ(query.last_evaluations(), shapes);  // the room's, one per robot shape
  query.update_brute_force(poses, slow);
  expect_same(pairs, slow);
  for (const ProximityPair& p : pairs) EXPECT_EQ(p.obstacle, 0);
}

TEST_F(ProximityTest, TreeEqualsBruteForceInClutter) {
  std::mt19937 rng(11);
  int pairs_seen = 0;
  for (int scene = 0; scene < 20; ++scene) {
    const std::vector<Obstacle> obstacles = clutter(rng, 10);
    ProximityQuery query(*model_, Eigen::Isometry3d::Identity(), obstacles, true);
    // a random walk, so that the warm start carries from tick to tick
    Eigen::VectorXd q = random_q(rng);
    std::normal_distribution<double> step(0, 0.05);
    for (int t = 0; t < 25; ++t) {
      if (t % 10 == 0) q = random_q(rng);
      for (int i = 0; i < 7; ++i) q[i] += step(rng);
      pairs_seen += compare_with_brute_force(query, model_->forward_kinematics(q));
    }
  }
  EXPECT_GT(pairs_seen, 2000);
}

// The tree's prune test without the sqrt: box_gap2 and no_nearer decide as
// box_lower_bound >= bound does, on random boxes (apart, touching, nested)
// and bounds (negative, zero, a rounding away from the gap, infinite).
TEST(AabbTreeBounds, SquaredGapPrunesLikeTheLowerBound) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(-1.0, 1.0), w(0.0, 0.5);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int pruned = 0, kept = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d c(u(rng), u(rng), u(rng)), e(w(rng), w(rng), w(rng));
    const Eigen::AlignedBox3d a(c - e, c + e);
    const Eigen::Vector3d c2 = i % 7 == 0 ? c : Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d e2(w(rng), w(rng), w(rng));
    const Eigen::AlignedBox3d b(c2 - e2, c2 + e2);
    const double lower = box_lower_bound(a, b);
    for (double bound : {-kInf, -0.1, 0.0, 0.3 * u(rng) + 0.3, lower, std::nextafter(lower, kInf), kInf}) {
      const bool expected = lower >= bound, mine = no_nearer(box_gap2(a, b), bound);
      // a bound within rounding of the gap may go either way (bound^2 is
      // rounded, so is the sqrt); pruning is never wrong beyond that
      if (std::isfinite(bound) && std::isfinite(lower) && std::abs(lower - bound) <= 1e-15 * std::abs(bound))
        continue;
      ASSERT_EQ(mine, expected) << "box " << i << " bound " << bound;
      (expected ? pruned : kept) += 1;
    }
  }
  EXPECT_GT(pruned, 20000);
  EXPECT_GT(kept, 20000);
}

// Every link's minimum over every shape of every obstacle, by brute force
// (the Panda's shapes are capsules: the closed forms the query uses).
std::vector<double> brute_force_per_link(const RobotModel& model, const Poses& poses,
                                         const std::vector<Obstacle>& obstacles) {
  std::vector<double> out(model.links().size(), std::numeric_limits<double>::infinity());
  for (std::size_t l = 0; l < model.links().size(); ++l)
    for (const Shape& s : model.links()[l].collision)
      for (const Obstacle& o : obstacles)
        for (const Shape& other : o.shapes)
          out[l] = std::min(out[l], capsule_shape(to_capsule(s, poses[l]), other).distance);
  return out;
}

TEST_F(ProximityTest, PerLinkNearestIsTheBruteForceMinimumWithAndWithoutPairs) {
  std::mt19937 rng(21);
  int finite = 0;
  for (int scene = 0; scene < 12; ++scene) {
    // few obstacles, many (the tree over the obstacles is several levels deep), and voxels
    std::vector<Obstacle> obstacles = clutter(rng, scene % 3 == 0 ? 3 : scene % 3 == 1 ? 60 : 10);
    if (scene % 4 == 3) obstacles.push_back(voxels(rng));
    ProximityQuery with_pairs(*model_, Eigen::Isometry3d::Identity(), obstacles, true, 0.2);
    ProximityQuery nearest_only(*model_, Eigen::Isometry3d::Identity(), obstacles, false);
    Eigen::VectorXd q = random_q(rng);
    std::normal_distribution<double> step(0, 0.05);
    std::vector<ProximityPair> pairs;
    for (int t = 0; t < 20; ++t) {
      for (int i = 0; i < 7; ++i) q[i] += step(rng);
      const Poses poses = model_->forward_kinematics(q);
      with_pairs.update(poses, pairs);
      nearest_only.update_nearest(poses);
      const std::vector<double> expected = brute_force_per_link(*model_, poses, obstacles);
      for (std::size_t l = 0; l < expected.size(); ++l) {
        EXPECT_EQ(with_pairs.per_link()[l].distance, expected[l]) << "scene " << scene << " link " << l;
        EXPECT_EQ(nearest_only.per_link()[l].distance, expected[l]) << "scene " << scene << " link " << l;
        if (!std::isfinite(expected[l])) continue;
        ++finite;
        const ProximityQuery::LinkNearest& n = with_pairs.per_link()[l];
        ASSERT_GE(n.obstacle, 0);
        // the reported obstacle holds a shape at that distance
        double of_obstacle = std::numeric_limits<double>::infinity();
        for (const Shape& s : model_->links()[l].collision)
          for (const Shape& other : obstacles[n.obstacle].shapes)
            of_obstacle = std::min(of_obstacle, capsule_shape(to_capsule(s, poses[l]), other).distance);
        EXPECT_EQ(of_obstacle, expected[l]);
      }
    }
  }
  EXPECT_GT(finite, 1500);
}

TEST_F(ProximityTest, AMovingObstaclesPairsCarryItsPointsVelocity) {
  // a box turning about a vertical axis through c at w while c moves at v
  std::vector<Obstacle> obstacles = {
      {"box", {Shape::box(Eigen::Vector3d(0.2, 0.1, 0.3), Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.1, 0.4)))}},
      {"wall", {Shape::box(Eigen::Vector3d(0.05, 1.0, 1.0), Eigen::Isometry3d(Eigen::Translation3d(-0.5, 0, 0.5)))}}};
  obstacles[0].movable = true;
  ProximityQuery query(*model_, Eigen::Isometry3d::Identity(), obstacles, true);
  const Eigen::Vector3d c0(0.5, 0.1, 0.4), v(0.3, -0.2, 0.1), w(0.0, 0.0, 1.5);  // [m], [m/s], [rad/s]
  auto displacement = [&](double t) {
    // world <- t = 0: turn by w t about c0, then shift by v t
    return Eigen::Isometry3d(Eigen::Translation3d(c0 + v * t) * Eigen::AngleAxisd(w.norm() * t, w.normalized()) *
                             Eigen::Translation3d(-c0));
  };
  std::mt19937 rng(22);
  std::vector<ProximityPair> pairs;
  int checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const double t = 0.01 * trial, dt = 1e-6;
    query.set_obstacle_pose(0, displacement(t));
    query.set_obstacle_motion(0, displacement(t - dt), dt);
    query.update(model_->forward_kinematics(random_q(rng)), pairs);
    for (const ProximityPair& p : pairs) {
      if (p.obstacle != 0) {
        EXPECT_EQ(p.obstacle_velocity, Eigen::Vector3d::Zero()) << "static obstacles and the ground are at rest";
        continue;
      }
      const Eigen::Vector3d expected = v + w.cross(p.point_obstacle - (c0 + v * t));
      EXPECT_LT((p.obstacle_velocity - expected).norm(), 1e-5) << "trial " << trial;
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
  // a frame that saw it at rest
  query.set_obstacle_motion(0, displacement(0.3), 0.0);
  query.update(model_->forward_kinematics(random_q(rng)), pairs);
  for (const ProximityPair& p : pairs) EXPECT_EQ(p.obstacle_velocity, Eigen::Vector3d::Zero());
}

TEST_F(ProximityTest, TreeEqualsBruteForceOnVoxels) {
  std::mt19937 rng(12);
  std::vector<Obstacle> obstacles = {voxels(rng)};
  ProximityQuery query(*model_, Eigen::Isometry3d::Identity(), obstacles, false);
  int pairs_seen = 0;
  for (int t = 0; t < 60; ++t) pairs_seen += compare_with_brute_force(query, model_->forward_kinematics(random_q(rng)));
  EXPECT_GT(pairs_seen, 100);
}

TEST_F(ProximityTest, PairsAgreeWithGjkAndTheirJacobians) {
  std::mt19937 rng(13);
  const std::vector<Obstacle> obstacles = clutter(rng, 12);
  const Eigen::Isometry3d base(Eigen::Translation3d(0.05, -0.02, 0.0));
  ProximityQuery query(*model_, base, obstacles, true);
  std::vector<ProximityPair> pairs;
  int checked = 0;
  for (int t = 0; t < 40; ++t) {
    const Eigen::VectorXd q = random_q(rng);
    const Poses poses = model_->forward_kinematics(q);
    query.update(poses, pairs);
    for (const ProximityPair& p : pairs) {
      EXPECT_LT(p.distance, query.cutoff());
      EXPECT_NEAR(p.normal.norm(), 1.0, 1e-9);
      if (p.distance > 1e-4) {
        // separated: the witnesses are p.distance apart along the normal
        EXPECT_NEAR((p.point_robot - p.point_obstacle).norm(), p.distance, 1e-7);
        EXPECT_LT((p.point_robot - p.point_obstacle - p.distance * p.normal).norm(), 1e-6);
      }
      // the link's nearest shape against GJK over the obstacle's shapes
      double gjk = std::numeric_limits<double>::infinity();
      const Eigen::Isometry3d link_world = base * poses[p.link];
      for (const Shape& s : model_->links()[p.link].collision) {
        Shape w = s;
        w.pose = link_world * s.pose;
        if (p.obstacle == query.ground_index()) {
          const Shape slab = Shape::box(Eigen::Vector3d(1e3, 1e3, 1e3),
                                        Eigen::Isometry3d(Eigen::Translation3d(0, 0, -500)));
          gjk = std::min(gjk, gjk_distance(w, slab).distance);
        } else {
          for (const Shape& o : obstacles[p.obstacle].shapes) gjk = std::min(gjk, gjk_distance(w, o).distance);
        }
      }
      if (p.distance > 0.0) EXPECT_NEAR(p.distance, gjk, 2e-5) << "link " << p.link;
      // J_point: the witness point fixed on the link, by central differences
      const Eigen::Vector3d in_link = link_world.inverse() * p.point_robot;
      for (int j = 0; j < 7; ++j) {
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += 1e-6;
        qm[j] -= 1e-6;
        const Eigen::Vector3d fd = (base * model_->forward_kinematics(qp)[p.link] * in_link -
                                    base * model_->forward_kinematics(qm)[p.link] * in_link) / 2e-6;
        EXPECT_LT((fd - p.J_point.col(j)).norm(), 1e-6);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST_F(ProximityTest, GroundOnlyForLinksThatCanMoveVertically) {
  const std::vector<Obstacle> none;
  ProximityQuery query(*model_, Eigen::Isometry3d::Identity(), none, true);
  EXPECT_TRUE(query.active());
  EXPECT_FALSE(query.ground_link(model_->link_index("panda_link0")));
  EXPECT_FALSE(query.ground_link(model_->link_index("panda_link1")));  // turns about z only
  EXPECT_TRUE(query.ground_link(model_->link_index("panda_link2")));
  EXPECT_TRUE(query.ground_link(model_->link_index("panda_hand")));
  // the hand low over the floor: a ground pair with an upward normal
  Eigen::VectorXd q(7);
  q << 0, 0.9, 0, -1.2, 0, 2.1, 0.785;
  std::vector<ProximityPair> pairs;
  query.update(model_->forward_kinematics(q), pairs);
  bool hand = false;
  for (const ProximityPair& p : pairs) {
    EXPECT_EQ(p.obstacle, query.ground_index());
    EXPECT_NE(p.link, model_->link_index("panda_link1"));
    EXPECT_LT((p.normal - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
    EXPECT_NEAR(p.point_obstacle.z(), 0.0, 1e-12);
    hand = hand || p.link == model_->link_index("panda_hand");
  }
  EXPECT_TRUE(hand);
  // without a ground and obstacles there is nothing to ask
  EXPECT_FALSE(ProximityQuery(*model_, Eigen::Isometry3d::Identity(), none, false).active());
}

}  // namespace
}  // namespace vsnet
