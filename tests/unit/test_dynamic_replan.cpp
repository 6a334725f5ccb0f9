// The net in a moving world (issue 16): the runner's distance field equal to
// a full rebuild at every camera frame, the net's own replans (ReplanTrigger)
// when its plan is blocked or the arm held, and the moving obstacles' poses
// in trace.csv as `vsnet check` reads them.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dynamic_scene.h"
#include "panda_fixture.h"
#include "temp_dir.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/map_setup.h"
#include "vsnet/runner/moving_world.h"
#include "vsnet/runner/replan.h"
#include "vsnet/runner/simulation.h"
#include "vsnet/runner/trace_check.h"
#include "vsnet/runner/trace_writer.h"
#include "vsnet/scenario/scenario.h"

namespace vsnet {
namespace {
namespace fs = std::filesystem;

using dynamic_scene::kDynamic;
using dynamic_scene::registry;
using dynamic_scene::run;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---------------------------------------------------------------- the field

TEST(MovingField, TheRunnersFieldEqualsAFullRebuildAtEveryFrame) {
  const Scenario s = load_scenario(kDynamic + "person_reaches_across.yaml");
  Simulation sim(s, registry());
  ASSERT_NE(sim.field(), nullptr);  // the thesis pipeline reads it
  const MovingWorld world(s);
  std::uint64_t version = sim.world().version;
  int frames = 0;
  while (!sim.done() && sim.time() < 3.0) {
    sim.step(1);
    if (sim.world().version == version) continue;
    version = sim.world().version;
    ++frames;
    const DistanceField full = build_distance_field(s, world.placed(sim.obstacles(), sim.world().obstacles));
    ASSERT_EQ(sim.field()->grid().data(), full.grid().data()) << "t = " << sim.time();
    ASSERT_EQ(sim.field()->squared_data(), full.squared_data()) << "t = " << sim.time();
  }
  EXPECT_GT(frames, 20);
}

// ------------------------------------------------------------- the trigger

TEST(ReplanTrigger, HeldAfterHoldTimeUnlessSlowedOrAtTheGoal) {
  const RobotModel model = panda_fixture::panda();
  const std::vector<Obstacle> obstacles{{"ball", {Shape::sphere(0.05)}, true}};
  ReplanConfig config;
  config.hold_time = 1.0;
  ReplanTrigger trigger(config, model, Eigen::Isometry3d::Identity(), obstacles, {0});
  ASSERT_TRUE(trigger.enabled());
  const Eigen::Vector3d tool(0.4, 0.0, 0.4);
  double t = 0.0;
  EXPECT_EQ(trigger.held(t, tool, 0.3, 1.0), "");
  for (; t < 0.99; t += 0.01) EXPECT_EQ(trigger.held(t, tool, 0.3, 1.0), "") << t;
  EXPECT_NE(trigger.held(1.0, tool + Eigen::Vector3d(0.005, 0, 0), 0.3, 1.0).find("held"), std::string::npos);
  // slowed by speed and separation monitoring: the clock starts again
  EXPECT_EQ(trigger.held(1.01, tool, 0.3, 0.5), "");
  EXPECT_EQ(trigger.held(1.9, tool, 0.3, 1.0), "");
  EXPECT_NE(trigger.held(2.02, tool, 0.3, 1.0), "");
  // near the goal: never held
  ReplanTrigger near(config, model, Eigen::Isometry3d::Identity(), obstacles, {0});
  for (double u = 0.0; u < 3.0; u += 0.01) EXPECT_EQ(near.held(u, tool, 0.005, 1.0), "");
  // moving: never held
  ReplanTrigger moving(config, model, Eigen::Isometry3d::Identity(), obstacles, {0});
  for (double u = 0.0; u < 3.0; u += 0.01)
    EXPECT_EQ(moving.held(u, tool + Eigen::Vector3d(0.02 * u, 0, 0), 0.3, 1.0), "");
}

TEST(ReplanTrigger, CapAndIntervalAndOnlyInAMovingWorld) {
  const RobotModel model = panda_fixture::panda();
  const std::vector<Obstacle> obstacles{{"ball", {Shape::sphere(0.05)}, true}};
  ReplanConfig config;
  config.max_replans = 2;
  config.min_interval = 0.5;
  ReplanTrigger trigger(config, model, Eigen::Isometry3d::Identity(), obstacles, {0});
  EXPECT_TRUE(trigger.may_replan(0.0));
  trigger.replanning(0.0);
  EXPECT_FALSE(trigger.may_replan(0.49));
  EXPECT_TRUE(trigger.may_replan(0.5));
  trigger.replanning(0.5);
  EXPECT_FALSE(trigger.may_replan(10.0));  // the cap
  EXPECT_FALSE(ReplanTrigger(config, model, Eigen::Isometry3d::Identity(), obstacles, {}).enabled());
  config.when_blocked = false;
  EXPECT_FALSE(ReplanTrigger(config, model, Eigen::Isometry3d::Identity(), obstacles, {0}).enabled());
}

// A straight tool path past a ball the net sees moving onto it.
class Line final : public Curve {
 public:
  Line(Eigen::Vector3d a, Eigen::Vector3d b) : a_(a), b_(b) {}
  double length() const override { return (b_ - a_).norm(); }
  Eigen::Vector3d position(double s) const override { return a_ + std::clamp(s / length(), 0.0, 1.0) * (b_ - a_); }
  Eigen::Vector3d tangent(double) const override { return (b_ - a_).normalized(); }
  Eigen::Vector3d second_derivative(double) const override { return Eigen::Vector3d::Zero(); }
  double closest(const Eigen::Vector3d& p, double) const override {
    return std::clamp((p - a_).dot(b_ - a_) / length(), 0.0, length());
  }

