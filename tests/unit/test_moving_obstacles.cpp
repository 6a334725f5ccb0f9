// Moving obstacles (issue 16): keyframed motion, the scenario's capsule,
// motion, perception and ssm blocks, the monitors and Bullet following the
// obstacles' true poses, the net's late view of them, `vsnet check` against
// the keyframes, and speed and separation monitoring with speed scaling.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "dynamic_scene.h"
#include "panda_fixture.h"
#include "temp_dir.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/dynamic_run.h"
#include "vsnet/runner/setup.h"
#include "vsnet/runner/moving_world.h"
#include "vsnet/runner/simulation.h"
#include "vsnet/runner/trace_check.h"
#include "vsnet/runner/world_setup.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/sim/monitors.h"
#include "vsnet/sim/proximity.h"
#include "vsnet/sim/sim_world.h"
#include "vsnet/sim/ssm.h"
#include "vsnet/world/motion.h"

namespace vsnet {
namespace {
namespace fs = std::filesystem;

const std::string kTests = VSNET_SOURCE_DIR "/tests/scenarios_dynamic/";

using dynamic_scene::kDynamic;
using dynamic_scene::registry;
using dynamic_scene::run;

Eigen::Isometry3d pose_xyz_yaw(double x, double y, double z, double yaw) {
  return make_pose(Eigen::Vector3d(x, y, z), Eigen::Vector3d(0, 0, yaw));
}

// ------------------------------------------------------------ the motion

TEST(ObstacleMotion, LinearInPositionSlerpedInOrientationHeldOutside) {
  const Eigen::Isometry3d start = pose_xyz_yaw(0, 0, 0, 0);
  const ObstacleMotion m(start, {{1.0, Eigen::Vector3d(1, 0, 0), Eigen::Quaterniond::Identity()},
                                 {3.0, Eigen::Vector3d(1, 2, 0),
                                  Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))}});
  EXPECT_TRUE(m.pose_at(-1.0).isApprox(start));  // before 0: the start
  EXPECT_TRUE(m.pose_at(0.5).translation().isApprox(Eigen::Vector3d(0.5, 0, 0)));
  const Eigen::Isometry3d mid = m.pose_at(2.0);
  EXPECT_TRUE(mid.translation().isApprox(Eigen::Vector3d(1, 1, 0)));
  // half way in orientation: a quarter turn's half about z
  EXPECT_NEAR(Eigen::AngleAxisd(mid.linear()).angle(), M_PI / 4, 1e-12);
  EXPECT_TRUE(m.pose_at(10.0).isApprox(pose_xyz_yaw(1, 2, 0, M_PI / 2)));  // held after the last
  EXPECT_EQ(m.end_time(), 3.0);
  for (double t : {0.0, 0.7, 1.9, 4.0})
    EXPECT_TRUE((m.displacement(t) * start).isApprox(m.pose_at(t))) << t;
}

// ---------------------------------------------------------- the scenario

const std::string kMovingScene =
    "name: s\n"
    "robot: {initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]}\n"
    "task: {goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}}\n"
    "world:\n"
    "  obstacles:\n"
    "    - name: arm\n"
    "      capsule: {radius: 0.04, length: 0.25}\n"
    "      pose: {xyz: [0.9, -0.6, 0.4], rpy: [1.5708, 0, 0]}\n"
    "      motion: {keyframes: [{t: 1.0, xyz: [0.9, -0.6, 0.4]},\n"
    "                           {t: 2.2, xyz: [0.45, 0.0, 0.4]},\n"
    "                           {t: 4.0, xyz: [0.45, 0.0, 0.4], rpy: [1.5708, 0, 0.3]},\n"
    "                           {t: 5.2, xyz: [0.9, -0.6, 0.4]}]}\n"
    "perception: {rate_hz: 15, latency_s: 0.05}\n";

