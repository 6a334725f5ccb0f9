// The Bullet multibody Panda: FK agreement, velocity tracking, gravity
// torques; OctoMap obstacles.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <random>

#include <octomap/OcTree.h>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include "vsnet/model/robot_model.h"
#include "vsnet/sim/monitors.h"
#include "vsnet/sim/sim_world.h"
#include "vsnet/world/obstacle.h"

#include "panda_fixture.h"
#include "temp_dir.h"

namespace vsnet {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

using panda_fixture::panda;
using panda_fixture::ready;

Isometry3d some_base() {
  Isometry3d base = Isometry3d::Identity();
  base.linear() = Eigen::AngleAxisd(0.3, Vector3d::UnitZ()).toRotationMatrix();
  base.translation() = Vector3d(0.1, -0.2, 0.05);
  return base;
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(SimWorld, LinkPosesEqualForwardKinematics) {
  const RobotModel model = panda();
  const Isometry3d base = some_base();
  SimWorld sim(model, base, {});
  std::mt19937 rng(11);
  double worst_pos = 0.0, worst_rot = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    VectorXd q(7);
    for (int j = 0; j < 7; ++j) {
      const JointLimits& lim = model.limits()[j];
      q[j] = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
    }
    sim.reset(q);
    const Poses fk = model.forward_kinematics(q);
    for (std::size_t k = 0; k < fk.size(); ++k) {
      const Isometry3d expected = base * fk[k];
      const Isometry3d actual = sim.link_pose(static_cast<int>(k));
      worst_pos = std::max(worst_pos, (expected.translation() - actual.translation()).norm());
      worst_rot = std::max(worst_rot, angle_between(expected.linear(), actual.linear()));
    }
  }
  std::printf("FK vs Bullet over 200 q, all %zu links: %.3g m, %.3g rad\n", model.links().size(),
              worst_pos, worst_rot);
  EXPECT_LT(worst_pos, 1e-6);
  EXPECT_LT(worst_rot, 1e-6);
}

TEST(SimWorld, LinkPosesFollowTheMeasuredStateWhileMoving) {
  const RobotModel model = panda();
  const Isometry3d base = some_base();
  SimWorld sim(model, base, {});
  sim.reset(ready());
  VectorXd cmd = VectorXd::Constant(7, 0.2);
  for (int i = 0; i < 100; ++i) sim.step(cmd);
  const Poses fk = model.forward_kinematics(sim.q());
  for (std::size_t k = 0; k < fk.size(); ++k) {
    EXPECT_LT(((base * fk[k]).translation() - sim.link_pose(static_cast<int>(k)).translation()).norm(), 1e-9);
  }
}

struct TrackingError {
  double dq = 0.0;  // [rad/s] max |dq - cmd|
  double q = 0.0;   // [rad] max |q - integral of cmd|
};

// Per joint a sinusoid starting at 0 from the ready pose, for 4 s.
TrackingError track_sinusoids(const SimOptions& options) {
  const RobotModel model = panda();
  SimWorld sim(model, Isometry3d::Identity(), {}, options);
  const VectorXd q0 = ready();
  sim.reset(q0);
  const double amp[7] = {0.6, -0.5, 0.6, 0.5, -0.8, 0.7, 0.9};  // [rad/s]
  const double freq[7] = {0.5, 0.4, 0.6, 0.5, 0.7, 0.6, 0.8};   // [Hz]
  const double dt = sim.dt();
  VectorXd cmd(7), q_ref = q0;
  TrackingError e;
  for (int k = 1; k <= 4000; ++k) {
    const double t = k * dt;
    for (int j = 0; j < 7; ++j) cmd[j] = amp[j] * std::sin(2 * M_PI * freq[j] * t);
    sim.step(cmd);
    q_ref += cmd * dt;  // what an ideal joint-velocity interface integrates
    e.dq = std::max(e.dq, (sim.dq() - cmd).cwiseAbs().maxCoeff());
    e.q = std::max(e.q, (sim.q() - q_ref).cwiseAbs().maxCoeff());
  }
  return e;
}

TEST(SimWorld, TracksASmoothVelocityProfile) {
  for (int iterations : {10, 20, 50}) {
    SimOptions o;
    o.solver = SimOptions::Solver::GaussSeidel;
    o.solver_iterations = iterations;
    const TrackingError e = track_sinusoids(o);
    std::printf("  (Gauss-Seidel, %d iterations: max |dq - cmd| = %.3g rad/s, max |q - int cmd| = %.3g rad)\n",
                iterations, e.dq, e.q);
  }
  const TrackingError e = track_sinusoids(SimOptions{});
  std::printf("velocity tracking over 4 s, default options: max |dq - cmd| = %.3g rad/s, "
              "max |q - int cmd| = %.3g rad\n", e.dq, e.q);
  RecordProperty("max_dq_error", std::to_string(e.dq));
  RecordProperty("max_q_error", std::to_string(e.q));
  // measured 1.1e-16 rad/s and 2.2e-16 rad with the MLCP solver
  EXPECT_LT(e.dq, 1e-9);
  EXPECT_LT(e.q, 1e-9);
}

TEST(SimWorld, GravityTorquesAtReadyMatchPandaFacts) {
  const RobotModel model = panda();
  SimWorld sim(model, Isometry3d::Identity(), {});
  sim.reset(ready());
  const VectorXd zero = VectorXd::Zero(7);
  for (int i = 0; i < 500; ++i) sim.step(zero);
  VectorXd expected(7);
  expected << 0, -3.99, -0.64, 22.01, 0.63, 2.28, 0;  // [Nm] panda-facts.md, with hand and fingers
  const VectorXd tau = sim.joint_torques();
  std::printf("gravity torques at ready [Nm]:");
  for (int j = 0; j < 7; ++j) std::printf(" %.3f", tau[j]);
  std::printf("  max error %.3f Nm; drift %.2g rad\n", (tau - expected).cwiseAbs().maxCoeff(),
              (sim.q() - ready()).cwiseAbs().maxCoeff());
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(tau[j], expected[j], 0.5) << "joint " << j + 1;
  EXPECT_LT((sim.q() - ready()).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(SimWorld, BodiesMergeFixedLinks) {
  const RobotModel model = panda();
  SimWorld sim(model, Isometry3d::Identity(), {});
  EXPECT_EQ(sim.num_bodies(), 8);  // link0..link7: link8, hand, tcp, fingers ride on link7
  EXPECT_EQ(sim.body_name(sim.body_of_link(model.link_index("panda_hand"))), "panda_link7");
}

TEST(Octomap, OccupiedLeavesBecomeBoxes) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("vsnet_test_" + std::to_string(::getpid()) + ".bt")).string();
  {
    octomap::OcTree tree(0.02);
    for (int i = 0; i < 5; ++i) tree.updateNode(octomap::point3d(0.51f + 0.02f * i, 0.01f, 0.31f), true);  // voxel centres
    tree.updateNode(octomap::point3d(-0.5f, 0.0f, 0.3f), false);  // free: no box
    ASSERT_TRUE(tree.writeBinary(path));
  }
  const std::vector<Shape> boxes = load_octomap_boxes(path);
  std::filesystem::remove(path);
  ASSERT_EQ(boxes.size(), 5u);
  for (const Shape& b : boxes) {
    EXPECT_EQ(b.type, Shape::Type::Box);
    EXPECT_NEAR(b.size.x(), 0.02, 1e-9);
    EXPECT_NEAR(b.pose.translation().z(), 0.31, 0.011);
  }
}

TEST(Octomap, MissingOrCorruptFileNamesIt) {
  try {
    load_octomap_boxes("/nonexistent/map.bt");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/map.bt"), std::string::npos);
  }
  const std::string path = (test::temp_dir("octomap_corrupt") / "corrupt.bt").string();
  { std::ofstream(path) << "not an octree\n"; }
  try {
    load_octomap_boxes(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  std::filesystem::remove(path);
}

TEST(SimWorld, VoxelObstacleIsTouched) {
  const RobotModel model = panda();
  // a wall of 2 cm voxels through the hand at the ready pose
  const Poses fk = model.forward_kinematics(ready());
  const Vector3d hand = (fk[model.link_index("panda_hand")] * Vector3d(0, 0, 0.1));
  Obstacle wall{"scan", {}};
  for (int i = -10; i <= 10; ++i)
    for (int k = -10; k <= 10; ++k) {
      Isometry3d pose = Isometry3d::Identity();
      pose.translation() = hand + Vector3d(0.0, 0.02 * i, 0.02 * k);
      wall.shapes.push_back(Shape::box(Vector3d::Constant(0.02), pose));
    }
  SimWorld sim(model, Isometry3d::Identity(), {wall});
  ContactMonitor contacts(sim);
  const auto& found = contacts.check_configuration(ready());
  ASSERT_FALSE(found.empty());
  for (const Contact& c : found) EXPECT_EQ(c.obstacle, "scan");
}

// ---- SimOptions::skip_idle_work: the same world, bit for bit

// Every manifold of the world in the dispatcher's order: its bodies and
// each contact point's distance, positions, normal and child indices.
std::vector<double> manifold_state(SimWorld& sim) {
  std::vector<double> out;
  btDispatcher* d = sim.bullet_world().getDispatcher();
  out.push_back(d->getNumManifolds());
  for (int m = 0; m < d->getNumManifolds(); ++m) {
    const btPersistentManifold* man = d->getManifoldByIndexInternal(m);
    out.push_back(man->getBody0()->getUserIndex() * 1000 + man->getBody0()->getUserIndex2());
    out.push_back(man->getBody1()->getUserIndex() * 1000 + man->getBody1()->getUserIndex2());
    out.push_back(man->getNumContacts());
    for (int k = 0; k < man->getNumContacts(); ++k) {
      const btManifoldPoint& p = man->getContactPoint(k);
      out.push_back(p.getDistance());
      for (int i = 0; i < 3; ++i) {
        out.push_back(p.getPositionWorldOnA()[i]);
        out.push_back(p.getPositionWorldOnB()[i]);
        out.push_back(p.m_normalWorldOnB[i]);
      }
      out.push_back(p.m_index0);
      out.push_back(p.m_index1);
      out.push_back(p.m_appliedImpulse);
    }
  }
  return out;
}

// A small box on the floor in front of the arm and a slab beside it: the
// wrist reaches the ground and the box while the shoulder sweeps down and
// back up, so ground pairs come into and go out of reach.
std::vector<Obstacle> floor_clutter() {
  Isometry3d box = Isometry3d::Identity();
  box.translation() = Vector3d(0.22, 0.1, 0.04);
  Isometry3d slab = Isometry3d::Identity();
  slab.translation() = Vector3d(0.35, -0.35, 0.3);
  return {Obstacle{"box", {Shape::box(Vector3d(0.1, 0.1, 0.08), box)}},
          Obstacle{"slab", {Shape::box(Vector3d(0.3, 0.05, 0.6), slab)}}};
}

TEST(SimWorld, LeavingOutIdleWorkChangesNoBit) {
  const RobotModel model = panda();
  SimOptions full_options;
  full_options.skip_idle_work = false;
  SimWorld full(model, Isometry3d::Identity(), floor_clutter(), full_options);
  SimWorld lean(model, Isometry3d::Identity(), floor_clutter());
  ContactMonitor full_contacts(full), lean_contacts(lean);
  full.reset(ready());
  lean.reset(ready());
  VectorXd cmd = VectorXd::Zero(7);
  int ground_ticks = 0, obstacle_ticks = 0, mismatches = 0;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * 1e-3;
    // the shoulder down for 2.5 s (the wrist onto the floor and against the
    // box from 1.5 s), then up, with base and wrist swings on top
    const double phase = t < 2.5 ? 1.0 : (t < 5.0 ? -1.0 : 0.3);
    cmd << 0.2 * std::sin(1.3 * t), 0.9 * phase, 0.2 * std::sin(2.1 * t), -0.1 * phase,
        0.6 * std::sin(0.9 * t), 0.3 * phase, 0.8 * std::sin(1.7 * t);
    full.step(cmd);
    lean.step(cmd);
    const bool same = full.q() == lean.q() && full.dq() == lean.dq() &&
                      full.joint_torques() == lean.joint_torques() &&
                      manifold_state(full) == manifold_state(lean);
    if (!same && mismatches++ == 0) ADD_FAILURE() << "first difference at step " << k;
    const auto& a = full_contacts.update(t);
    const auto& b = lean_contacts.update(t);
    ASSERT_EQ(a.size(), b.size()) << "step " << k;
    bool ground = false, obstacle = false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].link, b[i].link);
      EXPECT_EQ(a[i].obstacle, b[i].obstacle);
      EXPECT_EQ(a[i].depth, b[i].depth);
      ground = ground || a[i].obstacle == "ground";
      obstacle = obstacle || a[i].obstacle == "box" || a[i].obstacle == "slab";
    }
    ground_ticks += ground;
    obstacle_ticks += obstacle;
  }
  std::printf("6000 steps: %d with ground contact, %d with obstacle contact; %llu ground passes "
              "left out (of the full world's %llu: none)\n",
              ground_ticks, obstacle_ticks,
              static_cast<unsigned long long>(lean.ground_passes_skipped()),
              static_cast<unsigned long long>(full.ground_passes_skipped()));
  EXPECT_EQ(mismatches, 0);
  // the comparison means something: contacts of both kinds, passes left out
  EXPECT_GT(ground_ticks, 100);
  EXPECT_GT(obstacle_ticks, 100);
  EXPECT_GT(lean.ground_passes_skipped(), 6000u);
  EXPECT_EQ(full.ground_passes_skipped(), 0u);
}

