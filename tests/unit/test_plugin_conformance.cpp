// One conformance suite per plugin kind, run against every plugin discovered
// in the build's plugin folder: load, create with defaults, run on a small
// synthetic problem, reset (or re-run), run again and get the same answer.
#include <cmath>
#include <random>

#include <set>

#include <gtest/gtest.h>

#include "stage_harness.h"

#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/world/distance_field.h"

namespace vsnet {
namespace {

constexpr double kPi = 3.14159265358979323846;

const PluginRegistry& registry() {
  // one registry for the whole test program: loading is the slow part
  static const PluginRegistry instance({VSNET_BINARY_DIR "/plugins"});
  return instance;
}

std::vector<std::string> names_of(PluginKind kind) {
  std::vector<std::string> names;
  for (const LoadedPlugin* plugin : registry().of_kind(kind)) names.emplace_back(plugin->info->name);
  return names;
}

// The stages of the tool-space problems below: every discovered one but the
// joint-space stages of the whole-arm pipeline, whose inputs are a Panda
// configuration, a joint path and a joint reference (tests/unit/test_whole_arm.cpp
// runs them as the engine does).
std::vector<std::string> tool_space_names_of(PluginKind kind) {
  static const std::set<std::string> joint_space = {"rrt_connect", "ompl", "joint_profile", "joint_track"};
  std::vector<std::string> names;
  for (const std::string& name : names_of(kind))
    if (!joint_space.count(name)) names.push_back(name);
  return names;
}

std::string param_name(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

TEST(PluginConformance, EveryKindHasAPlugin) {
  for (PluginKind kind : kAllPluginKinds) {
    EXPECT_FALSE(names_of(kind).empty()) << "no " << to_string(kind) << " plugin discovered";
  }
  for (const std::string& line : registry().diagnostics()) ADD_FAILURE() << line;
}

test::PlannerCase planner_problem() {
  test::PlannerCase input;
  input.start_tool = make_pose({0.3, 0.0, 0.5}, {kPi, 0, 0});
  input.task.goal = make_pose({0.5, -0.2, 0.3}, {kPi, 0, 0.4});
  input.task.via = {Eigen::Vector3d(0.45, 0.1, 0.5)};
  input.task.approach_direction = Eigen::Vector3d(0, 0, -1);
  input.task.approach_distance = 0.1;
  input.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1.3));
  return input;
}

// The problem's workspace at 2 cm with a mapped ground and one small block
// away from the task, so planners and guidances that need a field get one.
const DistanceField& synthetic_field() {
  static const DistanceField field = [] {
    VoxelGrid grid(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1.3), 0.02);
    grid.set_floor_occupied(true);
    for (int i = 60; i < 65; ++i)
      for (int j = 80; j < 85; ++j)
        for (int k = 0; k < 10; ++k) grid.set_occupied(i, j, k);
    return DistanceField(std::move(grid));
  }();
  return field;
}

// A zig-zag path of a few legs, not self-intersecting.
Path trajectory_problem() {
  Path path;
  path.waypoints = {Eigen::Vector3d(0.3, 0.0, 0.5), Eigen::Vector3d(0.4, 0.05, 0.5),
                    Eigen::Vector3d(0.45, 0.1, 0.45), Eigen::Vector3d(0.5, -0.1, 0.4),
                    Eigen::Vector3d(0.5, -0.2, 0.3)};
  path.goal_orientation = Eigen::Quaterniond(make_pose({0, 0, 0}, {kPi, 0, 0}).rotation());
  return path;
}

using test::LineCurve;

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

class PlannerConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(PlannerConformance, RunResetRunAgain) {
  {
    const LoadedPlugin* plugin = &registry().find_plugin(PluginKind::Planner, GetParam());
    SCOPED_TRACE(plugin->path);
    auto planner = registry().create_planner(plugin->info->name);
    test::PlannerCase input = planner_problem();
    input.field = &synthetic_field();
    Path path;
    ASSERT_EQ(test::plan(*planner, input, path), PlanStatus::Ok);
    ASSERT_GE(path.waypoints.size(), 2u);
    for (const auto& w : path.waypoints) ASSERT_TRUE(w.allFinite());
    EXPECT_LT((path.waypoints.front() - input.start_tool.translation()).norm(), 0.01);
    EXPECT_LT((path.waypoints.back() - input.task.goal.translation()).norm(),
              input.task.position_tolerance);
    EXPECT_LT(angle_between(path.goal_orientation, Eigen::Quaterniond(input.task.goal.rotation())),
              1e-9);
    // the approach point A is on the path
    const Eigen::Vector3d a = input.task.goal.translation() -
                              input.task.approach_distance * input.task.approach_direction;
    double nearest = 1e9;
    for (const auto& w : path.waypoints) nearest = std::min(nearest, (w - a).norm());
    EXPECT_LT(nearest, 0.02);

    // again, on the same instance and on a new one: the same path
    Path again;
    ASSERT_EQ(test::plan(*planner, input, again), PlanStatus::Ok);
    EXPECT_EQ(again.waypoints, path.waypoints);
    Path fresh;
    ASSERT_EQ(test::plan(*registry().create_planner(plugin->info->name), input, fresh), PlanStatus::Ok);
    EXPECT_EQ(fresh.waypoints, path.waypoints);

    // a task it cannot do is a status with a reason, not an exception
    test::PlannerCase bad = input;
    bad.task.approach_distance = -1.0;
    Path refused;
    EXPECT_NE(test::plan(*planner, bad, refused), PlanStatus::Ok);
    EXPECT_FALSE(refused.reason.empty());
  }
}

class TrajectoryConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(TrajectoryConformance, RunResetRunAgain) {
  {
    const LoadedPlugin* plugin = &registry().find_plugin(PluginKind::Trajectory, GetParam());
    SCOPED_TRACE(plugin->path);
    auto trajectory = registry().create_trajectory(plugin->info->name);
    const Path path = trajectory_problem();
    const Curve* built = test::build(*trajectory, path);
    ASSERT_NE(built, nullptr);
    const Curve& curve = *built;
    const double length = curve.length();
    ASSERT_TRUE(std::isfinite(length));
    EXPECT_GE(length, (path.waypoints.back() - path.waypoints.front()).norm() - 1e-9);
    EXPECT_LT((curve.position(0) - path.waypoints.front()).norm(), 1e-4);
    EXPECT_LT((curve.position(length) - path.waypoints.back()).norm(), 1e-4);
    // queries outside [0, L] clamp
    EXPECT_LT((curve.position(-1) - curve.position(0)).norm(), 1e-12);
    EXPECT_LT((curve.position(length + 1) - curve.position(length)).norm(), 1e-12);

    std::vector<Eigen::Vector3d> samples;
    for (int i = 0; i <= 50; ++i) {
      const double s = length * i / 50.0;
      const Eigen::Vector3d p = curve.position(s);
      ASSERT_TRUE(p.allFinite() && curve.tangent(s).allFinite() &&
                  curve.second_derivative(s).allFinite());
      // arc-length parametrised: a unit tangent
      EXPECT_NEAR(curve.tangent(s).norm(), 1.0, 0.05) << "s = " << s;
      // a point of the curve is its own closest point, from a nearby hint and globally
      EXPECT_NEAR(curve.closest(p, std::max(0.0, s - 0.01)), s, 1e-3) << "s = " << s;
      EXPECT_NEAR(curve.closest(p, std::nan("")), s, 1e-3) << "s = " << s;
      samples.push_back(p);
    }
    // the chord between samples 1/50 apart bounds the curve speed
    for (std::size_t i = 1; i < samples.size(); ++i) {
      EXPECT_LE((samples[i] - samples[i - 1]).norm(), length / 50.0 + 1e-9);
    }