TEST(MovingScenario, CapsuleMotionAndPerceptionLoadAndRoundTrip) {
  const Scenario s = parse_scenario(kMovingScene, "s.yaml");
  const ObstacleConfig& o = s.world.obstacles[0];
  EXPECT_EQ(o.kind, ObstacleConfig::Kind::Capsule);
  EXPECT_EQ(o.radius, 0.04);
  EXPECT_EQ(o.length, 0.25);
  ASSERT_EQ(o.motion.keyframes.size(), 4u);
  // a keyframe without rpy keeps the previous orientation (the first: the pose's)
  EXPECT_EQ(o.motion.keyframes[0].rpy, (Vec3{1.5708, 0, 0}));
  EXPECT_EQ(o.motion.keyframes[1].rpy, (Vec3{1.5708, 0, 0}));
  EXPECT_EQ(o.motion.keyframes[2].rpy, (Vec3{1.5708, 0, 0.3}));
  EXPECT_EQ(o.motion.keyframes[3].rpy, (Vec3{1.5708, 0, 0.3}));
  EXPECT_EQ(s.perception.rate_hz, 15.0);
  EXPECT_EQ(s.perception.latency_s, 0.05);
  const std::string yaml = to_yaml(s);
  EXPECT_NE(yaml.find("motion: {keyframes: [{t: 1, xyz: [0.9, -0.6, 0.4], rpy: [1.5708, 0, 0]}"),
            std::string::npos)
      << yaml;
  const Scenario again = parse_scenario(yaml, "s.yaml");
  EXPECT_EQ(again.world.obstacles[0].motion, o.motion);
  EXPECT_EQ(again.perception, s.perception);
  EXPECT_EQ(to_yaml(again), yaml);
}

TEST(MovingScenario, StaticScenesWriteNoNewKeys) {
  // the effective scenario of a file without moving obstacles stays as it was
  const Scenario s = load_scenario(VSNET_SOURCE_DIR "/assets/scenarios/default.yaml");
  const std::string yaml = to_yaml(s);
  for (const char* key : {"motion", "perception", "ssm", "capsule"})
    EXPECT_EQ(yaml.find(key), std::string::npos) << key;
  EXPECT_FALSE(has_moving_obstacles(s));
  // a non-default block is written
  const Scenario set = load_scenario(VSNET_SOURCE_DIR "/assets/scenarios/default.yaml", "",
                                     {"ssm.speed_scaling=true"});
  EXPECT_NE(to_yaml(set).find("ssm:\n  speed_scaling: true"), std::string::npos);
}

// ------------------------------------------- monitors follow the obstacles

std::vector<Obstacle> scene(bool capsule_movable, const Eigen::Isometry3d& capsule_pose) {
  Obstacle wall{"wall", {Shape::box(Eigen::Vector3d(0.05, 1.0, 1.0), pose_xyz_yaw(0.75, 0, 0.5, 0))}};
  Obstacle arm{"arm", {Shape::capsule(0.045, 0.25, capsule_pose)}};
  arm.movable = capsule_movable;
  Obstacle ball{"ball", {Shape::sphere(0.06, pose_xyz_yaw(0.4, 0.3, 0.6, 0))}};
  return {wall, arm, ball};
}

// The moved obstacle against a monitor built with it already there (no move).
TEST(MovingMonitors, ClearanceAndProximityAfterAMoveEqualAFreshBuild) {
  const RobotModel model = panda_fixture::panda();
  const Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d start = make_pose(Eigen::Vector3d(0.9, -0.6, 0.4), Eigen::Vector3d(1.5708, 0, 0));
  const std::vector<Obstacle> moving = scene(true, start);
  ClearanceMonitor clearance(model, base, moving);
  ProximityQuery proximity(model, base, moving, true);
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Poses poses;
  std::vector<ProximityPair> pairs, fresh_pairs;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Isometry3d target =
        make_pose(Eigen::Vector3d(0.45 + 0.2 * u(rng), 0.2 * u(rng), 0.45 + 0.2 * u(rng)),
                  Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const Eigen::Isometry3d displacement = target * start.inverse();
    clearance.set_obstacle_pose(1, displacement);
    proximity.set_obstacle_pose(1, displacement);
    const std::vector<Obstacle> there = scene(false, target);
    ClearanceMonitor fresh(model, base, there);
    ProximityQuery fresh_proximity(model, base, there, true);
    Eigen::VectorXd q = panda_fixture::ready();
    for (int i = 0; i < 7; ++i) q[i] += 0.4 * u(rng);
    model.forward_kinematics(q, poses);
    const Clearance& a = clearance.update(poses);
    const Clearance& b = fresh.update(poses);
    EXPECT_NEAR(a.distance, b.distance, 1e-12) << trial;
    EXPECT_EQ(a.obstacle, b.obstacle) << trial;
    proximity.update(poses, pairs);
    fresh_proximity.update(poses, fresh_pairs);
    ASSERT_EQ(pairs.size(), fresh_pairs.size()) << trial;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      EXPECT_EQ(pairs[k].obstacle, fresh_pairs[k].obstacle);
      EXPECT_NEAR(pairs[k].distance, fresh_pairs[k].distance, 1e-12);
    }
  }
}

