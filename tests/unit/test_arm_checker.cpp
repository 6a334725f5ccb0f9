// The whole-arm checker against independent oracles: ClearanceMonitor's exact
// distances (the robot model's own forward kinematics), the ground and the
// self pairs by geometry/distance.h directly, dense sampling of motions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "vsnet/geometry/distance.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/planning/arm_checker.h"
#include "vsnet/planning/arm_kernels.h"
#include "vsnet/sim/monitors.h"
#include "vsnet/sim/sim_world.h"

#include "panda_fixture.h"

namespace vsnet::planning {
namespace {

const RobotModel& panda() {
  static const RobotModel model = panda_fixture::panda();
  return model;
}

Eigen::VectorXd random_q(std::mt19937& rng) {
  Eigen::VectorXd q(panda().dof());
  for (int i = 0; i < q.size(); ++i) {
    const JointLimits& l = panda().limits()[i];
    q[i] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
  }
  return q;
}

Eigen::Isometry3d random_pose(std::mt19937& rng, double reach) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(reach * u(rng), reach * u(rng), 0.6 + 0.6 * u(rng));
  pose.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  return pose;
}

// `count` primitives of every type, sized 2-20 cm, around the arm.
std::vector<Obstacle> random_scene(std::mt19937& rng, int count) {
  std::uniform_real_distribution<double> size(0.02, 0.2);
  std::vector<Obstacle> scene;
  for (int i = 0; i < count; ++i) {
    const Eigen::Isometry3d pose = random_pose(rng, 0.8);
    Obstacle o;
    o.name = "obstacle" + std::to_string(i);
    switch (i % 4) {
      case 0: o.shapes.push_back(Shape::sphere(size(rng), pose)); break;
      case 1: o.shapes.push_back(Shape::box(Eigen::Vector3d(size(rng), size(rng), 2 * size(rng)), pose)); break;
      case 2: o.shapes.push_back(Shape::cylinder(size(rng), 2 * size(rng), pose)); break;
      default: o.shapes.push_back(Shape::capsule(0.5 * size(rng), 2 * size(rng), pose)); break;
    }
    scene.push_back(o);
  }
  return scene;
}

Eigen::Isometry3d random_base(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(u(rng), u(rng), 0.0);
  base.linear() = Eigen::AngleAxisd(10 * u(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return base;
}

// Everything config_free checks, from the model's own kinematics and the
// monitor: the minimum over obstacles (ClearanceMonitor), the ground (links
// beyond joint 1) and Franka's self pairs.
struct Oracle {
  ClearanceMonitor monitor;
  Eigen::Isometry3d base;
  LinkPairs pairs = default_self_collision_pairs(panda());
  Oracle(const Eigen::Isometry3d& b, const std::vector<Obstacle>& scene) : monitor(panda(), b, scene), base(b) {}

  double obstacles(const Eigen::VectorXd& q) { return monitor.update(panda().forward_kinematics(q)).distance; }
  double everything(const Eigen::VectorXd& q) {
    const Poses poses = panda().forward_kinematics(q);
    double best = monitor.update(poses).distance;
    auto capsules_of = [&](int link) {
      std::vector<Capsule> out;
      for (const Shape& s : panda().links()[link].collision) out.push_back(to_capsule(s, base * poses[link]));
      return out;
    };
    for (std::size_t l = 0; l < panda().links().size(); ++l) {
      const std::string& name = panda().links()[l].name;
      if (name == "panda_link0" || name == "panda_link1") continue;  // they cannot move down
      for (const Capsule& c : capsules_of(static_cast<int>(l))) best = std::min(best, capsule_ground(c).distance);
    }
    for (const auto& [a, b] : pairs)
      for (const Capsule& ca : capsules_of(panda().link_index(a)))
        for (const Capsule& cb : capsules_of(panda().link_index(b)))
          best = std::min(best, capsule_capsule(ca, cb).distance);
    return best;
  }
};

TEST(ArmKernels, SinesAndCosinesAreThoseOfTheStandardLibrary) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  std::vector<double> x(4096), s(4096), c(4096);
  for (double& v : x) v = u(rng);
  const double special[] = {0.0, M_PI / 4, -M_PI / 2, M_PI, 3.7525, -3.0718, 2.8973, -M_PI / 4};
  std::copy(std::begin(special), std::end(special), x.begin());
  for (const char* name : {"scalar", "avx2", "avx512"}) {
    const Kernels kernels = pick_kernels(name);
    for (std::size_t i = 0; i < x.size(); i += kLaneBlock) kernels.sincos(&x[i], &s[i], &c[i]);
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_NEAR(s[i], std::sin(x[i]), 4e-16) << name << " " << x[i];
      EXPECT_NEAR(c[i], std::cos(x[i]), 4e-16) << name << " " << x[i];
    }
  }
}

TEST(ArmKinematics, CapsulesFollowTheRobotModel) {
  std::mt19937 rng(1);
  const Eigen::Isometry3d base = random_base(rng);
  ArmKinematics kin(panda(), base);
  Poses poses(panda().links().size());
  std::vector<double> ends(6 * kin.capsule_count());
  const int n = kin.capsule_count();
  const CapsuleFrame frame{&ends[0], &ends[n], &ends[2 * n], &ends[3 * n], &ends[4 * n], &ends[5 * n]};
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = random_q(rng);
    kin.capsule_ends(q.data(), poses, frame);
    const Poses reference = panda().forward_kinematics(q);
    int c = 0;
    for (std::size_t l = 0; l < panda().links().size(); ++l)
      for (const Shape& s : panda().links()[l].collision) {
        const Capsule cap = to_capsule(s, base * reference[l]);
        // the URDF's capsules may run either way along their axis
        const Eigen::Vector3d a(frame.ax[c], frame.ay[c], frame.az[c]), b(frame.bx[c], frame.by[c], frame.bz[c]);
        EXPECT_LT(std::min((a - cap.a).norm() + (b - cap.b).norm(), (a - cap.b).norm() + (b - cap.a).norm()), 1e-12);
        EXPECT_DOUBLE_EQ(kin.capsules()[c].radius, cap.radius);
        ++c;
      }
    EXPECT_EQ(c, kin.capsule_count());
  }
}

