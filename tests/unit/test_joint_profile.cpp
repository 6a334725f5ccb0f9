// Trajectory joint_profile with blended corners (issue 15, section 4) and the
// engine's certification of the executed reference (planning/reference_check.h):
//  - the limits (velocity, acceleration, jerk times limit_fraction) by finite
//    differences of q(t) sampled densely over the whole trajectory, q, dq and
//    ddq continuous, at rest at both ends;
//  - faster than stopping at every corner, and the total time against a
//    lower bound of the same path (velocity and acceleration limited, no
//    stop at the corners, jerk free);
//  - a blend that would clip an obstacle is shrunk (to a stop), the executed
//    curve is certified, and the engine refuses a reference that clips it;
//  - on the whole-arm suite: never slower than stopping at the corners, and
//    the engine's check passes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "panda_fixture.h"
#include "stage_harness.h"

#include "vsnet/planning/arm_world_query.h"
#include "vsnet/planning/reference_check.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/replan.h"
#include "vsnet/runner/simulation.h"
#include "vsnet/scenario/scenario.h"

namespace {

using namespace vsnet;
namespace fs = std::filesystem;
using Vec = Eigen::VectorXd;

const PluginRegistry& registry() {
  static const PluginRegistry r(PluginRegistry::default_search_path());
  return r;
}

const RobotModel& panda() {
  static const RobotModel model = panda_fixture::panda();
  return model;
}

const RobotView& panda_view() {
  static const Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  static const Frame tool{panda().link_index("panda_hand"), Eigen::Isometry3d::Identity()};
  static const RobotView view{panda(), base, tool};
  return view;
}

Vec joints(std::initializer_list<double> values) {
  Vec q(static_cast<Eigen::Index>(values.size()));
  int i = 0;
  for (const double v : values) q[i++] = v;
  return q;
}

// A path of a shortcut plan's kind: a few corners, some joints reversing,
// some going on in the same direction, segments of 0.3 - 0.9 rad.
std::vector<Vec> zigzag() {
  const Vec r = panda_fixture::ready();
  return {r,
          r + joints({0.5, 0.2, 0.0, 0.3, 0.0, 0.0, 0.2}),
          r + joints({0.9, 0.0, 0.2, 0.6, -0.2, 0.1, 0.0}),
          r + joints({1.1, -0.3, 0.1, 0.4, -0.3, 0.4, -0.3}),
          r + joints({0.8, -0.4, -0.3, 0.5, 0.0, 0.5, -0.2})};
}

// The timed reference of `path` by a fresh joint_profile instance with `params`.
struct Timed {
  PluginInstance<Trajectory> trajectory;
  TrajectoryOutput out;
  const JointReference& ref() const { return *out.joint_reference; }
};

Timed timed(const std::vector<Vec>& path_joints, const WorldQuery& query,
            const std::vector<std::pair<std::string, std::string>>& params = {}) {
  Timed t{registry().create_trajectory("joint_profile",
                                       registry().make_params(PluginKind::Trajectory, "joint_profile", params)),
          {}};
  Path path;
  path.joint_waypoints = path_joints;
  static const std::vector<ObstaclePose> none;
  const WorldView world{query, none};
  const TrajectoryInput input{path, panda_view(), world};
  test::require_contract(check_input(input));
  EXPECT_EQ(t.trajectory->build(input, t.out), PlanStatus::Ok) << t.out.reason;
  EXPECT_NE(t.out.joint_reference, nullptr);
  return t;
}

constexpr double kFraction = 0.8;  // joint_profile's default limit_fraction

// Every limit by finite differences of q(t), sampled every h over the whole trajectory.
void expect_within_limits(const JointReference& ref) {
  const std::vector<JointLimits>& limits = panda().limits();
  const double h = 1e-4;
  Vec q, dq, ddq;
  std::vector<Vec> qs;
  for (double t = 0.0; t <= ref.end() + h; t += h) {
    ref.evaluate(t, q, dq, ddq);
    qs.push_back(q);
  }
  ASSERT_GT(qs.size(), 100u);
  double worst_v = 0, worst_a = 0, worst_j = 0;  // of the limit used
  for (std::size_t k = 3; k < qs.size(); ++k) {
    const Vec v = (qs[k] - qs[k - 1]) / h;
    const Vec a = (qs[k] - 2 * qs[k - 1] + qs[k - 2]) / (h * h);
    const Vec j = (qs[k] - 3 * qs[k - 1] + 3 * qs[k - 2] - qs[k - 3]) / (h * h * h);
    for (int i = 0; i < 7; ++i) {
      worst_v = std::max(worst_v, std::abs(v[i]) / (kFraction * limits[i].velocity));
      worst_a = std::max(worst_a, std::abs(a[i]) / (kFraction * limits[i].acceleration));
      worst_j = std::max(worst_j, std::abs(j[i]) / (kFraction * limits[i].jerk));
      ASSERT_LE(std::abs(v[i]), kFraction * limits[i].velocity * (1 + 1e-6)) << "t " << k * h << " joint " << i;
      ASSERT_LE(std::abs(a[i]), kFraction * limits[i].acceleration * (1 + 1e-3) + 1e-6) << "t " << k * h;
      // a jerk step inside the stencil reads as its average: the bound holds
      ASSERT_LE(std::abs(j[i]), kFraction * limits[i].jerk * (1 + 1e-3) + 1.0) << "t " << k * h << " joint " << i;
    }
  }
  std::printf("limits used at most: velocity %.3f, acceleration %.3f, jerk %.3f\n", worst_v, worst_a, worst_j);
}

// q, dq and ddq continuous: no jump across any instant (probed at 2000
// instants, the corners' windows included), and dq, ddq the derivatives of q.
void expect_continuous(const JointReference& ref) {
  const double eps = 1e-7, h = 1e-5;
  Vec q0, dq0, ddq0, q1, dq1, ddq1, q, dq, ddq, qm, qp, unused;
  for (int k = 1; k < 2000; ++k) {
    const double t = ref.end() * k / 2000.0;
    ref.evaluate(t - eps, q0, dq0, ddq0);
    ref.evaluate(t + eps, q1, dq1, ddq1);
    ASSERT_LT((q1 - q0).norm(), 1e-5) << "t " << t;
    ASSERT_LT((dq1 - dq0).norm(), 1e-4) << "t " << t;
    ASSERT_LT((ddq1 - ddq0).norm(), 5e-2) << "t " << t;  // jerk <= 8000 rad/s^3 over 2e-7 s: < 2e-3 per joint
    ref.evaluate(t, q, dq, ddq);
    ref.evaluate(t - h, qm, unused, unused);
    ref.evaluate(t + h, qp, unused, unused);
    ASSERT_LT((dq - (qp - qm) / (2 * h)).norm(), 1e-4) << "t " << t;
    ASSERT_LT((ddq - (qp - 2 * q + qm) / (h * h)).norm(), 0.05 * ddq.norm() + 0.5) << "t " << t;
  }
}

// The fastest rest-to-rest motion along the polyline with each segment's
// velocity and acceleration limits (its tightest joint) and NO stop at the
// corners, jerk unlimited: a lower bound of any timing of the path (a blend
// cuts corners only by a little). Forward-backward passes on a grid of the
// path length (Bobrow's phase plane with piecewise-constant limits).
double lower_bound(const std::vector<Vec>& path) {
  const std::vector<JointLimits>& limits = panda().limits();
  std::vector<double> s_end, v_max, a_max;  // per segment
  double s = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Vec d = path[k] - path[k - 1];
    const Vec u = d / d.norm();
    double v = 1e9, a = 1e9;
    for (int i = 0; i < 7; ++i) {
      if (std::abs(u[i]) < 1e-12) continue;
      v = std::min(v, kFraction * limits[i].velocity / std::abs(u[i]));
      a = std::min(a, kFraction * limits[i].acceleration / std::abs(u[i]));
    }
    s += d.norm();
    s_end.push_back(s), v_max.push_back(v), a_max.push_back(a);
  }
  const int n = 200000;
  const double ds = s / n;
  auto segment = [&](double at) {
    return static_cast<std::size_t>(std::lower_bound(s_end.begin(), s_end.end(), at) - s_end.begin());
  };
  std::vector<double> v2(n + 1);  // squared speed
  for (int k = 0; k <= n; ++k) {
    const std::size_t g = std::min(segment(k * ds), s_end.size() - 1);
    v2[k] = v_max[g] * v_max[g];
  }
  v2[0] = v2[n] = 0.0;
  for (int k = 1; k <= n; ++k)  // accelerating as hard as allowed
    v2[k] = std::min(v2[k], v2[k - 1] + 2 * a_max[std::min(segment((k - 0.5) * ds), s_end.size() - 1)] * ds);
  for (int k = n; k-- > 0;)  // braking as hard as allowed
    v2[k] = std::min(v2[k], v2[k + 1] + 2 * a_max[std::min(segment((k + 0.5) * ds), s_end.size() - 1)] * ds);
  double t = 0.0;
  for (int k = 0; k < n; ++k) t += 2 * ds / (std::sqrt(v2[k]) + std::sqrt(v2[k + 1]) + 1e-300);
  return t;
}