// Issue 19: speed and separation monitoring reads the clearance monitor's
// pass (ClearanceMonitor::track_movable) instead of a pass of its own over
// every shape pair. The values are the same bit for bit (the same closed
// forms on the same poses), the clearance and the dampers' pairs are those
// of a monitor that tracks nothing, and the one pass costs less than two.
TEST(SharedPass, SsmFromTheClearancePassEqualsItsOwnPassOverEveryShapePair) {
  const RobotModel model = panda_fixture::panda();
  const Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d start = make_pose(Eigen::Vector3d(0.9, -0.6, 0.4), Eigen::Vector3d(1.5708, 0, 0));
  std::vector<Obstacle> obstacles = scene(true, start);
  obstacles[2].movable = true;  // the ball moves too
  Obstacle pole{"pole", {Shape::cylinder(0.04, 0.6, make_pose(Eigen::Vector3d(0.5, 0.5, 0.5), Eigen::Vector3d(0.7, 0.3, 0)))}};
  pole.movable = true;
  obstacles.push_back(pole);
  ClearanceMonitor shared(model, base, obstacles, true, 0.3), plain(model, base, obstacles, true, 0.3);
  shared.track_movable();
  SeparationMonitor own(model, base, obstacles), from_pass(model, base, obstacles);
  std::vector<ObstaclePose> where;
  for (const Obstacle& o : obstacles) where.push_back({o.name, Eigen::Isometry3d::Identity()});
  std::size_t robot_shapes = 0;
  for (const Link& l : model.links()) robot_shapes += l.collision.size();
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Poses poses;
  std::vector<ProximityPair> pairs, plain_pairs;
  int near = 0;
  for (int trial = 0; trial < 60; ++trial) {
    for (int o : {1, 2, 3}) {
      const Eigen::Isometry3d shift = make_pose(Eigen::Vector3d(0.4 * u(rng), 0.4 * u(rng), 0.2 * u(rng)),
                                                Eigen::Vector3d(u(rng), u(rng), u(rng)));
      where[o].pose = shift;
      shared.set_obstacle_pose(o, shift);
      plain.set_obstacle_pose(o, shift);
    }
    Eigen::VectorXd q = panda_fixture::ready(), dq(7);
    for (int i = 0; i < 7; ++i) {
      q[i] += 0.5 * u(rng);
      dq[i] = u(rng);
    }
    model.forward_kinematics(q, poses);
    const Clearance a = shared.update(poses, pairs);
    const Clearance b = plain.update(poses, plain_pairs);
    EXPECT_EQ(a.distance, b.distance) << trial;
    ASSERT_EQ(pairs.size(), plain_pairs.size()) << trial;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      EXPECT_EQ(pairs[k].distance, plain_pairs[k].distance) << trial;
      EXPECT_EQ(pairs[k].link, plain_pairs[k].link) << trial;
      EXPECT_EQ(pairs[k].obstacle, plain_pairs[k].obstacle) << trial;
    }
    for (std::size_t l = 0; l < model.links().size(); ++l)
      EXPECT_EQ(shared.per_link()[l].distance, plain.per_link()[l].distance) << trial;
    const auto& mine = own.update(poses, dq, where);
    const auto& theirs = from_pass.update(poses, dq, shared.per_obstacle());
    ASSERT_EQ(mine.size(), 3u);
    ASSERT_EQ(theirs.size(), 3u);
    for (std::size_t e = 0; e < mine.size(); ++e) {
      EXPECT_EQ(theirs[e].obstacle, mine[e].obstacle);
      EXPECT_EQ(theirs[e].distance, mine[e].distance) << trial << " " << e;
      EXPECT_EQ(theirs[e].link, mine[e].link) << trial << " " << e;
      EXPECT_EQ(theirs[e].point_robot, mine[e].point_robot) << trial << " " << e;
      EXPECT_EQ(theirs[e].robot_speed, mine[e].robot_speed) << trial << " " << e;
      near += mine[e].distance < 0.3;
    }
    EXPECT_EQ(from_pass.nearest().distance, own.nearest().distance);
    // SSM's own pass is every robot shape against every moving shape (3)
    EXPECT_LT(shared.last_evaluations(), plain.last_evaluations() + 3 * robot_shapes) << trial;
  }
  EXPECT_GT(near, 20);  // close calls, where the nearest link matters
}