    // rebuild: the same curve
    const Curve* rebuilt = test::build(*trajectory, path);
    ASSERT_NE(rebuilt, nullptr);
    ASSERT_EQ(rebuilt->length(), length);
    for (int i = 0; i <= 50; ++i) {
      EXPECT_EQ(rebuilt->position(length * i / 50.0), samples[i]);
    }
    // a path it cannot follow (joint waypoints only, for these) is a status with a reason
    Path joint_only;
    joint_only.joint_waypoints = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)};
    PlanStatus status = PlanStatus::Ok;
    std::string reason;
    test::build(*trajectory, joint_only, &status, &reason);
    if (status != PlanStatus::Ok) EXPECT_FALSE(reason.empty());
  }
}

// Drives a kinematic tool with the guidance's references; returns the trace of
// references so two runs can be compared.
std::vector<Reference> fly(Guidance& guidance, const Curve& curve, const Eigen::Quaterniond& goal,
                           RobotState& state, int steps, double dt) {
  std::vector<Reference> trace;
  for (int i = 0; i < steps; ++i) {
    state.t = i * dt;
    const Reference ref = test::guide(guidance, curve, state, goal, &synthetic_field());
    trace.push_back(ref);
    state.tool.translation() += ref.v_ref * dt;
    const double angle = ref.w_ref.norm() * dt;
    if (angle > 0) {
      state.tool.linear() =
          Eigen::AngleAxisd(angle, ref.w_ref.normalized()).toRotationMatrix() * state.tool.linear();
    }
  }
  return trace;
}

class GuidanceConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(GuidanceConformance, RunResetRunAgain) {
  {
    const LoadedPlugin* plugin = &registry().find_plugin(PluginKind::Guidance, GetParam());
    SCOPED_TRACE(plugin->path);
    auto guidance = registry().create_guidance(plugin->info->name);
    const LineCurve curve({0.3, 0.0, 0.5}, {0.5, -0.2, 0.3});
    const Eigen::Quaterniond goal(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()));
    RobotState start;
    start.tool = make_pose({0.3, 0.0, 0.5}, {kPi, 0, 0});

    guidance->reset();
    RobotState state = start;
    const Reference first = test::guide(*guidance, curve, state, goal, &synthetic_field());
    EXPECT_TRUE(first.v_ref.allFinite() && first.w_ref.allFinite());
    EXPECT_GT(first.v_ref.dot(curve.tangent(0)), 0.0) << "the first reference goes forward";
    EXPECT_NEAR(first.s_star, 0.0, 1e-9);
    EXPECT_NEAR(first.progress, 0.0, 1e-9);
    EXPECT_LT(first.cross_track.norm(), 1e-9);

    // a kinematic point following the references reaches the end, oriented
    guidance->reset();
    state = start;
    const double dt = 0.002;
    const auto trace = fly(*guidance, curve, goal, state, 15000, dt);
    EXPECT_LT((state.tool.translation() - curve.position(curve.length())).norm(), 1e-3);
    EXPECT_LT(angle_between(Eigen::Quaterniond(state.tool.rotation()), goal), 0.02);
    EXPECT_NEAR(trace.back().progress, 1.0, 0.01);
    EXPECT_LT(trace.back().v_ref.norm(), 1e-3) << "it stops at the end";
    for (const Reference& r : trace) {
      ASSERT_TRUE(r.v_ref.allFinite() && r.w_ref.allFinite() && std::isfinite(r.s_star));
      ASSERT_GE(r.progress, 0.0);
      ASSERT_LE(r.progress, 1.0);
    }

    // reset: the same run again
    guidance->reset();
    state = start;
    const auto again = fly(*guidance, curve, goal, state, 15000, dt);
    ASSERT_EQ(again.size(), trace.size());
    for (std::size_t i = 0; i < trace.size(); ++i) {
      ASSERT_EQ(again[i].v_ref, trace[i].v_ref) << "tick " << i;
      ASSERT_EQ(again[i].w_ref, trace[i].w_ref) << "tick " << i;
      ASSERT_EQ(again[i].s_star, trace[i].s_star) << "tick " << i;
    }
  }
}

struct ControllerProblem {
  Jacobian J;
  std::vector<JointLimits> limits;
  RobotState state;
  Reference reference;
};