TEST(JointProfile, BlendedCornersKeepTheLimitsEverywhere) {
  const Timed t = timed(zigzag(), test::empty_query());
  expect_within_limits(t.ref());
}

TEST(JointProfile, BlendedCornersAreContinuousAndEndAtRest) {
  const std::vector<Vec> path = zigzag();
  const Timed t = timed(path, test::empty_query());
  expect_continuous(t.ref());
  Vec q, dq, ddq;
  t.ref().evaluate(0.0, q, dq, ddq);
  EXPECT_LT((q - path.front()).norm(), 1e-12);
  EXPECT_LT(dq.norm() + ddq.norm(), 1e-12);
  t.ref().evaluate(t.ref().end(), q, dq, ddq);
  EXPECT_LT((q - path.back()).norm(), 1e-9);
  EXPECT_LT(dq.norm() + ddq.norm(), 1e-12);
}

// A path whose joints never reverse (each moves one way or not at all):
// the arm does not stop at its corners, and the time is well below
// stopping at each corner, within a factor of the lower bound.
std::vector<Vec> onward() {
  const Vec r = panda_fixture::ready();
  return {r,
          r + joints({0.5, 0.2, 0.0, 0.3, 0.0, 0.0, 0.2}),
          r + joints({0.9, 0.3, 0.2, 0.6, 0.1, 0.1, 0.3}),
          r + joints({1.1, 0.6, 0.3, 0.7, 0.4, 0.4, 0.3}),
          r + joints({1.3, 0.7, 0.6, 0.8, 0.5, 0.5, 0.6})};
}