// The net's speed scale from a pass already made at the camera's poses (the
// dampers' query tracking the moving obstacles) is the speed scale of SSM's
// own pass over every shape pair, bit for bit, frame after frame.
TEST(SharedPass, SpeedScaleFromADampersPassEqualsItsOwnPass) {
  const Scenario s = load_scenario(kDynamic + "hand_enters_path.yaml", "ssm");
  const RobotModel model = load_robot(s);
  const std::vector<Obstacle> obstacles = build_obstacles(s);
  const Eigen::Isometry3d base = to_isometry(s.robot.base);
  DynamicRun own(s, model, base, obstacles), shared(s, model, base, obstacles);
  ProximityQuery dampers(model, base, obstacles, s.world.ground, 0.3);
  dampers.track_movable();
  std::vector<ObstaclePose> view, view_too;
  for (const Obstacle& o : obstacles) view.push_back({o.name, Eigen::Isometry3d::Identity()});
  view_too = view;
  std::mt19937 rng(15066);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(7), dq(7);
  for (int i = 0; i < 7; ++i) q[i] = s.robot.initial_q[i];
  Poses poses;
  std::vector<ProximityPair> pairs;
  int slowed = 0;
  for (int tick = 0; tick < 4000; tick += 7) {
    const double t = tick * s.sim.dt;
    own.sense(t, view);
    shared.sense(t, view_too);
    for (int index : shared.world().moving()) dampers.set_obstacle_pose(index, view_too[index].pose);
    for (int i = 0; i < 7; ++i) {
      q[i] += 0.01 * u(rng);
      dq[i] = 0.5 * u(rng);
    }
    model.forward_kinematics(q, poses);
    dampers.update(poses, pairs);
    const double a = own.speed_scale(t, poses, dq, view);
    const double b = shared.speed_scale(t, poses, dq, view_too, &dampers.per_obstacle());
    EXPECT_EQ(a, b) << t;
    slowed += a < 1.0;
  }
  EXPECT_GT(slowed, 10);  // the hand comes near enough to slow the arm
}

