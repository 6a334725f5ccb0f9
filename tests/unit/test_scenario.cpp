// Scenario files: good files load with the right values and defaults,
// variants and --set apply, to_yaml round-trips, and every bad file under
// tests/scenarios_bad/ gives exactly the message its `# expect:` line names.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>

#include "error_text.h"
#include "temp_dir.h"

#include "vsnet/scenario/scenario.h"
#include "vsnet/scenario/scenario_variants.h"

namespace vsnet {
namespace {
namespace fs = std::filesystem;

const std::string kGood = VSNET_SOURCE_DIR "/tests/scenarios_good/";
const std::string kBad = VSNET_SOURCE_DIR "/tests/scenarios_bad/";

const std::string kMinimal =
    "name: s\n"
    "robot: {initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]}\n"
    "task: {goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}}\n";

std::string error_of(const std::function<void()>& f) { return test::error_text<ScenarioError>(f); }

std::string parse_error(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  return error_of([&] { parse_scenario(yaml, "s.yaml", "", sets); });
}

std::string abs_path(const std::string& p) {
  return fs::absolute(fs::path(p)).lexically_normal().string();
}

// Every value of a map block: voxel size [m], bounds [m], whether the
// robot's base is an obstacle, the voxel budget.
void expect_map(const MapConfig& map, double voxel_size, const Vec3& min, const Vec3& max, bool base_as_obstacle,
                std::int64_t max_voxels) {
  EXPECT_EQ(map.voxel_size, voxel_size);
  EXPECT_EQ(map.bounds.min, min);
  EXPECT_EQ(map.bounds.max, max);
  EXPECT_EQ(map.robot_base_as_obstacle, base_as_obstacle);
  EXPECT_EQ(map.max_voxels, max_voxels);
}

TEST(Scenario, FullFileLoadsEveryValue) {
  const Scenario s = load_scenario(kGood + "full.yaml");
  EXPECT_EQ(s.name, "pick-place-obstacles");
  EXPECT_EQ(s.description, "full example: every block");
  EXPECT_EQ(s.robot.urdf, abs_path(VSNET_SOURCE_DIR "/assets/robots/panda.urdf"));
  EXPECT_EQ(s.robot.limits, abs_path(VSNET_SOURCE_DIR "/assets/robots/panda_limits.yaml"));
  EXPECT_EQ(s.robot.base.xyz, (Vec3{0.1, 0, 0}));
  EXPECT_EQ(s.robot.base.rpy, (Vec3{0, 0, 0.5}));
  EXPECT_EQ(s.robot.initial_q, (std::vector<double>{0, -0.785, 0, -2.356, 0, 1.571, 0.785}));
  EXPECT_EQ(s.robot.tool.xyz, (Vec3{0, 0, 0.2}));
  EXPECT_EQ(s.robot.tool.rpy, (Vec3{0, 0, 0}));

  EXPECT_FALSE(s.world.ground);
  ASSERT_EQ(s.world.obstacles.size(), 4u);
  const auto& o = s.world.obstacles;
  EXPECT_EQ(o[0].name, "pallet");
  EXPECT_EQ(o[0].kind, ObstacleConfig::Kind::Box);
  EXPECT_EQ(o[0].size, (Vec3{1.2, 0.8, 0.144}));
  EXPECT_EQ(o[0].pose.xyz, (Vec3{0.6, 0, 0.072}));
  EXPECT_EQ(o[1].kind, ObstacleConfig::Kind::Cylinder);
  EXPECT_EQ(o[1].radius, 0.03);
  EXPECT_EQ(o[1].length, 1.0);
  EXPECT_EQ(o[2].kind, ObstacleConfig::Kind::Sphere);
  EXPECT_EQ(o[2].radius, 0.08);
  EXPECT_EQ(o[2].pose.rpy, (Vec3{0.1, 0.2, 0.3}));
  EXPECT_EQ(o[3].kind, ObstacleConfig::Kind::Octomap);
  EXPECT_EQ(o[3].octomap, abs_path(kGood + "maps/shelf.bt"));
  EXPECT_EQ(o[3].pose.xyz, (Vec3{0, 0, 0}));

  expect_map(s.map, 0.01, {-0.5, -0.5, 0}, {0.5, 0.5, 1.0}, false, 2'000'000);

  ASSERT_EQ(s.tasks.size(), 1u);
  const TaskConfig& t = s.tasks[0];
  EXPECT_EQ(t.goal.xyz, (Vec3{0.5, -0.3, 0.25}));
  EXPECT_EQ(t.goal.rpy, (Vec3{3.14159, 0, 0}));
  ASSERT_EQ(t.via.size(), 2u);
  EXPECT_EQ(t.via[1], (Vec3{0.4, 0.1, 0.5}));
  EXPECT_EQ(t.approach.direction, (Vec3{0, 0, -1}));  // normalised from [0, 0, -2]
  EXPECT_EQ(t.approach.distance, 0.05);
  EXPECT_EQ(t.tolerance.position, 0.002);
  EXPECT_EQ(t.tolerance.orientation, 0.03);
  EXPECT_EQ(t.timeout, 12.5);

  EXPECT_EQ(s.sim.dt, 0.0005);
  EXPECT_EQ(s.sim.gravity, (Vec3{0, 0, -9.80665}));
  EXPECT_FALSE(s.sim.abort_on_limit_violation);
  EXPECT_FALSE(s.sim.stop_on_contact);

  EXPECT_EQ(s.pipeline.planner.plugin, "straight_line");
  EXPECT_EQ(s.pipeline.trajectory.plugin, "polyline");
  EXPECT_TRUE(s.pipeline.trajectory.params.empty());
  EXPECT_EQ(s.pipeline[Stage::Guidance].plugin, "pursuit");
  ASSERT_NE(s.pipeline.guidance.find("lookahead"), nullptr);
  EXPECT_EQ(s.pipeline.guidance.find("lookahead")->value.number, 0.03);

  const auto& p = s.pipeline.controller.params;
  ASSERT_EQ(p.size(), 5u);  // in file order
  EXPECT_EQ(p[0].key, "damping");
  EXPECT_EQ(p[0].value.type, ParamValue::Type::Number);
  EXPECT_EQ(p[0].value.number, 0.01);
  EXPECT_EQ(p[0].path, "pipeline.controller.params.damping");
  EXPECT_EQ(p[0].mark.line, 40);
  EXPECT_EQ(p[0].mark.column, 16);
  EXPECT_EQ(p[0].key_mark.column, 7);
  EXPECT_EQ(p[1].value.type, ParamValue::Type::Bool);
  EXPECT_TRUE(p[1].value.boolean);
  EXPECT_EQ(p[2].value.type, ParamValue::Type::String);
  EXPECT_EQ(p[2].value.text, "fast");
  EXPECT_EQ(p[3].value.type, ParamValue::Type::String);  // quoted: never a number
  EXPECT_EQ(p[3].value.text, "0.5");
  EXPECT_EQ(p[4].value.type, ParamValue::Type::NumberList);
  EXPECT_EQ(p[4].value.numbers, (std::vector<double>{1, 2.5, -3}));

  EXPECT_EQ(s.variant_names, (std::vector<std::string>{"no_joint_term", "slow"}));
  EXPECT_EQ(s.variant, "base");

  // marks point at what was written, defaults at their enclosing block
  EXPECT_EQ(s.mark("robot.initial_q").line, 8);
  EXPECT_EQ(s.mark("robot.initial_q[1]").column, 18);
  EXPECT_EQ(s.mark("world.obstacles[2].radius").line, 15);  // not recorded: its parent
  EXPECT_EQ(s.mark("pipeline.trajectory.params").line, 35);
}

TEST(Scenario, MinimalFileGetsEveryDefault) {
  const Scenario s = load_scenario(kGood + "minimal.yaml");
  EXPECT_EQ(s.robot.urdf, bundled_urdf_path());
  // the limits file the robot model reads beside the URDF, named
  EXPECT_EQ(s.robot.limits, bundled_asset_dir() + "/robots/panda_limits.yaml");
  EXPECT_EQ(s.robot.base.xyz, (Vec3{0, 0, 0}));
  EXPECT_EQ(s.robot.tool.parent, "panda_link8");
  EXPECT_EQ(s.robot.tool.xyz, (Vec3{0, 0, 0.1034}));
  EXPECT_EQ(s.robot.tool.rpy, (Vec3{0, 0, -0.7854}));
  EXPECT_TRUE(s.world.ground);
  EXPECT_TRUE(s.world.obstacles.empty());
  expect_map(s.map, 0.02, {-1, -1, 0}, {1, 1, 1.3}, true, 50'000'000);
  ASSERT_EQ(s.tasks.size(), 1u);
  EXPECT_TRUE(s.tasks[0].via.empty());
  EXPECT_EQ(s.tasks[0].approach.direction, (Vec3{0, 0, -1}));
  EXPECT_EQ(s.tasks[0].approach.distance, 0.10);
  EXPECT_EQ(s.tasks[0].tolerance.position, 0.001);
  EXPECT_EQ(s.tasks[0].tolerance.orientation, 0.02);
  EXPECT_EQ(s.tasks[0].timeout, 30);
  EXPECT_EQ(s.sim.dt, 0.001);
  EXPECT_EQ(s.sim.gravity, (Vec3{0, 0, -9.81}));
  EXPECT_TRUE(s.sim.abort_on_limit_violation);
  EXPECT_TRUE(s.sim.stop_on_contact);
  for (Stage stage : kStages) {
    EXPECT_EQ(s.pipeline[stage].plugin, default_plugin(stage));
    EXPECT_TRUE(s.pipeline[stage].params.empty());
  }
  EXPECT_TRUE(s.variant_names.empty());
  // a missing required block's fields map to the block that should hold them
  EXPECT_EQ(s.mark("sim.dt").line, 2);
}

TEST(Scenario, TasksListKeepsOrder) {
  const Scenario s = load_scenario(kGood + "tasks.yaml");
  ASSERT_EQ(s.tasks.size(), 2u);
  EXPECT_EQ(s.tasks[0].goal.xyz, (Vec3{0.5, 0, 0.4}));
  EXPECT_EQ(s.tasks[0].timeout, 30);
  EXPECT_EQ(s.tasks[1].goal.xyz, (Vec3{0.4, 0.2, 0.3}));
  EXPECT_EQ(s.tasks[1].timeout, 5);
  EXPECT_EQ(s.mark("tasks[1].timeout").line, 7);
}

TEST(Scenario, VariantDeepMerges) {
  const Scenario base = load_scenario(kGood + "full.yaml", "base");
  const Scenario v = load_scenario(kGood + "full.yaml", "no_joint_term");
  EXPECT_EQ(v.variant, "no_joint_term");
  // the one parameter changes; its siblings and the plugin name stay
  const auto& p = v.pipeline.controller.params;
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p[0].key, "damping");
  EXPECT_EQ(p[0].value.number, 0);
  EXPECT_EQ(p[0].mark.line, 46);  // the variant's line, for messages
  EXPECT_EQ(p[2].value.text, "fast");
  EXPECT_EQ(v.pipeline.controller.plugin, "dls");
  EXPECT_EQ(to_yaml(load_scenario(kGood + "full.yaml", "")), to_yaml(base));