ControllerProblem controller_problem(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ControllerProblem p;
  const int n = 7;
  p.J = Jacobian::NullaryExpr(6, n, [&] { return 0.5 * u(rng); });
  p.limits.resize(n);
  p.state.q.resize(n);
  for (int i = 0; i < n; ++i) {
    // Panda-like limits
    p.limits[i] = {.lower = -2.8, .upper = 2.8, .velocity = 2.0, .acceleration = 15.0, .jerk = 7500.0};
    p.state.q[i] = 0.5 * u(rng);
  }
  p.state.dq = p.state.dq_cmd_prev = p.state.dq_cmd_prevprev = Eigen::VectorXd::Zero(n);
  p.reference.v_ref = Eigen::Vector3d(0.05, -0.02, 0.01);
  p.reference.w_ref = Eigen::Vector3d(0.0, 0.1, 0.0);
  return p;
}

// Runs the controller for `ticks` with a perfect joint-velocity robot; returns the commands.
std::vector<Eigen::VectorXd> drive(Controller& controller, ControllerProblem p, int ticks, double dt) {
  std::vector<Eigen::VectorXd> commands;
  for (int k = 0; k < ticks; ++k) {
    Eigen::VectorXd dq;
    const ControlStatus status = test::control(controller, p.state, p.reference, p.J, p.limits, dt, dq);
    EXPECT_NE(status, ControlStatus::Failed) << "tick " << k;
    EXPECT_EQ(dq.size(), 7);
    if (!dq.allFinite() || dq.size() != 7) return commands;
    commands.push_back(dq);
    p.state.q += dq * dt;
    p.state.dq = dq;
    p.state.dq_cmd_prevprev = p.state.dq_cmd_prev;
    p.state.dq_cmd_prev = dq;
    p.state.t += dt;
  }
  return commands;
}

// The limits as the oracle of one joint's next command dq [rad/s] at q
// [rad], after prev and prevprev: "" when it keeps them, else what it
// breaks. The position limit (q + dq dt inside [lower, upper]) and the
// velocity limit hold always; the acceleration and jerk limits whenever
// some command keeps all four at once, and otherwise the status is not Ok
// (limit_shaping.h: the position limit wins, and the controller says so).
std::string limit_breach(const JointLimits& l, double q, double dq, double prev, double prevprev, double dt,
                         ControlStatus status) {
  const double q_next = q + dq * dt;
  if (q_next > l.upper + 1e-12 || q_next < l.lower - 1e-12)
    return "next position " + std::to_string(q_next) + " past a limit";
  if (std::abs(dq) > l.velocity * (1 + 1e-9)) return "velocity " + std::to_string(dq);
  const double centre = 2 * prev - prevprev;  // constant acceleration
  const bool smooth = std::abs(dq - prev) <= l.acceleration * dt * (1 + 1e-9) &&
                      std::abs(dq - centre) <= l.jerk * dt * dt * (1 + 1e-9);
  if (smooth) return "";
  const double lo = std::max({(l.lower - q) / dt, -l.velocity, prev - l.acceleration * dt, centre - l.jerk * dt * dt});
  const double hi = std::min({(l.upper - q) / dt, l.velocity, prev + l.acceleration * dt, centre + l.jerk * dt * dt});
  if (lo <= hi + 1e-12) return "acceleration or jerk broken where a command in [" + std::to_string(lo) + ", " +
                               std::to_string(hi) + "] kept every limit";
  if (status == ControlStatus::Ok) return "acceleration or jerk broken with status Ok";
  return "";
}

class ControllerConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(ControllerConformance, RunResetRunAgain) {
  {
    const LoadedPlugin* plugin = &registry().find_plugin(PluginKind::Controller, GetParam());
    SCOPED_TRACE(plugin->path);
    auto controller = registry().create_controller(plugin->info->name);
    for (unsigned seed : {1u, 2u, 3u}) {
      SCOPED_TRACE("seed " + std::to_string(seed));
      const ControllerProblem p = controller_problem(seed);
      const double dt = 0.001;
      controller->reset();
      const auto commands = drive(*controller, p, 300, dt);
      ASSERT_EQ(commands.size(), 300u);

      // every limit holds, tick by tick (the first tick starts from rest)
      Eigen::VectorXd prev = Eigen::VectorXd::Zero(7), prevprev = prev;
      for (std::size_t k = 0; k < commands.size(); ++k) {
        const Eigen::VectorXd& dq = commands[k];
        for (int i = 0; i < 7; ++i) {
          const JointLimits& lim = p.limits[i];
          ASSERT_LE(std::abs(dq[i]), lim.velocity + 1e-9) << "tick " << k << " joint " << i;
          ASSERT_LE(std::abs(dq[i] - prev[i]) / dt, lim.acceleration * (1 + 1e-9)) << "tick " << k;
          ASSERT_LE(std::abs(dq[i] - 2 * prev[i] + prevprev[i]) / (dt * dt), lim.jerk * (1 + 1e-9))
              << "tick " << k << " joint " << i;
        }
        prevprev = prev;
        prev = dq;
      }
      // after the ramp-up a translation reference moves the tool its way; how
      // far differs by method (a Jacobian transpose is not an inverse, and its
      // linear and angular gains differ), so the kind-wide property is the
      // direction of a pure translation
      ControllerProblem translate = p;
      translate.reference.w_ref.setZero();
      controller->reset();
      const auto moved = drive(*controller, translate, 300, dt);
      ASSERT_FALSE(moved.empty());
      const Eigen::Vector3d achieved = p.J.topRows<3>() * moved.back();
      EXPECT_GT(achieved.dot(translate.reference.v_ref), 0.0);

      // reset: the same commands again
      controller->reset();
      const auto again = drive(*controller, p, 300, dt);
      ASSERT_EQ(again.size(), commands.size());
      for (std::size_t k = 0; k < commands.size(); ++k) ASSERT_EQ(again[k], commands[k]) << "tick " << k;
    }
  }
}

// Random Jacobians, limits and references, changing every few ticks and
// biased to push joints into their position limits: whatever a controller
// commands (short of reporting failure, which ends a run) keeps the limits
// as limit_breach judges them. The oracle is the limits themselves, not the
// controller's own box.
TEST_P(ControllerConformance, RespectsEveryLimitOnRandomInputs) {
  const LoadedPlugin* plugin = &registry().find_plugin(PluginKind::Controller, GetParam());
  SCOPED_TRACE(plugin->path);
  auto controller = registry().create_controller(plugin->info->name);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  const double dt = 0.001;
  const int n = 7;
  long long checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Jacobian J = Jacobian::NullaryExpr(6, n, [&] { return u(rng); });
    std::vector<JointLimits> limits(n);
    RobotState state;
    state.q.resize(n);
    for (int i = 0; i < n; ++i) {
      auto& l = limits[i];
      l.lower = -1.0 - 2 * pos(rng);
      l.upper = 1.0 + 2 * pos(rng);
      l.velocity = 0.5 + 2 * pos(rng);
      l.acceleration = 5 + 15 * pos(rng);
      l.jerk = 1000 + 7000 * pos(rng);
      // start anywhere inside, some right at a limit
      state.q[i] = trial % 4 == 0 ? l.upper - 1e-4 : l.lower + (l.upper - l.lower) * pos(rng);
    }
    state = test::completed(state);
    controller->reset();
    Reference ref;
    for (int k = 0; k < 2000; ++k) {
      if (k % 500 == 0) {
        // large references saturate the velocities and drive joints to their stops
        ref.v_ref = 2.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
        ref.w_ref = 2.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
        ref.progress = pos(rng);
      }
      if (k % 100 == 0) J += 0.05 * Jacobian::NullaryExpr(6, n, [&] { return u(rng); });
      Eigen::VectorXd dq;
      std::string reason;
      const ControlStatus status = test::control(*controller, state, ref, J, limits, dt, dq, nullptr, &reason);
      if (status != ControlStatus::Ok) EXPECT_FALSE(reason.empty()) << "a non-Ok status without a reason";
      if (status == ControlStatus::Failed) break;  // the engine ends the run here
      for (int i = 0; i < n; ++i) {
        ASSERT_EQ(limit_breach(limits[i], state.q[i], dq[i], state.dq_cmd_prev[i], state.dq_cmd_prevprev[i],
                               dt, status),
                  "")
            << "trial " << trial << " tick " << k << " joint " << i;
      }
      ++checked;
      state.q += dq * dt;
      state.dq = dq;
      state.dq_cmd_prevprev = state.dq_cmd_prev;
      state.dq_cmd_prev = dq;
    }
  }
  EXPECT_GT(checked, 10000) << "too few commands were checked to mean anything";
}