struct Times {
  double bound, blended, stopping;
};

Times times_of(const std::vector<Vec>& path, const char* name, double* slowest) {
  const Timed blended = timed(path, test::empty_query());
  const Timed stopping = timed(path, test::empty_query(), {{"blend", "false"}});
  const Times t{lower_bound(path), blended.ref().end(), stopping.ref().end()};
  std::printf("%s: lower bound %.3f s, blended %.3f s (%.2f x), stopping at corners %.3f s (%.2f x)\n", name, t.bound,
              t.blended, t.blended / t.bound, t.stopping, t.stopping / t.bound);
  // the slowest moment between start and goal, away from the ends
  Vec q, dq, ddq;
  *slowest = 1e9;
  for (double tt = 0.2 * t.blended; tt < 0.8 * t.blended; tt += 1e-3) {
    blended.ref().evaluate(tt, q, dq, ddq);
    *slowest = std::min(*slowest, dq.norm());
  }
  return t;
}

TEST(JointProfile, SweepsThroughCornersNearTheTimeBound) {
  double slowest = 0.0;
  const Times t = times_of(onward(), "onward", &slowest);
  EXPECT_GE(t.blended, t.bound);
  EXPECT_LT(t.blended, 0.8 * t.stopping);
  EXPECT_LT(t.blended / t.bound, 1.25);
  EXPECT_GT(slowest, 0.3) << "the arm comes (nearly) to rest inside the path";
}

// Where a joint reverses at a corner, both segments' accelerations add up on
// it: only a short overlap keeps its limit, the arm nearly stops there; the
// corners without a reversal still blend.
TEST(JointProfile, CornersWhereAJointReversesStillGainALittle) {
  double slowest = 0.0;
  const Times t = times_of(zigzag(), "zigzag", &slowest);
  EXPECT_GE(t.blended, t.bound);
  EXPECT_LT(t.blended, 0.9 * t.stopping);
}