  const Scenario slow = load_scenario(kGood + "full.yaml", "slow");
  EXPECT_EQ(slow.sim.dt, 0.002);
  EXPECT_FALSE(slow.sim.stop_on_contact);               // merged, not replaced
  EXPECT_EQ(slow.tasks[0].tolerance.position, 0.01);
  EXPECT_EQ(slow.tasks[0].tolerance.orientation, 0.03);  // sibling kept
  EXPECT_EQ(slow.tasks[0].timeout, 12.5);
  ASSERT_EQ(slow.world.obstacles.size(), 1u);            // a sequence replaces
  EXPECT_EQ(slow.world.obstacles[0].name, "only");
  EXPECT_FALSE(slow.world.ground);
}

TEST(Scenario, VariantErrorsNameTheWholeKeyPath) {
  const std::string yaml = kMinimal +
                           "sim: {dt: 0.002}\n"
                           "variants:\n"
                           "  bad_type: {sim: {dt: fast}}\n"
                           "  bad_key: {sim: {dtt: 1}}\n"
                           "  bad_item: {robot: {initial_q: [0, x]}}\n"
                           "  good: {pipeline: {controller: {params: {mu: 0.5}}}}\n";
  auto error = [&](const std::string& variant, const std::vector<std::string>& sets = {}) {
    return error_of([&] { parse_scenario(yaml, "s.yaml", variant, sets); });
  };
  EXPECT_EQ(error("bad_type"),
            "s.yaml:6:24: variants.bad_type.sim.dt: expected a positive number [s], got \"fast\"");
  EXPECT_EQ(error("bad_key"),
            "s.yaml:7:19: variants.bad_key.sim.dtt: expected one of dt, gravity, "
            "abort_on_limit_violation, stop_on_contact, got unknown key \"dtt\"");
  EXPECT_EQ(error("bad_item"),
            "s.yaml:8:37: variants.bad_item.robot.initial_q[1]: expected a number, got \"x\"");
  // the base's values and --set arguments keep their plain paths
  EXPECT_EQ(error("", {"sim.dt=fast"}),
            "--set sim.dt=fast: sim.dt: expected a positive number [s], got \"fast\"");
  EXPECT_EQ(error("bad_type", {"sim.dt=-1"}),
            "--set sim.dt=-1: sim.dt: expected a positive number [s], got -1");

  // marks stay under the plain key path; checks after loading name the variant too
  const Scenario s = parse_scenario(yaml, "s.yaml", "good");
  EXPECT_EQ(s.mark("pipeline.controller.params.mu").line, 9);
  EXPECT_EQ(s.mark("pipeline.controller.params.mu").variant, "good");
  EXPECT_EQ(s.mark("sim.dt").variant, "");
  const ParamEntry& mu = s.pipeline.controller.params.at(0);
  EXPECT_EQ(std::string(error_at(s, mu.mark, mu.path, "expected a number <= 0.1, got 0.5").what()),
            "s.yaml:9:47: variants.good.pipeline.controller.params.mu: expected a number <= 0.1, "
            "got 0.5");
}

TEST(Scenario, SetOverridesNumbersBoolsListsAndStrings) {
  const Scenario s = parse_scenario(
      kMinimal, "s.yaml", "",
      {"sim.dt=0.002", "sim.stop_on_contact=false", "sim.gravity=[0, 0, -1.62]",
       "pipeline.controller.plugin=dls", "pipeline.controller.params.mu=0.01",
       "pipeline.controller.params.mode=fast", "task.goal.xyz=[0.1,0.2,0.3]",
       "world.obstacles=[{name: b, sphere: 0.1}]", "world.obstacles.0.sphere=0.2"});
  EXPECT_EQ(s.sim.dt, 0.002);
  EXPECT_FALSE(s.sim.stop_on_contact);
  EXPECT_EQ(s.sim.gravity, (Vec3{0, 0, -1.62}));
  EXPECT_EQ(s.pipeline.controller.plugin, "dls");
  ASSERT_EQ(s.pipeline.controller.params.size(), 2u);
  EXPECT_EQ(s.pipeline.controller.params[0].value.number, 0.01);
  EXPECT_EQ(s.pipeline.controller.params[0].mark.set_arg, "pipeline.controller.params.mu=0.01");
  EXPECT_EQ(s.pipeline.controller.params[1].value.text, "fast");
  EXPECT_EQ(s.tasks[0].goal.xyz, (Vec3{0.1, 0.2, 0.3}));
  EXPECT_EQ(s.tasks[0].goal.rpy, (Vec3{3.14159, 0, 0}));
  ASSERT_EQ(s.world.obstacles.size(), 1u);
  EXPECT_EQ(s.world.obstacles[0].radius, 0.2);
  // later --set wins; a set applies after the variant
  EXPECT_EQ(parse_scenario(kMinimal, "s.yaml", "", {"sim.dt=0.1", "sim.dt=0.2"}).sim.dt, 0.2);
  EXPECT_EQ(load_scenario(kGood + "full.yaml", "slow", {"sim.dt=0.003"}).sim.dt, 0.003);
}

TEST(Scenario, SetSelectsAnObstacleByItsName) {
  const Scenario s = load_scenario(
      kGood + "full.yaml", "",
      {"world.obstacles.pole.pose.xyz=[1, 2, 3]", "world.obstacles.ball.sphere=0.5"});
  ASSERT_EQ(s.world.obstacles.size(), 4u);
  EXPECT_EQ(s.world.obstacles[1].name, "pole");
  EXPECT_EQ(s.world.obstacles[1].pose.xyz, (Vec3{1, 2, 3}));
  EXPECT_EQ(s.world.obstacles[2].radius, 0.5);
  EXPECT_EQ(s.world.obstacles[0].pose.xyz, (Vec3{0.6, 0, 0.072}));  // the others stay
  // a wrong value is named by the item's index, where the reader looks for it
  auto set_error = [](const std::string& set) {
    return error_of([&] { load_scenario(kGood + "full.yaml", "", {set}); });
  };
  EXPECT_EQ(set_error("world.obstacles.pole.pose.xyz=[1]"),
            "--set world.obstacles.pole.pose.xyz=[1]: world.obstacles[1].pose.xyz: "
            "expected 3 numbers, got 1");
  EXPECT_EQ(set_error("world.obstacles.nosuch.sphere=1"),
            "--set world.obstacles.nosuch.sphere=1: world.obstacles: expected an index or the name of an "
            "item (named pallet, pole, ball, scan), got \"nosuch\"");
}

TEST(Scenario, SetErrorsNameTheArgument) {
  EXPECT_EQ(parse_error(kMinimal, {"sim.dtt=0.1"}),
            "--set sim.dtt=0.1: sim.dtt: expected one of dt, gravity, "
            "abort_on_limit_violation, stop_on_contact, got unknown key \"dtt\"");
  EXPECT_EQ(parse_error(kMinimal, {"sim.dt=fast"}),
            "--set sim.dt=fast: sim.dt: expected a positive number [s], got \"fast\"");
  EXPECT_EQ(parse_error(kMinimal, {"sim.gravity=[1,2]"}),
            "--set sim.gravity=[1,2]: sim.gravity: expected 3 numbers, got 2");
  EXPECT_EQ(parse_error(kMinimal, {"sim.dt=[1,"}).rfind(
                "--set sim.dt=[1,: expected valid YAML, got a syntax error: ", 0),
            0u);
  EXPECT_EQ(parse_error(kMinimal, {"name.x=1"}),
            "--set name.x=1: name: expected a mapping to set x in, got \"s\"");
  EXPECT_EQ(parse_error(kMinimal, {"sim..dt=1"}),
            "--set sim..dt=1: sim..dt: expected a dotted key path, got an empty segment");
}

// What a run may cost (scenario_limits.h): every shape's sizes are capped,
// the capsule's too.
TEST(Scenario, EveryShapesSizeIsCapped) {
  auto with = [](const std::string& shape) {
    return kMinimal + "world:\n  obstacles:\n    - {name: o, " + shape + "}\n";
  };
  EXPECT_EQ(parse_error(with("capsule: {radius: 1000, length: 0.1}")),
            "s.yaml:6:35: world.obstacles[0].capsule.radius: expected at most 100 [m], got 1000");
  EXPECT_EQ(parse_error(with("capsule: {radius: 0.1, length: 1e6}")),
            "s.yaml:6:48: world.obstacles[0].capsule.length: expected at most 100 [m], got 1e+06");
  EXPECT_EQ(parse_error(with("cylinder: {radius: 0.1, length: 1e6}")),
            "s.yaml:6:49: world.obstacles[0].cylinder.length: expected at most 100 [m], got 1e+06");
  EXPECT_EQ(parse_error(with("capsule: {radius: 100, length: 100}")), "(no error)");
}

TEST(Scenario, ToYamlRoundTripsExactly) {
  for (const char* variant : {"", "no_joint_term", "slow"}) {
    const Scenario s = load_scenario(kGood + "full.yaml", variant,
                                     {"sim.dt=0.1234567890123456789", "map.voxel_size=1e-2"});
    const std::string first = to_yaml(s);
    EXPECT_EQ(first.find("variants"), std::string::npos);
    // written beside the original so that relative paths would still resolve
    const std::string path = VSNET_BINARY_DIR "/effective_scenario_test.yaml";
    std::ofstream(path) << first;
    const Scenario again = load_scenario(path);
    EXPECT_EQ(to_yaml(again), first) << first;
    EXPECT_EQ(again.sim.dt, s.sim.dt);  // bit for bit
    EXPECT_EQ(again.tasks[0].approach.direction, s.tasks[0].approach.direction);
    EXPECT_EQ(again.pipeline.controller.params.size(), s.pipeline.controller.params.size());
    for (std::size_t i = 0; i < s.pipeline.controller.params.size(); ++i) {
      const ParamValue& a = s.pipeline.controller.params[i].value;
      const ParamValue& b = again.pipeline.controller.params[i].value;
      EXPECT_EQ(a.type, b.type);
      EXPECT_EQ(a.text, b.text);
      EXPECT_EQ(a.number, b.number);
      EXPECT_EQ(a.numbers, b.numbers);
    }
    fs::remove(path);
  }
  // an approach direction that is not a power-of-two multiple of a unit vector
  const Scenario odd = parse_scenario(
      kMinimal + "", "s.yaml", "", {"task.approach.direction=[1, 2, 3]"});
  const std::string text = to_yaml(odd);
  EXPECT_EQ(to_yaml(parse_scenario(text, "s.yaml")), text);
}

TEST(Scenario, BundledAssetsAreFoundBesideTheEngineNotInTheSourceTree) {
  // the build tree mirrors the installed layout: <build>/share/vsnet/assets
  const fs::path beside_build = fs::path(VSNET_BINARY_DIR "/share/vsnet/assets").lexically_normal();
  EXPECT_EQ(bundled_asset_dir(), beside_build.string());
  EXPECT_TRUE(fs::is_regular_file(bundled_urdf_path()));
  const Scenario s = parse_scenario(
      "name: s\n"
      "robot: {urdf: bundled:robots/panda.urdf, limits: 'bundled:robots/panda_limits.yaml',\n"
      "        initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]}\n"
      "task: {goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}}\n",
      "/nowhere/s.yaml");
  EXPECT_EQ(s.robot.urdf, bundled_urdf_path());
  EXPECT_EQ(s.robot.limits, bundled_asset_dir() + "/robots/panda_limits.yaml");
  EXPECT_EQ(parse_error("name: s\nrobot: {urdf: bundled:robots/nosuch.urdf, initial_q: [0]}\n"
                        "task: {goal: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}\n"),
            "s.yaml:2:15: robot.urdf: expected an existing file, got \"bundled:robots/nosuch.urdf\" "
            "(no such file: " + bundled_asset_dir() + "/robots/nosuch.urdf)");
}

TEST(Scenario, EffectiveScenarioNamesFilesPortably) {
  // the bundled files as bundled:..., reached through any path; others absolute
  EXPECT_EQ(portable_path(bundled_urdf_path()), "bundled:robots/panda.urdf");
  EXPECT_EQ(portable_path(VSNET_SOURCE_DIR "/assets/robots/../robots/panda.urdf"),
            "bundled:robots/panda.urdf");
  const std::string map = kGood + "maps/shelf.bt";
  EXPECT_EQ(portable_path(map), map);
  const std::string text = to_yaml(load_scenario(kGood + "full.yaml"));
  EXPECT_NE(text.find("  urdf: \"bundled:robots/panda.urdf\"\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  limits: \"bundled:robots/panda_limits.yaml\"\n"), std::string::npos) << text;
  EXPECT_NE(text.find("octomap: \"" + fs::path(map).lexically_normal().string() + "\""),
            std::string::npos) << text;
  EXPECT_EQ(text.find(VSNET_SOURCE_DIR "/assets"), std::string::npos) << text;
  // read from a folder where no relative path would resolve: the same scenario
  EXPECT_EQ(to_yaml(parse_scenario(text, "/nowhere/e.yaml")), text);
  // a URDF without a limits file beside it: no limits, and no `limits: ""`
  const fs::path dir = fs::path(VSNET_BINARY_DIR) / "test_tmp" / "bare_urdf";
  fs::create_directories(dir);
  fs::copy_file(bundled_urdf_path(), dir / "arm.urdf", fs::copy_options::overwrite_existing);
  const Scenario bare = parse_scenario(kMinimal, (dir / "s.yaml").string(), "",
                                       {"robot.urdf=arm.urdf"});
  EXPECT_EQ(bare.robot.limits, "");
  EXPECT_EQ(to_yaml(bare).find("  limits:"), std::string::npos) << to_yaml(bare);
}

TEST(Scenario, ErrorAtFormatsLaterChecks) {
  const Scenario s = load_scenario(kGood + "full.yaml", "", {"pipeline.guidance.params.speed=9"});
  const ParamEntry& damping = *s.pipeline.controller.find("damping");
  EXPECT_EQ(error_at(s, damping.mark, damping.path, "expected at most 1, got 0.01").what(),
            kGood + "full.yaml:40:16: pipeline.controller.params.damping: expected at most 1, "
                    "got 0.01");
  const ParamEntry& speed = *s.pipeline.guidance.find("speed");
  EXPECT_EQ(error_at(s, speed.mark, speed.path, "expected at most 1, got 9").what(),
            std::string("--set pipeline.guidance.params.speed=9: "
                        "pipeline.guidance.params.speed: expected at most 1, got 9"));
  EXPECT_EQ(error_at(s, {}, "robot", "expected x, got y").what(),
            kGood + "full.yaml: robot: expected x, got y");
}

TEST(Scenario, MissingFileIsAnError) {
  EXPECT_EQ(error_of([] { load_scenario("/nonexistent/s.yaml"); }),
            "/nonexistent/s.yaml: expected a scenario file, got no such file");
  EXPECT_EQ(error_of([] { load_scenario(kGood); }),
            kGood + ": expected a scenario file, got a directory");
}

TEST(Scenario, NumbersFollowYamlNotCpp) {
  // a plain "+1.5" or "1e-3" is a number; "yes" is not a boolean
  EXPECT_EQ(parse_scenario(kMinimal + "sim: {dt: +1e-3}\n", "s.yaml").sim.dt, 0.001);
  EXPECT_EQ(parse_error(kMinimal + "sim: {dt: 0x}\n"),
            "s.yaml:4:11: sim.dt: expected a positive number [s], got \"0x\"");
  EXPECT_EQ(parse_error(kMinimal + "sim: {stop_on_contact: on}\n"),
            "s.yaml:4:24: sim.stop_on_contact: expected true or false, got \"on\"");
}

// --- every file in tests/scenarios_bad/ -------------------------------------

struct BadCase {
  std::string expect;
  std::string variant;
  std::vector<std::string> sets;
};

// Reads the leading `# expect: MESSAGE`, `# variant: NAME` and `# set: KEY=VALUE`
// (repeatable) comment lines of a bad file.
BadCase read_header(const std::string& path) {
  BadCase c;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.rfind("# ", 0) == 0) {
    auto value = [&](const std::string& tag) -> std::optional<std::string> {
      if (line.rfind("# " + tag + ": ", 0) != 0) return std::nullopt;
      return line.substr(tag.size() + 4);
    };
    if (auto v = value("expect")) c.expect = *v;
    if (auto v = value("variant")) c.variant = *v;
    if (auto v = value("set")) c.sets.push_back(*v);
  }
  // {file} is the file as loaded, {dir} its folder (for resolved paths)
  for (const auto& [key, value] :
       {std::pair<std::string, std::string>{"{file}", path},
        {"{dir}", fs::absolute(path).parent_path().lexically_normal().string()}})
    if (auto at = c.expect.find(key); at != std::string::npos) c.expect.replace(at, key.size(), value);
  return c;
}