// A controller never commands past a position limit. On the Panda (its
// kinematics and limits), with a perfect joint-velocity robot, every
// controller drives each joint in turn to a goal at or 0.3 rad beyond one of
// its limits, from the ready pose and from a start exactly on that limit,
// with a tool twist that asks for the joint motion (J times a joint-space
// P-law, so every method pushes the joint into the stop) and, the second
// time, with that joint reference too (what a whole-arm plan gives qp_soft).
// The oracle is the limits themselves, tick by tick (limit_breach): the
// next position q + dq dt stays inside [lower, upper] whatever the status
// (short of Failed, which ends a run); the acceleration and jerk limits may
// give way only when no command keeps them with the position limit.
struct PositionLimitCase {
  int joint;
  bool upper;        // which limit
  bool start_on;     // start exactly on it (else the ready pose)
  double beyond;     // goal this far [rad] past the limit (0: on it)
  bool joint_reference;
};

std::string describe(const PositionLimitCase& c) {
  return "joint " + std::to_string(c.joint + 1) + (c.upper ? " upper" : " lower") +
         (c.start_on ? ", start on the limit" : ", start ready") + ", goal " +
         (c.beyond > 0 ? std::to_string(c.beyond) + " rad beyond" : std::string("on the limit")) +
         (c.joint_reference ? ", with joint reference" : "");
}

// What each controller is run with: its defaults, and the settings that
// bring its commands closest to the stops.
std::vector<std::vector<std::pair<std::string, std::string>>> limit_settings(const std::string& name) {
  if (name == "qp_soft")
    return {{}, {{"joint_term", "none"}}, {{"position_bound", "braking"}, {"joint_term", "none"}},
            {{"epsilon_mode", "thesis"}, {"joint_term", "none"}}};
  if (name == "dls" || name == "jacobian_transpose") return {{}, {{"position_margin", "0"}}};
  return {{}};
}