TEST(SimWorld, LeavingOutIdleWorkKeepsEveryConfigurationsContacts) {
  // configuration jumps (a recorded trajectory's re-check): links in the
  // floor, just above it and far above it in turn
  const RobotModel model = panda();
  SimOptions full_options;
  full_options.skip_idle_work = false;
  Isometry3d base = Isometry3d::Identity();
  base.translation().z() = 0.02;
  SimWorld full(model, base, floor_clutter(), full_options);
  SimWorld lean(model, base, floor_clutter());
  ContactMonitor full_contacts(full), lean_contacts(lean);
  std::mt19937 rng(5);
  int ground = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    VectorXd q(7);
    for (int j = 0; j < 7; ++j) {
      const JointLimits& lim = model.limits()[j];
      q[j] = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
    }
    const auto& a = full_contacts.check_configuration(q, 0.0);
    const auto& b = lean_contacts.check_configuration(q, 0.0);
    ASSERT_EQ(manifold_state(full), manifold_state(lean)) << "trial " << trial;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].link, b[i].link);
      EXPECT_EQ(a[i].obstacle, b[i].obstacle);
      EXPECT_EQ(a[i].depth, b[i].depth);
      ground += a[i].obstacle == "ground";
    }
  }
  std::printf("2000 configurations: %d ground contacts, %llu ground passes left out\n", ground,
              static_cast<unsigned long long>(lean.ground_passes_skipped()));
  EXPECT_GT(ground, 50);
  EXPECT_GT(lean.ground_passes_skipped(), 2000u);
}

}  // namespace
}  // namespace vsnet