TEST(ArmKinematics, NoCapsulePointMovesFartherThanTheReachBound) {
  std::mt19937 rng(2);
  ArmKinematics kin(panda(), Eigen::Isometry3d::Identity());
  Poses pa(panda().links().size()), pb(panda().links().size());
  std::normal_distribution<double> g(0.0, 1.0);
  double tightest = 0.0;  // the largest displacement / bound seen
  for (int trial = 0; trial < 3000; ++trial) {
    const Eigen::VectorXd qa = random_q(rng);
    Eigen::VectorXd dq(7);
    for (int i = 0; i < 7; ++i) dq[i] = 0.3 * g(rng);
    kin.link_poses(qa.data(), pa);
    const Eigen::VectorXd qb = qa + dq;
    kin.link_poses(qb.data(), pb);
    for (int c = 0; c < kin.capsule_count(); ++c) {
      const LinkCapsule& cap = kin.capsules()[c];
      double bound = 0.0;
      for (int i = 0; i < 7; ++i) bound += std::abs(dq[i]) * kin.reach(i, c);
      // surface points: both ends pushed out along random directions
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d dir = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
        const Eigen::Vector3d local = (k % 2 ? cap.a : cap.b) + cap.radius * dir;
        const double moved = (pb[cap.link] * local - pa[cap.link] * local).norm();
        EXPECT_LE(moved, bound + 1e-12);
        if (bound > 0) tightest = std::max(tightest, moved / bound);
      }
    }
  }
  EXPECT_GT(tightest, 0.5);  // the bound is not vacuous
}