TEST_P(ControllerConformance, NeverCommandsPastAPositionLimit) {
  const RobotModel panda = RobotModel::load_urdf(VSNET_SOURCE_DIR "/assets/robots/panda.urdf");
  const Frame tool{panda.link_index("panda_hand_tcp"), Eigen::Isometry3d::Identity()};
  const std::vector<JointLimits>& limits = panda.limits();
  const int n = panda.dof();
  Eigen::VectorXd ready(n);
  ready << 0, -kPi / 4, 0, -3 * kPi / 4, 0, kPi / 2, kPi / 4;
  const double dt = 0.001;
  const int ticks = 1500;
  std::vector<PositionLimitCase> cases;
  for (int joint = 0; joint < n; ++joint)
    for (bool upper : {false, true})
      for (bool start_on : {false, true})
        for (double beyond : {0.0, 0.3})
          for (bool joint_reference : {false, true})
            cases.push_back({joint, upper, start_on, beyond, joint_reference});

  for (const auto& settings : limit_settings(GetParam())) {
    std::string named;
    for (const auto& [key, value] : settings) named += key + "=" + value + " ";
    SCOPED_TRACE("params: " + (named.empty() ? std::string("defaults") : named));
    auto controller = registry().create_controller(
        GetParam(), registry().make_params(PluginKind::Controller, GetParam(), settings));
    double worst_overshoot = 0.0;  // [rad] past a limit, over every case
    std::string worst_case, first_breach;
    long long checked = 0;
    for (const PositionLimitCase& c : cases) {
      const JointLimits& lim = limits[c.joint];
      const double limit = c.upper ? lim.upper : lim.lower;
      const double outward = c.upper ? 1.0 : -1.0;
      Eigen::VectorXd goal = ready;
      goal[c.joint] = limit + outward * c.beyond;
      RobotState state;
      state.q = ready;
      if (c.start_on) state.q[c.joint] = limit;
      state = test::completed(state);
      controller->reset();
      for (int k = 0; k < ticks; ++k) {
        const Poses poses = panda.forward_kinematics(state.q);
        const Jacobian J = panda.jacobian(poses, tool);
        // the joint motion a P-law on the goal asks for, as a tool twist
        const Eigen::VectorXd wanted = (2.0 * (goal - state.q)).cwiseMax(-1.5).cwiseMin(1.5);
        Reference ref;
        ref.v_ref = J.topRows<3>() * wanted;
        ref.w_ref = J.bottomRows<3>() * wanted;
        ref.progress = c.joint_reference ? 1.0 : 0.5;
        if (c.joint_reference) {
          ref.q_ref = goal;
          ref.dq_ref = Eigen::VectorXd::Zero(n);
        }
        Eigen::VectorXd dq;
        std::string reason;
        const ControlStatus status =
            test::control(*controller, state, ref, J, limits, dt, dq, nullptr, &reason);
        if (status == ControlStatus::Failed) break;  // the engine ends the run here
        ASSERT_EQ(dq.size(), n);
        ASSERT_TRUE(dq.allFinite()) << describe(c) << ", tick " << k;
        for (int i = 0; i < n; ++i) {
          const JointLimits& l = limits[i];
          const double q_next = state.q[i] + dq[i] * dt;
          const double over = std::max(q_next - l.upper, l.lower - q_next);
          if (over > worst_overshoot) {
            worst_overshoot = over;
            worst_case = describe(c) + ", tick " + std::to_string(k) + ", joint " + std::to_string(i + 1) +
                         " (" + reason + ")";
          }
          const std::string breach = limit_breach(l, state.q[i], dq[i], state.dq_cmd_prev[i],
                                                  state.dq_cmd_prevprev[i], dt, status);
          if (!breach.empty() && first_breach.empty())
            first_breach = describe(c) + ", tick " + std::to_string(k) + ", joint " + std::to_string(i + 1) +
                           ": " + breach + " (" + reason + ")";
        }
        ++checked;
        state.q += dq * dt;
        state.dq = dq;
        state.dq_cmd_prevprev = state.dq_cmd_prev;
        state.dq_cmd_prev = dq;
        state.t += dt;
      }
    }
    EXPECT_LE(worst_overshoot, 1e-12) << "past a limit by " << worst_overshoot << " rad: " << worst_case;
    EXPECT_EQ(first_breach, "");
    EXPECT_GT(checked, 100000) << "too few commands were checked to mean anything";
  }
}

// one test per discovered plugin, named after it
INSTANTIATE_TEST_SUITE_P(Discovered, PlannerConformance,
                         ::testing::ValuesIn(tool_space_names_of(PluginKind::Planner)), param_name);
INSTANTIATE_TEST_SUITE_P(Discovered, TrajectoryConformance,
                         ::testing::ValuesIn(tool_space_names_of(PluginKind::Trajectory)), param_name);
INSTANTIATE_TEST_SUITE_P(Discovered, GuidanceConformance,
                         ::testing::ValuesIn(tool_space_names_of(PluginKind::Guidance)), param_name);
INSTANTIATE_TEST_SUITE_P(Discovered, ControllerConformance,
                         ::testing::ValuesIn(names_of(PluginKind::Controller)), param_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(PlannerConformance);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(TrajectoryConformance);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(GuidanceConformance);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ControllerConformance);

}  // namespace
}  // namespace vsnet