TEST(MovingMonitors, BulletContactsFollowAMovedObstacle) {
  const RobotModel model = panda_fixture::panda();
  const Eigen::Isometry3d far = pose_xyz_yaw(1.5, 1.5, 0.5, 0);
  Obstacle ball{"ball", {Shape::sphere(0.05, far)}};
  ball.movable = true;
  SimWorld sim(model, Eigen::Isometry3d::Identity(), {ball});
  ContactMonitor contacts(sim);
  const Eigen::VectorXd q = panda_fixture::ready();
  EXPECT_TRUE(contacts.check_configuration(q).empty());
  // onto the tool (hand_tcp of the ready pose, panda-facts.md)
  const Eigen::Isometry3d onto = pose_xyz_yaw(0.306891, 0, 0.52, 0);
  sim.set_obstacle_pose(0, onto * far.inverse());
  const std::vector<Contact>& hit = contacts.check_configuration(q);
  ASSERT_FALSE(hit.empty());
  EXPECT_EQ(hit.front().obstacle, "ball");
  sim.set_obstacle_pose(0, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(contacts.check_configuration(q).empty());
}

// ---------------------------------------------------------- SSM formulas

TEST(Ssm, StoppingTimeAndProtectiveDistanceFromThePandasLimits) {
  const RobotModel model = panda_fixture::panda();
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(7);
  EXPECT_EQ(stopping_time(model.limits(), dq), 0.0);
  dq[1] = 0.3;  // joint 2: 7.5 rad/s^2, 3750 rad/s^3 (panda-facts.md)
  EXPECT_NEAR(stopping_time(model.limits(), dq), 0.3 / 7.5 + 7.5 / 3750, 1e-12);
  dq[0] = -1.0;  // joint 1: 15 rad/s^2, 7500 rad/s^3
  EXPECT_NEAR(stopping_time(model.limits(), dq), 1.0 / 15 + 15.0 / 7500, 1e-12);

  SsmParams p;
  p.reaction_time = SsmParams::reaction_time_of(30, 0.033, 0.001);
  EXPECT_NEAR(p.reaction_time, 1.0 / 30 + 0.034, 1e-15);
  const double Tr = p.reaction_time, Ts = 0.05, vr = 0.2;
  EXPECT_NEAR(p.protective_distance(vr, Ts), 1.6 * (Tr + Ts) + vr * Tr + vr * Ts + 0.0 + 0.01 + 0.001, 1e-15);
  // the scale: 0 up to S_p at rest + margin, 1 from S_p at full speed + margin
  const double rest = p.protective_distance(0, Ts) + 0.03, full = p.protective_distance(0.3, Ts) + 0.03;
  EXPECT_EQ(ssm_speed_scale(p, rest - 1e-6, Ts, 0.3, 0.03), 0.0);
  EXPECT_EQ(ssm_speed_scale(p, full + 1e-6, Ts, 0.3, 0.03), 1.0);
  EXPECT_NEAR(ssm_speed_scale(p, 0.5 * (rest + full), Ts, 0.3, 0.03), 0.5, 1e-9);
  // a point moving at scale * full speed keeps S >= S_p
  for (double s = rest; s < full; s += 0.01) {
    const double scale = ssm_speed_scale(p, s, Ts, 0.3, 0.03);
    EXPECT_GE(s, p.protective_distance(scale * 0.3, Ts)) << s;
  }
}

// ---------------------------------------------------------- whole runs

TEST(MovingRuns, TheNetSeesTheObstaclesLateAndTheVersionCountsFrames) {
  const Scenario s = load_scenario(kDynamic + "hand_enters_path.yaml");
  Simulation sim(s, registry());
  const MovingWorld truth(s);
  std::uint64_t version = sim.world().version;
  int changes = 0, lagging = 0;
  while (!sim.done() && sim.time() < 4.5) {
    sim.step(1);
    const double t = sim.last_row().t;  // the instant the stages saw
    const Eigen::Isometry3d seen = sim.world().obstacles[0].pose;
    // the newest frame usable at t (30 Hz, 33 ms late) shows the true pose of its time
    const double frame = truth.frame_time(t);
    EXPECT_LE(frame, t - 0.033 + 1e-9 > 0 ? t - 0.033 + 1e-9 : 0.0);
    ASSERT_TRUE(seen.isApprox(truth.displacement(0, frame), 1e-12)) << t;
    if (!seen.isApprox(truth.displacement(0, t), 1e-6)) ++lagging;
    if (sim.world().version != version) {
      ++changes;
      version = sim.world().version;
    }
  }
  EXPECT_GT(lagging, 100);  // the hand moves for 1.5 s: the view is behind it
  // frames that moved the hand: in-motion periods 0.5-1.2 s and 3.2-4.0 s at 30 Hz
  EXPECT_GE(changes, 40);
  EXPECT_LE(changes, 52);
  EXPECT_EQ(sim.result().dynamic.world_updates, changes);
}

TEST(MovingRuns, SpeedScalingKeepsTheSeparationAndFinishesOnceTheWayIsClear) {
  for (const char* name : {"hand_enters_path", "person_reaches_across", "path_blocked_for_a_while"}) {
    const RunResult base = run(kDynamic + name + ".yaml", "base");
    EXPECT_GT(base.dynamic.ssm_violation_ticks, 0) << name;  // the unscaled arm comes too close
    const RunResult scaled = run(kDynamic + name + ".yaml", "ssm");
    EXPECT_EQ(scaled.status, RunStatus::Reached) << name << ": " << scaled.message;
    EXPECT_TRUE(scaled.success()) << name;
    EXPECT_TRUE(scaled.contacts.empty()) << name;
    EXPECT_EQ(scaled.dynamic.ssm_violation_ticks, 0) << name;
    EXPECT_TRUE(scaled.dynamic.ssm_violations.empty()) << name;
    EXPECT_GT(scaled.dynamic.stopped_s, 0.5) << name;  // it waited ...
    EXPECT_GE(scaled.dynamic.slowed_s, scaled.dynamic.stopped_s) << name;
    EXPECT_GT(scaled.time_to_goal_s, base.time_to_goal_s) << name;  // ... and finished later
    for (const SeparationRecord& r : scaled.dynamic.separations)
      EXPECT_GT(r.min_separation_m, 0.0) << name << " " << r.obstacle;
  }
}

TEST(MovingRuns, ContactsSayWhetherTheRobotMoved) {
  const RunResult hit = run(kTests + "hand_hits_arm.yaml", "base");
  ASSERT_FALSE(hit.contacts.empty());
  EXPECT_EQ(hit.contacts.front().obstacle, "hand");
  EXPECT_EQ(hit.contacts.front().robot, RobotMotion::Moving);  // the arm ran into the hand
  const RunResult stopped = run(kTests + "hand_hits_arm.yaml", "ssm");
  ASSERT_FALSE(stopped.contacts.empty());
  EXPECT_EQ(stopped.contacts.front().robot, RobotMotion::Stopped);  // the hand came to a stopped arm
  // static scenes do not report it
  const RunResult plain = run(VSNET_SOURCE_DIR "/tests/scenarios_cli/wall.yaml", "base");
  for (const ContactRecord& c : plain.contacts) EXPECT_EQ(c.robot, RobotMotion::Unreported);
  EXPECT_FALSE(plain.dynamic.present);
}

// NEO's dampers count the hand's perceived velocity: the arm, which runs
// into the parked hand without dampers (base), gives way to it and reaches
// its goal without contact (before the velocity term the same dampers let
// the hand in: contact panda_hand / hand, 3.4 mm deep).
TEST(MovingRuns, DampersWithTheObstaclesVelocityGiveWayToAnApproachingHand) {
  const RunResult r = run(kTests + "hand_hits_arm.yaml", "dampers");
  EXPECT_EQ(r.status, RunStatus::Reached) << r.message;
  EXPECT_TRUE(r.contacts.empty());
  EXPECT_GT(r.min_clearance_m, 0.02);
  for (const SeparationRecord& sep : r.dynamic.separations) EXPECT_GT(sep.min_separation_m, 0.02) << sep.obstacle;
}

TEST(MovingRuns, CheckPlacesTheObstaclesAtTheirKeyframedPoses) {
  const fs::path out = test::temp_dir("moving_check");
  const RunResult r = run(kTests + "hand_hits_arm.yaml", "base", out.string());
  ASSERT_FALSE(r.contacts.empty());
  Scenario s = load_scenario(kTests + "hand_hits_arm.yaml");
  const CheckReport moving = check_trace(s, (out / "trace.csv").string(), 10);
  ASSERT_FALSE(moving.contacts.empty());
  EXPECT_EQ(moving.contacts.front().obstacle, "hand");
  EXPECT_NEAR(moving.contacts.front().t, r.contacts.front().t, 0.002);
  // the same trace against the hand held where it starts: nothing to touch
  s.world.obstacles[0].motion.keyframes.clear();
  EXPECT_TRUE(check_trace(s, (out / "trace.csv").string(), 10).contacts.empty());
  fs::remove_all(out);
}

}  // namespace
}  // namespace vsnet