// Lane arrays of one shape per obstacle (kernel order: the shapes are sorted by type).
struct TestLanes {
  std::vector<std::vector<double>> columns;
  ObstacleLanes lanes;
  std::vector<Shape> order;  // the shapes in slot order
  double* column(int n) {
    columns.emplace_back(std::max(n, 1), 0.0);
    return columns.back().data();
  }
  explicit TestLanes(const std::vector<Obstacle>& scene) {
    columns.reserve(64);
    for (Shape::Type type : {Shape::Type::Sphere, Shape::Type::Capsule, Shape::Type::Box, Shape::Type::Cylinder})
      for (const Obstacle& o : scene)
        if (o.shapes[0].type == type) order.push_back(o.shapes[0]);
    auto count = [&](Shape::Type t) {
      return static_cast<int>(std::count_if(order.begin(), order.end(), [t](const Shape& s) { return s.type == t; }));
    };
    const int ns = count(Shape::Type::Sphere), nc = count(Shape::Type::Capsule), nb = count(Shape::Type::Box),
              ny = count(Shape::Type::Cylinder);
    double* f[15];
    for (int i = 0; i < 4; ++i) f[i] = column(ns);
    lanes.sx = f[0], lanes.sy = f[1], lanes.sz = f[2], lanes.sr = f[3], lanes.spheres = ns;
    for (int k = 0; k < ns; ++k) {
      for (int i = 0; i < 3; ++i) f[i][k] = order[k].pose.translation()[i];
      f[3][k] = order[k].radius;
    }
    for (int i = 0; i < 8; ++i) f[i] = column(nc);
    lanes.cex = f[0], lanes.cey = f[1], lanes.cez = f[2], lanes.cfx = f[3], lanes.cfy = f[4], lanes.cfz = f[5];
    lanes.cr = f[6], lanes.cinv = f[7], lanes.capsules = nc;
    for (int k = 0; k < nc; ++k) {
      const Capsule d = to_capsule(order[ns + k], Eigen::Isometry3d::Identity());
      for (int i = 0; i < 3; ++i) f[i][k] = d.a[i], f[3 + i][k] = d.b[i];
      f[6][k] = d.radius, f[7][k] = 1.0 / (d.b - d.a).squaredNorm();
    }
    for (int i = 0; i < 15; ++i) f[i] = column(nb);
    lanes.bx = f[0], lanes.by = f[1], lanes.bz = f[2], lanes.u0x = f[3], lanes.u0y = f[4], lanes.u0z = f[5];
    lanes.u1x = f[6], lanes.u1y = f[7], lanes.u1z = f[8], lanes.u2x = f[9], lanes.u2y = f[10], lanes.u2z = f[11];
    lanes.hx = f[12], lanes.hy = f[13], lanes.hz = f[14], lanes.boxes = nb;
    for (int k = 0; k < nb; ++k) {
      const Shape& s = order[ns + nc + k];
      for (int i = 0; i < 3; ++i) {
        f[i][k] = s.pose.translation()[i];
        for (int ax = 0; ax < 3; ++ax) f[3 + 3 * ax + i][k] = s.pose.linear()(i, ax);
        f[12 + i][k] = 0.5 * s.size[i];
      }
    }
    for (int i = 0; i < 8; ++i) f[i] = column(ny);
    lanes.yx = f[0], lanes.yy = f[1], lanes.yz = f[2], lanes.wx = f[3], lanes.wy = f[4], lanes.wz = f[5];
    lanes.yh = f[6], lanes.yr = f[7], lanes.cylinders = ny;
    for (int k = 0; k < ny; ++k) {
      const Shape& s = order[ns + nc + nb + k];
      for (int i = 0; i < 3; ++i) f[i][k] = s.pose.translation()[i], f[3 + i][k] = s.pose.linear()(i, 2);
      f[6][k] = 0.5 * s.length, f[7][k] = s.radius;
    }
    // the obstacles' bounds: the kernels compare groups of capsules with them first
    for (int i = 0; i < 6; ++i) lanes.bounds[i] = column(static_cast<int>(order.size()));
    for (std::size_t k = 0; k < order.size(); ++k) {
      const Eigen::AlignedBox3d box = world_aabb(order[k]);
      for (int i = 0; i < 3; ++i)
        const_cast<double*>(lanes.bounds[i])[k] = box.min()[i], const_cast<double*>(lanes.bounds[3 + i])[k] = box.max()[i];
    }
  }
};

