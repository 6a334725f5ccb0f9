// The engine's side of the stage contract: the input checks it runs once
// before every stage call (check_input), typed parameters (a quoted number
// is a string), the distance field built only for a stage that declares it
// needs one, and a fault decided as a field of the result, not read back
// from its message.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "stage_harness.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/runner.h"
#include "vsnet/runner/simulation.h"
#include "vsnet/scenario/scenario.h"

namespace vsnet {
namespace {

const PluginRegistry& registry() {
  static const PluginRegistry instance({VSNET_BINARY_DIR "/plugins", VSNET_BINARY_DIR "/test_plugins/faulty"});
  return instance;
}

struct ControllerCase {
  RobotState state;
  Reference reference;
  Jacobian J = Jacobian::Identity(6, 7);
  std::vector<JointLimits> limits = std::vector<JointLimits>(7);
  double dt = 0.001;
  ControllerCase() { state = test::completed([] { RobotState s; s.q = Eigen::VectorXd::Zero(7); return s; }()); }
  std::string check() const { return check_input(ControllerInput{state, reference, J, limits, dt}); }
};

TEST(StageChecks, AValidControllerInputPasses) { EXPECT_EQ(ControllerCase().check(), ""); }

TEST(StageChecks, EveryControllerInputBreachIsNamed) {
  ControllerCase c;
  c.state.q = Eigen::VectorXd::Zero(6);
  EXPECT_EQ(c.check(), "state.q has 6 entries, expected 7");
  c = ControllerCase();
  c.state.dq_cmd_prev = Eigen::VectorXd();
  EXPECT_EQ(c.check(), "state.dq_cmd_prev has 0 entries, expected 7");
  c = ControllerCase();
  c.state.dq[3] = std::nan("");
  EXPECT_EQ(c.check(), "state.dq is not finite");
  c = ControllerCase();
  c.limits.pop_back();
  EXPECT_EQ(c.check(), "limits has 6 entries, expected 7");
  c = ControllerCase();
  c.dt = 0.0;
  EXPECT_EQ(c.check(), "dt is not a positive finite period");
  c = ControllerCase();
  c.J(2, 2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(c.check(), "J is not finite");
  c = ControllerCase();
  c.reference.progress = std::nan("");
  EXPECT_EQ(c.check(), "the reference is not finite");
  c = ControllerCase();
  c.reference.q_ref = Eigen::VectorXd::Zero(3);
  EXPECT_EQ(c.check(), "reference.q_ref has 3 entries, expected 7");
  c.reference.q_ref = Eigen::VectorXd::Zero(7);  // optional, and given right
  EXPECT_EQ(c.check(), "");
  c.J = Jacobian(6, 0);
  EXPECT_EQ(c.check(), "J has no columns");
}

TEST(StageChecks, PlannerAndTrajectoryInputs) {
  const RobotView& robot = test::dummy_robot();
  const WorldView world = test::world_with(nullptr);
  const Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  const Eigen::AlignedBox3d bounds;
  TaskSpec task;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(1);
  EXPECT_EQ(check_input(PlannerInput{tool, q, robot, task, bounds, world}), "");
  q[0] = std::nan("");
  EXPECT_EQ(check_input(PlannerInput{tool, q, robot, task, bounds, world}), "start_q is not finite");
  q[0] = 0.0;
  task.via.push_back(Eigen::Vector3d(0, std::nan(""), 0));
  EXPECT_EQ(check_input(PlannerInput{tool, q, robot, task, bounds, world}), "a via point is not finite");

  Path path;
  EXPECT_EQ(check_input(TrajectoryInput{path, robot, world}), "fewer than 2 waypoints");
  path.joint_waypoints = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)};
  EXPECT_EQ(check_input(TrajectoryInput{path, robot, world}), "") << "joint waypoints alone are a path";
  path.joint_waypoints.push_back(Eigen::VectorXd::Zero(2));
  EXPECT_EQ(check_input(TrajectoryInput{path, robot, world}), "a joint waypoint has 2 entries, expected 1");
  path.joint_waypoints.clear();
  path.waypoints = {Eigen::Vector3d::Zero(), Eigen::Vector3d(std::nan(""), 0, 0)};
  EXPECT_EQ(check_input(TrajectoryInput{path, robot, world}), "a waypoint is not finite");
}

std::string setup_error(const std::string& yaml) {
  try {
    validate_setup(parse_scenario(yaml, VSNET_SOURCE_DIR "/tests/inline.yaml"), registry());
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kScenario = R"(name: typed
robot:
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}
pipeline:
  planner: {plugin: straight_line}
  trajectory: {plugin: polyline}
  guidance: {plugin: pursuit}
  controller:
    plugin: dls
    params: {margin: MARGIN}
)";

std::string with_margin(const std::string& margin) {
  std::string yaml = kScenario;
  yaml.replace(yaml.find("MARGIN"), 6, margin);
  return yaml;
}

// The scenario's typed value goes to the schema as it was read: a quoted
// "0.5" is a string, not re-parsed from text into a number.
TEST(StageChecks, AQuotedNumberIsNotANumber) {
  EXPECT_EQ(setup_error(with_margin("0.5")), "(no error)");
  const std::string quoted = setup_error(with_margin("\"0.5\""));
  EXPECT_NE(quoted.find("pipeline.controller.params.margin: expected a number, got \"0.5\""), std::string::npos)
      << quoted;
  const std::string boolean = setup_error(with_margin("true"));
  EXPECT_NE(boolean.find("pipeline.controller.params.margin: expected a number, got \"true\""), std::string::npos)
      << boolean;
}

// A quoted string is that string: "exponential # not really" was re-parsed
// as YAML text, its comment dropped, and accepted as `exponential` (issue 17).
TEST(StageChecks, AQuotedStringKeepsWhatLooksLikeAComment) {
  std::string yaml = with_margin("0.5");
  yaml.replace(yaml.find("{plugin: pursuit}"), 17, "{plugin: los, params: {speed_profile: SPEED}}");
  const auto with_speed = [&](const std::string& speed) {
    std::string text = yaml;
    text.replace(text.find("SPEED"), 5, speed);
    return setup_error(text);
  };
  EXPECT_EQ(with_speed("\"exponential\""), "(no error)");
  const std::string commented = with_speed("\"exponential # not really\"");
  EXPECT_NE(commented.find("pipeline.guidance.params.speed_profile: expected one of linear|exponential, got "
                           "\"exponential # not really\""),
            std::string::npos)
      << commented;
}

TEST(StageChecks, TheFieldIsBuiltOnlyForAStageThatNeedsIt) {
  // straight_line, polyline, pursuit and dls declare no need: no field
  const Scenario plain = parse_scenario(with_margin("0.9"), VSNET_SOURCE_DIR "/tests/inline.yaml");
  Simulation without(plain, registry());
  EXPECT_EQ(without.field(), nullptr);
  EXPECT_EQ(without.world().field, nullptr);
  EXPECT_EQ(without.result().timing.edt_ms, 0.0);
  // los reads it (the speed from the obstacle distance) and says so
  std::string yaml = with_margin("0.9");
  yaml.replace(yaml.find("{plugin: pursuit}"), 17, "{plugin: los}");
  Simulation with(parse_scenario(yaml, VSNET_SOURCE_DIR "/tests/inline.yaml"), registry());
  ASSERT_NE(with.field(), nullptr);
  EXPECT_EQ(with.world().field, with.field());
  EXPECT_FALSE(with.field()->empty());
}

TEST(StageChecks, AFaultIsAFieldOfTheResultDecidedWithTheStatus) {
  std::string yaml = kScenario;
  yaml.replace(yaml.find("plugin: dls"), 11, "plugin: nan_controller");
  yaml.replace(yaml.find("params: {margin: MARGIN}"), 24, "params: {after_ticks: 5}");
  Simulation sim(parse_scenario(yaml, VSNET_SOURCE_DIR "/tests/inline.yaml"), registry());
  sim.run_to_end();
  const RunResult& r = sim.result();
  EXPECT_EQ(r.status, RunStatus::ControllerFailed);
  EXPECT_TRUE(r.fault);
  EXPECT_EQ(r.exit_code(), 3);
  EXPECT_EQ(r.message, "fault: controller nan_controller returned a non-finite or wrong-sized command");
  // an honest failure with a message that happens to start like a fault is not one
  RunResult honest;
  honest.status = RunStatus::PlanningFailed;
  honest.message = "fault: lines in the rock";
  EXPECT_EQ(honest.exit_code(), 1);
}

// The joint-space path of a whole-arm planner reaches the trajectory; one
// that reads tool waypoints only refuses it, and its reason is the message.
TEST(StageChecks, AJointSpacePathReachesTheTrajectoryWhichSaysWhyItRefuses) {
  std::string yaml = with_margin("0.9");
  yaml.replace(yaml.find("{plugin: straight_line}"), 23, "{plugin: joint_planner}");
  Simulation sim(parse_scenario(yaml, VSNET_SOURCE_DIR "/tests/inline.yaml"), registry());
  EXPECT_FALSE(sim.plan());
  EXPECT_EQ(sim.path().joint_waypoints.size(), 2u);
  EXPECT_TRUE(sim.path().waypoints.empty());
  const RunResult& r = sim.result();
  EXPECT_EQ(r.status, RunStatus::PlanningFailed);
  EXPECT_FALSE(r.fault);
  EXPECT_EQ(r.exit_code(), 1);
  EXPECT_EQ(r.message,
            "trajectory polyline: invalid_input: the tool waypoints define no curve (this trajectory reads no "
            "joint waypoints)");
}

TEST(StageChecks, TheEngineOffersAWorldQueryToEveryStage) {
  Simulation sim(parse_scenario(with_margin("0.9"), VSNET_SOURCE_DIR "/tests/inline.yaml"), registry());
  // no obstacles in this scenario: everything is free
  EXPECT_TRUE(std::isinf(sim.world_query().clearance(sim.state().q)));
  EXPECT_EQ(&sim.world().query, &sim.world_query());
  EXPECT_EQ(sim.world().version, 0u);
}

// result() recomputes its timing percentiles after new ticks with three
// linear-time selections; they are the ranks a full sort gives.
TEST(StageChecks, LiveResultPercentilesAreTheSortedRanks) {
  std::mt19937 rng(3);
  std::lognormal_distribution<double> us(3.0, 0.7);
  for (std::size_t n : {1u, 2u, 7u, 100u, 12345u}) {
    std::vector<double> samples(n);
    for (double& v : samples) v = us(rng);
    std::vector<double> sorted = samples;
    std::sort(sorted.begin(), sorted.end());
    const Percentiles p = percentiles(samples);
    EXPECT_EQ(p.median, sorted[static_cast<std::size_t>(std::floor(0.5 * (n - 1)))]);
    EXPECT_EQ(p.p99, sorted[static_cast<std::size_t>(std::floor(0.99 * (n - 1)))]);
    EXPECT_EQ(p.max, sorted.back());
  }
}

}  // namespace
}  // namespace vsnet