TEST(Scenario, EveryBadFileGivesItsMessage) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(kBad))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  EXPECT_GE(files.size(), 25u);
  for (const std::string& file : files) {
    const BadCase c = read_header(file);
    ASSERT_FALSE(c.expect.empty()) << file << " has no `# expect:` line";
    const std::string got = error_of([&] { load_scenario(file, c.variant, c.sets); });
    EXPECT_EQ(got, c.expect) << fs::path(file).filename();
  }
}


// validate reads a file's variants through load_scenario_variants (parsed
// once, linear in their number): each must be exactly what loading that one
// variant gives, in file order, base first.
TEST(Scenario, AllVariantsAtOnceEqualEachLoadedAlone) {
  int compared = 0;
  for (const auto& entry : std::filesystem::directory_iterator(VSNET_SOURCE_DIR "/assets/scenarios/thesis")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string file = entry.path().string();
    SCOPED_TRACE(file);
    const std::vector<Scenario> all = load_scenario_variants(file);
    const Scenario base = load_scenario(file);
    ASSERT_EQ(all.size(), base.variant_names.size() + 1);
    EXPECT_EQ(to_yaml(all[0]), to_yaml(base));
    EXPECT_EQ(all[0].variant, base.variant);
    for (std::size_t i = 0; i < base.variant_names.size(); ++i) {
      const Scenario alone = load_scenario(file, base.variant_names[i]);
      EXPECT_EQ(all[i + 1].variant, base.variant_names[i]);
      EXPECT_EQ(to_yaml(all[i + 1]), to_yaml(alone)) << base.variant_names[i];
      ++compared;
    }
  }
  EXPECT_GT(compared, 5);
  // a bad variant fails the whole file, with the message loading it alone gives
  const std::string dir = test::temp_dir("variants_at_once");
  const std::string bad = dir + "/bad.yaml";
  std::ofstream(bad) << "name: v\ntask: {goal: {xyz: [0.5, 0, 0.4]}}\n"
                        "variants:\n  ok: {task: {timeout: 5}}\n  broken: {task: {timeout: -1}}\n";
  std::string alone, at_once;
  try { load_scenario(bad, "broken"); } catch (const ScenarioError& e) { alone = e.what(); }
  try { load_scenario_variants(bad); } catch (const ScenarioError& e) { at_once = e.what(); }
  EXPECT_FALSE(alone.empty());
  EXPECT_EQ(at_once, alone);
}

}  // namespace
}  // namespace vsnet