 private:
  Eigen::Vector3d a_, b_;
};

TEST(ReplanTrigger, AToolPathIsBlockedWhereItComesCloserThanTheToolIs) {
  const RobotModel model = panda_fixture::panda();
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translation() = Eigen::Vector3d(0.6, 0.5, 0.4);
  const std::vector<Obstacle> obstacles{{"fixed", {Shape::sphere(0.05)}, false},
                                        {"ball", {Shape::sphere(0.05, at)}, true}};
  ReplanConfig config;  // margin 2 cm
  ReplanTrigger trigger(config, model, Eigen::Isometry3d::Identity(), obstacles, {1});
  const Line line(Eigen::Vector3d(0.3, 0.0, 0.4), Eigen::Vector3d(0.9, 0.0, 0.4));
  const Path path{{Eigen::Vector3d(0.3, 0.0, 0.4), Eigen::Vector3d(0.9, 0.0, 0.4)}, {}, {}, ""};
  const Eigen::VectorXd q = panda_fixture::ready();
  std::vector<ObstaclePose> view{{"fixed", Eigen::Isometry3d::Identity()}, {"ball", Eigen::Isometry3d::Identity()}};
  trigger.see(view);
  EXPECT_EQ(trigger.blocked(path, &line, 0.0, line.position(0.0), q), "");  // 45 cm off the line
  // seen 6 cm from the line, its surface 1 cm from it (margin 2 cm): blocked
  view[1].pose.translation() = Eigen::Vector3d(0.0, -0.44, 0.0);
  trigger.see(view);
  const std::string why = trigger.blocked(path, &line, 0.0, line.position(0.0), q);
  EXPECT_NE(why.find("blocked: the tool path comes within"), std::string::npos) << why;
  EXPECT_NE(why.find("ball"), std::string::npos) << why;
  // past it already: the rest of the path leads away
  EXPECT_EQ(trigger.blocked(path, &line, 0.45, line.position(0.45), q), "");
  // a tool held 1 cm from the ball is not blocked by where it already is,
  // only by a path that leads closer
  EXPECT_EQ(trigger.blocked(path, &line, 0.3, Eigen::Vector3d(0.6, 0.0, 0.4), q), "");
}

// ------------------------------------------------------------- the scene

TEST(NetReplans, ABoxLeftOnThePathIsPlannedAroundOrTheRunTimesOut) {
  const fs::path out = test::temp_dir("replan_scene");
  const RunResult replanned = run(kDynamic + "path_blocked_for_good.yaml", "base", out.string());
  EXPECT_EQ(replanned.status, RunStatus::Reached) << replanned.message;
  EXPECT_TRUE(replanned.success());
  EXPECT_TRUE(replanned.contacts.empty());
  ASSERT_FALSE(replanned.dynamic.replans.empty());
  int count = 0;
  for (const ReplanRecord& r : replanned.dynamic.replans) {
    EXPECT_EQ(r.task, 1);
    EXPECT_EQ(r.reason.rfind("blocked: joint path", 0), 0u) << r.reason;
    count += r.replanned;
  }
  EXPECT_GE(count, 1);
  EXPECT_LE(replanned.dynamic.replans.size(), 10u);  // the cap
  const std::string json = read_text(out / "result.json");
  const std::size_t replans = json.find("\"replans\": {");
  ASSERT_NE(replans, std::string::npos) << json;
  EXPECT_EQ(json.find("\"count\": " + std::to_string(count), replans),
            json.find("\"count\": ", replans)) << json;
  // the box's poses in the trace, which vsnet check finds as the scenario moves it
  const Scenario s = load_scenario(kDynamic + "path_blocked_for_good.yaml");
  const TraceTable table = read_trace((out / "trace.csv").string());
  ASSERT_EQ(table.columns.size(), TraceWriter::header(7).size() + 7);
  EXPECT_EQ(table.columns.back(), "obstacle.box_put_down.qz");
  const int z = table.column("obstacle.box_put_down.z");
  ASSERT_GE(z, 0);
  EXPECT_DOUBLE_EQ(table.rows.front()[z], 1.2);
  EXPECT_DOUBLE_EQ(table.rows.back()[z], 0.5);
  const CheckReport check = check_trace(s, (out / "trace.csv").string(), 4);
  EXPECT_TRUE(check.contacts.empty()) << check.text();
  EXPECT_EQ(check.note, "");
  // the same trace against another motion says so
  Scenario other = s;
  other.world.obstacles[1].motion.keyframes.back().xyz[0] += 0.1;
  EXPECT_NE(check_trace(other, (out / "trace.csv").string(), 1).note.find("box_put_down"), std::string::npos);
  fs::remove_all(out);

  const RunResult kept = run(kDynamic + "path_blocked_for_good.yaml", "no_replan");
  EXPECT_EQ(kept.status, RunStatus::Timeout) << kept.message;
  EXPECT_TRUE(kept.dynamic.replans.empty());
}

TEST(NetReplans, AStaticSceneNeverReplansAndWritesNoNewKeysOrColumns) {
  const fs::path out = test::temp_dir("replan_static");
  const RunResult r = run(VSNET_SOURCE_DIR "/assets/scenarios/default.yaml", "base", out.string());
  EXPECT_TRUE(r.success());
  EXPECT_TRUE(r.dynamic.replans.empty());
  EXPECT_EQ(read_text(out / "result.json").find("replans"), std::string::npos);
  EXPECT_EQ(read_text(out / "effective_scenario.yaml").find("replan"), std::string::npos);
  EXPECT_EQ(read_trace((out / "trace.csv").string()).columns, TraceWriter::header(7));
  fs::remove_all(out);
}

TEST(NetReplans, TheReplanBlockLoadsAndRoundTrips) {
  Scenario s = load_scenario(kDynamic + "path_blocked_for_good.yaml", "no_replan");
  EXPECT_FALSE(s.replan.when_blocked);
  const std::string yaml = to_yaml(s);
  EXPECT_NE(yaml.find("replan:"), std::string::npos);
  const Scenario back = parse_scenario(yaml, "back.yaml");
  EXPECT_EQ(back.replan, s.replan);
  const std::string bad =
      "name: s\nrobot: {initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]}\n"
      "task: {goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}}\nreplan: {margin: -0.1}\n";
  EXPECT_THROW(parse_scenario(bad, "bad.yaml"), ScenarioError);
}

}  // namespace
}  // namespace vsnet