// Random capsules (one per lane) against random primitives, many near contact.
TEST(ArmKernels, EveryKernelBoundsTheExactDistanceFromBelow) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.01, 0.3);
  const char* names[] = {"scalar", "avx2", "avx512"};
  constexpr int kCapsules = 16;  // two AVX-512 blocks
  int tight = 0, pairs_seen = 0;
  const double inf = std::numeric_limits<double>::infinity();
  for (int trial = 0; trial < 100; ++trial) {
    const std::vector<Obstacle> scene = random_scene(rng, 16);
    const TestLanes obstacles(scene);
    std::vector<double> col(8 * kCapsules);
    std::vector<Capsule> caps;
    for (int c = 0; c < kCapsules; ++c) {
      const Eigen::Vector3d a(0.8 * u(rng), 0.8 * u(rng), 0.6 + 0.6 * u(rng));
      const Eigen::Vector3d b = c % 5 == 0 ? a : Eigen::Vector3d(a + size(rng) * Eigen::Vector3d(u(rng), u(rng), u(rng)));
      caps.push_back({a, b, 0.5 * size(rng)});
      for (int i = 0; i < 3; ++i) col[i * kCapsules + c] = a[i], col[(3 + i) * kCapsules + c] = b[i];
      col[6 * kCapsules + c] = caps.back().radius;
      const double len2 = (b - a).squaredNorm();
      col[7 * kCapsules + c] = len2 > 0 ? 1.0 / len2 : 0.0;
    }
    const double* p = col.data();
    // the groups' bounds, as the checker computes them
    double group[2][6];
    for (int g = 0; g < 2; ++g) {
      Eigen::AlignedBox3d box;
      for (int c = 8 * g; c < 8 * (g + 1); ++c) box.extend(capsule_aabb(caps[c]));
      for (int i = 0; i < 3; ++i) group[0][3 * g + i] = box.min()[i], group[1][3 * g + i] = box.max()[i];
    }
    CapsuleLanes lanes{p, p + 16, p + 32, p + 48, p + 64, p + 80, p + 96, p + 112, kCapsules};
    lanes.group_lo = group[0];
    lanes.group_hi = group[1];
    const int total = obstacles.lanes.total();
    std::vector<double> tight_values;
    for (int k = 0; k < 3; ++k) {
      // below any loose_above the cheap first tests must give lower bounds too
      for (double loose : {-1.0, 0.0, 0.05, 0.3, inf}) {
        std::vector<double> out(static_cast<std::size_t>(total) * kCapsules);
        ASSERT_EQ(pick_kernels(names[k]).row(lanes, obstacles.lanes, {loose, -inf}, 0, out.data()), total);
        for (int o = 0; o < total; ++o)
          for (int c = 0; c < kCapsules; ++c) {
            const double exact = capsule_shape(caps[c], obstacles.order[o]).distance;
            const double value = out[o * kCapsules + c];
            EXPECT_LE(value, exact + 1e-12) << names[k] << " " << to_string(obstacles.order[o].type) << " loose " << loose;
            if (loose == inf && k == 0) {
              tight_values.push_back(value);
              ++pairs_seen;
              if (value > exact - 1e-3) ++tight;
              const Shape::Type t = obstacles.order[o].type;
              if (t == Shape::Type::Sphere || t == Shape::Type::Capsule) EXPECT_NEAR(value, exact, 1e-12);
            } else if (loose == inf) {
              // closed forms agree to rounding; the iterated bounds of boxes and
              // cylinders drift a little further (the SIMD files contract to FMA)
              const Shape::Type t = obstacles.order[o].type;
              const bool closed = t == Shape::Type::Sphere || t == Shape::Type::Capsule;
              EXPECT_NEAR(value, tight_values[o * kCapsules + c], closed ? 1e-12 : 1e-6) << names[k];
            }
          }
      }
      // the early exit stops after the first row with a lane below the threshold
      std::vector<double> out(static_cast<std::size_t>(total) * kCapsules);
      const int stopped = pick_kernels(names[k]).row(lanes, obstacles.lanes, {0.02, 0.02}, 0, out.data());
      for (int o = 0; o + 1 < stopped; ++o)
        for (int c = 0; c < kCapsules; ++c) EXPECT_GE(out[o * kCapsules + c], 0.02);
      if (stopped < total) {
        double low = inf;
        for (int c = 0; c < kCapsules; ++c) low = std::min(low, out[(stopped - 1) * kCapsules + c]);
        EXPECT_LT(low, 0.02);
      }
    }
  }
  // the boxes' and cylinders' bounds are mostly within a millimetre of the distance
  EXPECT_GT(tight, 0.9 * pairs_seen);
}