// The blend's window in time at a corner: the instants where the blended
// reference is off the polyline by more than `off` [rad].
double farthest_off_polyline(const JointReference& ref, const std::vector<Vec>& path, double* at) {
  Vec q, dq, ddq;
  double worst = 0.0;
  for (double t = 0.0; t <= ref.end(); t += 1e-3) {
    ref.evaluate(t, q, dq, ddq);
    double off = 1e9;
    for (std::size_t k = 1; k < path.size(); ++k) {
      const Vec d = path[k] - path[k - 1];
      const double u = std::clamp((q - path[k - 1]).dot(d) / d.squaredNorm(), 0.0, 1.0);
      off = std::min(off, (path[k - 1] + u * d - q).norm());
    }
    if (off > worst) worst = off, *at = t;
  }
  return worst;
}

// One corner (joint 1, then joints 2 and 4): the empty world's blend, the
// hand where it strays most from the polyline, and how near the polyline
// passes to that point (a 1 mm probe's clearance).
struct Corner {
  std::vector<Vec> path;
  Timed free_blend;
  double off = 0.0;  // [rad] the blend's largest distance from the polyline
  Eigen::Vector3d centre;
  double polyline_clearance = 0.0;
};

Corner corner() {
  const Vec r = panda_fixture::ready();
  Corner c{{r, r + joints({0.8, 0, 0, 0, 0, 0, 0}), r + joints({0.8, 0.5, 0, 0.4, 0, 0, 0})},
           timed({r, r + joints({0.8, 0, 0, 0, 0, 0, 0}), r + joints({0.8, 0.5, 0, 0.4, 0, 0, 0})},
                 test::empty_query()),
           0.0, Eigen::Vector3d::Zero(), 1e9};
  double at = 0.0;
  c.off = farthest_off_polyline(c.free_blend.ref(), c.path, &at);
  Vec q, dq, ddq;
  c.free_blend.ref().evaluate(at, q, dq, ddq);
  c.centre = panda().forward_kinematics(q)[panda().link_index("panda_hand")].translation();
  std::vector<Obstacle> probe = {{"probe", {Shape::sphere(1e-3, Eigen::Isometry3d(Eigen::Translation3d(c.centre)))}}};
  planning::ArmWorldQuery probe_query(panda(), Eigen::Isometry3d::Identity(), probe);
  for (std::size_t k = 1; k < c.path.size(); ++k)
    for (int i = 0; i <= 400; ++i)
      c.polyline_clearance = std::min(
          c.polyline_clearance, probe_query.clearance(c.path[k - 1] + (c.path[k] - c.path[k - 1]) * (i / 400.0)));
  return c;
}

// An obstacle where the empty-world blend cuts the corner, clear of the
// polyline: the blend there is shrunk (down to a stop) and what is executed
// stays certified; the engine's check refuses the empty-world reference.
TEST(JointProfile, ABlendThatWouldClipAnObstacleIsShrunk) {
  const Corner c = corner();
  const std::vector<Vec>& path = c.path;
  const Timed& free_blend = c.free_blend;
  const double off = c.off;
  ASSERT_GT(off, 0.02) << "the empty-world blend leaves the polyline";
  ASSERT_GT(c.polyline_clearance, 0.03);
  // a ball on the hand where the blend strays most, as large as the polyline allows
  const double radius = c.polyline_clearance - 0.015;  // 15 mm (less the probe's 1 mm) left to the polyline
  std::vector<Obstacle> world = {{"ball", {Shape::sphere(radius, Eigen::Isometry3d(Eigen::Translation3d(c.centre)))}}};
  planning::ArmWorldQuery query(panda(), Eigen::Isometry3d::Identity(), world, planning::CheckerOptions{.ground = false});
  for (std::size_t k = 1; k < path.size(); ++k) ASSERT_TRUE(query.motion_free(path[k - 1], path[k], 0.0));
  Vec q, dq, ddq;

  // the engine refuses what the empty world's blend would execute here
  const std::string refused = planning::uncertified_reference(query.checker(), free_blend.ref(), panda().limits());
  EXPECT_NE(refused.find("is not certified free (nearest panda_"), std::string::npos) << refused;

  const Timed shrunk = timed(path, query);
  double shrunk_at = 0.0;
  const double shrunk_off = farthest_off_polyline(shrunk.ref(), path, &shrunk_at);
  std::printf("blend off the polyline by %.4f rad in the empty world, %.4f rad beside a ball of %.3f m\n", off,
              shrunk_off, radius);
  EXPECT_LT(shrunk_off, off);
  EXPECT_EQ(planning::uncertified_reference(query.checker(), shrunk.ref(), panda().limits()), "");
  double least = 1e9;
  for (double t = 0.0; t <= shrunk.ref().end(); t += 2e-4) {
    shrunk.ref().evaluate(t, q, dq, ddq);
    least = std::min(least, query.clearance(q));
  }
  EXPECT_GE(least, 0.005 - 1e-9) << "the blend margin (and the edges' clearance) kept along the whole curve";
  expect_within_limits(shrunk.ref());
  EXPECT_LE(shrunk.ref().end(), timed(path, query, {{"blend", "false"}}).ref().end() + 1e-12);
}