TEST(ArmKernels, TheWidestIsPickedAndScalarCanBeForced) {
  EXPECT_STREQ(pick_kernels("scalar").name, "scalar");
  const Kernels widest = pick_kernels("");
  if (__builtin_cpu_supports("avx512f")) EXPECT_STREQ(widest.name, "avx512");
  EXPECT_STREQ(pick_kernels("avx2").name, __builtin_cpu_supports("avx2") ? "avx2" : "scalar");
}

// The scenes run with every kernel (the parameter: its name).
class ArmCheckerScenes : public ::testing::TestWithParam<const char*> {
 protected:
  static ArmChecker checker_for(const Eigen::Isometry3d& base, const std::vector<Obstacle>& scene) {
    CheckerOptions options;
    options.kernel = GetParam();
    return ArmChecker(panda(), base, scene, options);
  }
};

TEST_P(ArmCheckerScenes, ClearanceIsTheMonitorsExactDistance) {
  std::mt19937 rng(4);
  for (int scene_index = 0; scene_index < 20; ++scene_index) {
    const Eigen::Isometry3d base = random_base(rng);
    const std::vector<Obstacle> scene = random_scene(rng, 10);
    ArmChecker checker = checker_for(base, scene);
    ASSERT_STREQ(checker.kernel_name(), GetParam());
    Oracle oracle(base, scene);
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = random_q(rng);
      EXPECT_NEAR(checker.clearance(q), oracle.obstacles(q), 1e-9);
    }
  }
}

TEST_P(ArmCheckerScenes, ConfigFreeIsExactlyTheMarginTestOfTheExactDistances) {
  std::mt19937 rng(5);
  int free = 0, blocked = 0;
  for (int scene_index = 0; scene_index < 30; ++scene_index) {
    const Eigen::Isometry3d base = random_base(rng);
    const std::vector<Obstacle> scene = random_scene(rng, 4 + scene_index % 12);
    ArmChecker checker = checker_for(base, scene);
    Oracle oracle(base, scene);
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = random_q(rng);
      const double exact = oracle.everything(q);
      for (double margin : {0.0, 0.005, 0.02, 0.05}) {
        const bool verdict = checker.config_free(q, margin);
        // never free below the margin; never blocked clearly above it
        if (exact < margin - 1e-9) EXPECT_FALSE(verdict) << "exact " << exact << " margin " << margin;
        if (exact > margin + 1e-9) EXPECT_TRUE(verdict) << "exact " << exact << " margin " << margin;
        (verdict ? free : blocked)++;
      }
    }
  }
  EXPECT_GT(free, 1000);
  EXPECT_GT(blocked, 1000);
}

TEST_P(ArmCheckerScenes, MotionFreeHoldsOnDenseSamplesOfTheSegment) {
  std::mt19937 rng(6);
  std::normal_distribution<double> g(0.0, 1.0);
  int certified = 0, dense_free = 0;
  for (int scene_index = 0; scene_index < 12; ++scene_index) {
    const Eigen::Isometry3d base = random_base(rng);
    const std::vector<Obstacle> scene = random_scene(rng, 10);
    ArmChecker checker = checker_for(base, scene);
    Oracle oracle(base, scene);
    for (int trial = 0; trial < 40; ++trial) {
      const double margin = trial % 2 ? 0.01 : 0.0;
      const Eigen::VectorXd qa = random_q(rng);
      Eigen::VectorXd dq(7);
      for (int i = 0; i < 7; ++i) dq[i] = g(rng);
      const Eigen::VectorXd qb = qa + dq.normalized() * 0.5;
      if (!checker.config_free(qa, margin)) continue;
      const bool verdict = checker.motion_free(qa, qb, margin);
      double lowest = std::numeric_limits<double>::infinity();
      for (int k = 0; k <= 1000; ++k) lowest = std::min(lowest, oracle.everything(qa + (k / 1000.0) * (qb - qa)));
      if (verdict) {
        ++certified;
        EXPECT_GE(lowest, margin - 1e-9);
      }
      if (lowest > margin + 2e-3) {
        ++dense_free;
        EXPECT_TRUE(verdict) << "a motion 2 mm clear of its margin everywhere was not certified";
      }
    }
  }
  EXPECT_GT(certified, 50);
  EXPECT_GT(dense_free, 50);
}

// Movable obstacles placed anywhere (the net's view of a moving world): the
// checker's clearance is the exact clearance of a monitor built with them
// already there, config_free its margin test, the nearest pair theirs; in
// the dense kernels' lanes and in the tree (more than dense_limit shapes).
TEST_P(ArmCheckerScenes, MovedObstaclesAnswerAsTheExactClearanceThere) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int blocked = 0, checked = 0;
  for (int scene_index = 0; scene_index < 12; ++scene_index) {
    const Eigen::Isometry3d base = random_base(rng);
    std::vector<Obstacle> scene = random_scene(rng, 10);
    for (std::size_t o = 0; o < scene.size(); o += 2) scene[o].movable = true;  // half of them move
    CheckerOptions options;
    options.kernel = GetParam();
    options.dense_limit = scene_index % 3 == 2 ? 0 : 512;
    ArmChecker checker(panda(), base, scene, options);
    std::vector<Obstacle> there = scene;  // the scene as moved, for a fresh oracle
    for (int move = 0; move < 6; ++move) {
      for (std::size_t o = 0; o < scene.size(); ++o) {
        // a displacement of the t = 0 pose: a turn about a point near the arm and a shift
        Eigen::Isometry3d d = Eigen::Isometry3d::Identity();
        d.translation() = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 0.2 * u(rng));
        d.linear() = Eigen::AngleAxisd(u(rng), Eigen::Vector3d(u(rng), u(rng), 1.0).normalized()).toRotationMatrix();
        checker.set_obstacle_pose(static_cast<int>(o), d);  // ignored for the static ones
        if (!scene[o].movable) continue;
        for (std::size_t k = 0; k < scene[o].shapes.size(); ++k) there[o].shapes[k].pose = d * scene[o].shapes[k].pose;
      }
      Oracle oracle(base, there);
      for (int trial = 0; trial < 40; ++trial) {
        const Eigen::VectorXd q = random_q(rng);
        const double exact = oracle.obstacles(q);
        EXPECT_NEAR(checker.clearance(q), exact, 1e-9) << "scene " << scene_index << " move " << move;
        const double everything = oracle.everything(q);
        for (double margin : {0.0, 0.02})
          if (std::abs(everything - margin) > 1e-7) EXPECT_EQ(checker.config_free(q, margin), everything >= margin);
        blocked += everything < 0.0;
        ++checked;
      }
    }
  }
  EXPECT_GT(blocked, 100);
  EXPECT_GT(checked - blocked, 100);
}

// A static obstacle never moves, whatever is asked.
TEST(ArmChecker, AStaticObstacleStaysWhereItWas) {
  std::mt19937 rng(18);
  const std::vector<Obstacle> scene = random_scene(rng, 6);  // none movable
  ArmChecker checker(panda(), Eigen::Isometry3d::Identity(), scene);
  Oracle oracle(Eigen::Isometry3d::Identity(), scene);
  const Eigen::Isometry3d far(Eigen::Translation3d(5.0, 5.0, 5.0));
  for (int o = -1; o <= static_cast<int>(scene.size()); ++o) checker.set_obstacle_pose(o, far);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = random_q(rng);
    EXPECT_NEAR(checker.clearance(q), oracle.obstacles(q), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, ArmCheckerScenes,
                         ::testing::Values("scalar", __builtin_cpu_supports("avx2") ? "avx2" : "scalar",
                                           __builtin_cpu_supports("avx512f") ? "avx512" : "scalar"));

// A thin wall between two free configurations: sampling the ends is not enough.
TEST(ArmChecker, AMotionThroughAThinWallIsNotFree) {
  Obstacle wall;
  wall.name = "wall";
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.6, 0.0, 0.5);  // 5 mm thick, in the plane y = 0, x > 0.2
  wall.shapes.push_back(Shape::box(Eigen::Vector3d(0.8, 0.005, 1.0), pose));
  ArmChecker checker(panda(), Eigen::Isometry3d::Identity(), {wall});
  Eigen::VectorXd qa(7), qb(7);
  qa << 0.7, 0.3, 0, -1.8, 0, 2.1, 0.8;  // the arm on one side of the wall ...
  qb = qa;
  qb[0] = -0.7;  // ... and on the other
  ASSERT_TRUE(checker.config_free(qa, 0.005)) << checker.closest_pair(qa) << " " << checker.nearest(qa).distance;
  ASSERT_TRUE(checker.config_free(qb, 0.005)) << checker.closest_pair(qb);
  EXPECT_FALSE(checker.motion_free(qa, qb, 0.0));
  Oracle oracle(Eigen::Isometry3d::Identity(), {wall});
  double lowest = 1.0;
  for (int k = 0; k <= 200; ++k) lowest = std::min(lowest, oracle.everything(qa + k / 200.0 * (qb - qa)));
  EXPECT_LT(lowest, 0.0);
}