// The net's replan trigger (moving obstacles) watches what runs: a ball the
// net sees where the blend strays, 3 cm off the polyline (beyond the
// trigger's 2 cm margin), blocks the blended reference and not the polyline.
TEST(ReplanTrigger, WatchesTheBlendedReferenceNotOnlyThePolyline) {
  const Corner c = corner();
  ASSERT_GT(c.polyline_clearance, 0.04);
  const double radius = c.polyline_clearance - 0.03;
  const std::vector<Obstacle> obstacles{
      {"ball", {Shape::sphere(radius, Eigen::Isometry3d(Eigen::Translation3d(c.centre)))}, true}};
  ReplanConfig config;  // margin 2 cm
  ReplanTrigger trigger(config, panda(), Eigen::Isometry3d::Identity(), obstacles, {0});
  trigger.see({{"ball", Eigen::Isometry3d::Identity()}});
  Path path;
  path.joint_waypoints = c.path;
  const Eigen::Vector3d tool = Eigen::Vector3d::Zero();  // unused for joint paths
  EXPECT_EQ(trigger.blocked(path, nullptr, 0.0, tool, c.path.front()), "");
  trigger.follow(&c.free_blend.ref());
  const std::string why = trigger.blocked(path, nullptr, 0.0, tool, c.path.front());
  EXPECT_NE(why.find("blocked: joint path (its timed reference) by t = "), std::string::npos) << why;
  EXPECT_NE(why.find("ball"), std::string::npos) << why;
}

// The trigger samples a followed reference once, not at every camera frame,
// and samples again after follow(): the same object rebuilt in place (as a
// trajectory plugin rebuilds its reference on a replan) is seen anew.
TEST(ReplanTrigger, SamplesAReferenceOnceAndAgainAfterFollow) {
  // the blend, or the same path without it (it stops at the corner), counting evaluations
  class Counted final : public JointReference {
   public:
    const JointReference* now = nullptr;
    mutable int evaluations = 0;
    Parameter parameter() const override { return now->parameter(); }
    double end() const override { return now->end(); }
    void evaluate(double t, Vec& q, Vec& dq, Vec& ddq) const override {
      ++evaluations;
      now->evaluate(t, q, dq, ddq);
    }
  };
  const Corner c = corner();
  const double radius = c.polyline_clearance - 0.03;
  const std::vector<Obstacle> obstacles{
      {"ball", {Shape::sphere(radius, Eigen::Isometry3d(Eigen::Translation3d(c.centre)))}, true}};
  ReplanTrigger trigger(ReplanConfig{}, panda(), Eigen::Isometry3d::Identity(), obstacles, {0});
  trigger.see({{"ball", Eigen::Isometry3d::Identity()}});
  Path path;
  path.joint_waypoints = c.path;
  const Timed stopping = timed(c.path, test::empty_query(), {{"blend", "false"}});
  Counted reference;
  reference.now = &c.free_blend.ref();
  trigger.follow(&reference);
  EXPECT_EQ(reference.evaluations, 0);  // sampled when first needed
  const std::string first = trigger.blocked(path, nullptr, 0.0, Eigen::Vector3d::Zero(), c.path.front());
  EXPECT_NE(first.find("its timed reference"), std::string::npos) << first;
  const int samples = reference.evaluations;
  EXPECT_EQ(samples, static_cast<int>(std::ceil(c.free_blend.ref().end() / 0.01)) + 1);
  for (int frame = 0; frame < 3; ++frame)
    EXPECT_EQ(trigger.blocked(path, nullptr, 0.0, Eigen::Vector3d::Zero(), c.path.front()), first);
  EXPECT_EQ(reference.evaluations, samples);
  // rebuilt in place: the reference now stops at the corner, clear of the ball
  reference.now = &stopping.ref();
  trigger.follow(&reference);
  EXPECT_EQ(trigger.blocked(path, nullptr, 0.0, Eigen::Vector3d::Zero(), c.path.front()), "");
  EXPECT_GT(reference.evaluations, samples);
  trigger.follow(nullptr);  // no reference: the polyline, also clear
  EXPECT_EQ(trigger.blocked(path, nullptr, 0.0, Eigen::Vector3d::Zero(), c.path.front()), "");
}