TEST(ArmChecker, TheTreeAnswersAsTheDenseKernels) {
  std::mt19937 rng(7);
  const std::vector<Obstacle> scene = random_scene(rng, 40);
  CheckerOptions tree_options;
  tree_options.dense_limit = 0;
  ArmChecker dense(panda(), Eigen::Isometry3d::Identity(), scene);
  ArmChecker tree(panda(), Eigen::Isometry3d::Identity(), scene, tree_options);
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::VectorXd q = random_q(rng);
    EXPECT_NEAR(dense.clearance(q), tree.clearance(q), 1e-12);
    EXPECT_EQ(dense.config_free(q, 0.01), tree.config_free(q, 0.01));
    const Eigen::VectorXd q2 = q + 0.1 * Eigen::VectorXd::Ones(7);
    EXPECT_EQ(dense.motion_free(q, q2, 0.0), tree.motion_free(q, q2, 0.0));
  }
}

TEST(ArmChecker, ClosestPairNamesTheLinkAndTheObstacle) {
  Eigen::VectorXd ready(7);
  ready << 0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4;
  Obstacle ball;
  ball.name = "ball";
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.307, 0.0, 0.30);  // below the hand's TCP (z 0.487)
  ball.shapes.push_back(Shape::sphere(0.05, pose));
  ArmChecker checker(panda(), Eigen::Isometry3d::Identity(), {ball});
  const NearestPair n = checker.nearest(ready);
  EXPECT_EQ(n.text, "panda_hand / ball");
  EXPECT_EQ(n.kind, NearestPair::Kind::Obstacle);
  EXPECT_NEAR(n.distance, checker.clearance(ready), 1e-12);
  EXPECT_TRUE(checker.config_free(ready, 0.0));
  EXPECT_FALSE(checker.config_free(ready, n.distance + 1e-6));
}

TEST(ArmChecker, WithoutObstaclesTheClearanceIsInfiniteAndTheGroundStillCounts) {
  ArmChecker checker(panda(), Eigen::Isometry3d::Identity(), {});
  Eigen::VectorXd ready(7);
  ready << 0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4;
  EXPECT_EQ(checker.clearance(ready), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(checker.config_free(ready, 0.02));
  Eigen::VectorXd down = ready;
  down[1] = 1.7;  // the shoulder forward: the hand below the floor
  down[3] = -0.1;
  EXPECT_FALSE(checker.config_free(down, 0.0));
  EXPECT_NE(checker.closest_pair(down).find("/ ground"), std::string::npos);
  CheckerOptions no_ground;
  no_ground.ground = false;
  no_ground.self_collision = false;
  EXPECT_TRUE(ArmChecker(panda(), Eigen::Isometry3d::Identity(), {}, no_ground).config_free(down, 0.0));
}

TEST(ArmChecker, ANonFiniteConfigurationIsNeverFree) {
  std::mt19937 rng(8);
  ArmChecker checker(panda(), Eigen::Isometry3d::Identity(), random_scene(rng, 10));
  Eigen::VectorXd q(7);
  q << 0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4;
  Eigen::VectorXd bad = q;
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(checker.config_free(bad, 0.0));
  EXPECT_FALSE(checker.motion_free(q, bad, 0.0));
  EXPECT_FALSE(checker.motion_free(bad, q, 0.0));
  EXPECT_TRUE(std::isnan(checker.clearance(bad)));
  bad[3] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(checker.config_free(bad, 0.0));
  EXPECT_FALSE(checker.config_free(q, std::numeric_limits<double>::quiet_NaN()));
}

}  // namespace
}  // namespace vsnet::planning