// The engine's check: a reference over the acceleration limits is refused
// (the chord bound's premise), a reference at rest inside an obstacle too.
TEST(ReferenceCheck, RefusesWhatItCannotBound) {
  class Jump final : public JointReference {
   public:
    Parameter parameter() const override { return Parameter::Time; }
    double end() const override { return 1.0; }
    void evaluate(double t, Vec& q, Vec& dq, Vec& ddq) const override {
      q = panda_fixture::ready(), dq = Vec::Zero(7), ddq = Vec::Zero(7);
      ddq[0] = t > 0.5 ? 100.0 : 0.0;
    }
  };
  planning::ArmChecker checker(panda(), Eigen::Isometry3d::Identity(), {});
  EXPECT_NE(planning::uncertified_reference(checker, Jump(), panda().limits()).find("exceeds an acceleration limit"),
            std::string::npos);
  const Timed rest = timed({panda_fixture::ready(), panda_fixture::ready()}, test::empty_query());
  EXPECT_EQ(planning::uncertified_reference(checker, rest.ref(), panda().limits()), "");
  const Eigen::Vector3d hand = panda().forward_kinematics(panda_fixture::ready())[panda().link_index("panda_hand")].translation();
  planning::ArmChecker blocked(panda(), Eigen::Isometry3d::Identity(),
                               {{"ball", {Shape::sphere(0.05, Eigen::Isometry3d(Eigen::Translation3d(hand)))}}});
  EXPECT_NE(planning::uncertified_reference(blocked, rest.ref(), panda().limits()).find("not certified free"),
            std::string::npos);
}

// The whole-arm suite: every plan's reference blended where it can be, never
// slower than stopping at each corner, its limits kept, the engine's check
// passed (sim.plan() runs it).
TEST(JointProfile, TheSuiteIsNeverSlowerThanStoppingAtCorners) {
  const std::string dir = std::string(VSNET_SOURCE_DIR) + "/assets/scenarios/whole_arm";
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  double sum_blend = 0.0, sum_stop = 0.0;
  for (const std::string& file : files) {
    Simulation blended(load_scenario(file, "whole_arm"), registry());
    Simulation stopping(load_scenario(file, "whole_arm", {"pipeline.trajectory.params.blend=false"}), registry());
    ASSERT_TRUE(blended.plan()) << file << ": " << blended.result().message;
    ASSERT_TRUE(stopping.plan()) << file << ": " << stopping.result().message;
    ASSERT_EQ(blended.path().joint_waypoints, stopping.path().joint_waypoints) << file;
    const double tb = blended.joint_reference()->end(), ts = stopping.joint_reference()->end();
    const double bound = lower_bound(blended.path().joint_waypoints);
    std::printf("%-24s corners %zu: bound %.3f s, blended %.3f s, stopping %.3f s\n",
                fs::path(file).stem().c_str(), blended.path().joint_waypoints.size() - 2, bound, tb, ts);
    EXPECT_LE(tb, ts + 1e-9) << file;
    EXPECT_GE(tb, bound) << file;
    sum_blend += tb, sum_stop += ts;
    expect_within_limits(*blended.joint_reference());
  }
  std::printf("suite: blended %.3f s, stopping %.3f s in all\n", sum_blend, sum_stop);
  EXPECT_LT(sum_blend, sum_stop);
}

}  // namespace
