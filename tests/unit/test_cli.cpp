// The vsnet command as users and scripts see it: exit codes, result.json,
// trace.csv, effective_scenario.yaml, determinism, plugin faults, `check`.
#include <regex>

#include <gtest/gtest.h>

#include "cli_harness.h"

using namespace cli_harness;

namespace {

// result.json without its timing block (the only part allowed to differ)
std::string without_timing(const std::string& json) {
  const auto begin = json.find("\"timing\": {");
  const auto end = json.find("\"plugins\": {");
  if (begin == std::string::npos || end == std::string::npos) return json;
  return json.substr(0, begin) + json.substr(end);
}

std::string scenario(const std::string& name) { return kSource + "/tests/scenarios_cli/" + name; }
const std::string kDefault = kSource + "/assets/scenarios/default.yaml";
const std::string kFaulty = " --plugin-path " + kBinary + "/test_plugins/faulty";

// Runs `vsnet run ARGS --out OUT`, expects exit `code` and result.json's
// `status`; returns result.json.
std::string run_expecting(const std::string& args, const fs::path& out, int code, const std::string& status) {
  const Outcome o = run_vsnet("run " + args + " --out " + out.string());
  EXPECT_EQ(o.code, code) << o.out << o.err;
  const std::string result = slurp(out / "result.json");
  EXPECT_NE(result.find("\"status\": \"" + status + "\""), std::string::npos) << result;
  return result;
}

// The CLI scenario `file` (with `options`) run into a new folder `name`: a
// collision (exit 1) of a link matching the regex `link` with `obstacle`.
std::string run_into_collision(const std::string& name, const std::string& file, const std::string& options,
                               const std::string& link, const std::string& obstacle) {
  const std::string result = run_expecting(scenario(file) + options, temp_dir(name), 1, "collision");
  EXPECT_TRUE(std::regex_search(
      result, std::regex("\"link\": \"" + link + "\",\\s*\"obstacle\": \"" + obstacle + "\"")))
      << result;
  return result;
}

// The default scenario with the faulty test plugin that `set` chooses, run
// into `out`: an internal fault (exit 3) with `status`.
std::string run_into_fault(const fs::path& out, const std::string& set, const std::string& status) {
  return run_expecting(kDefault + kFaulty + " --set " + set, out, 3, status);
}

}  // namespace

TEST(Cli, RunDefaultWritesResultTraceAndEffectiveScenario) {
  const fs::path out = temp_dir("default");
  const Outcome o = run_vsnet("run " + kDefault + " --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_NE(o.out.find("default [base]: reached (success)"), std::string::npos) << o.out;
  const std::string result = slurp(out / "result.json");
  for (const char* field :
       {"\"schema\": \"vsnet.result/1\"", "\"status\": \"reached\"", "\"success\": true",
        "\"collision_free\": true", "\"min_clearance_m\"", "\"min_clearance_link\": \"panda_",
        "\"min_clearance_obstacle\": \"side_box\"", "\"time_to_goal_s\"", "\"cross_track_error_m\"",
        "\"limit_violations\"", "\"joint_limit_margin_min_rad\"", "\"waypoints\"", "\"controller_us\"",
        "\"step_us\"", "\"real_time_factor\"", "\"planner\"", "\"vsnet_version\""})
    EXPECT_NE(result.find(field), std::string::npos) << field;
  std::ifstream trace(out / "trace.csv");
  std::string header;
  std::getline(trace, header);
  EXPECT_EQ(header.rfind("t,q1,q2,q3,q4,q5,q6,q7,dq1,", 0), 0u) << header;
  EXPECT_NE(header.find("cmd_dq7,tool_x,tool_y,tool_z,tool_qw,tool_qx,tool_qy,tool_qz,s_star,"
                        "cross_track_m,v_ref_x,v_ref_y,v_ref_z,w_ref_x,w_ref_y,w_ref_z,"
                        "min_clearance_m,controller_us"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(out / "effective_scenario.yaml"));
}

TEST(Cli, DeterministicAndEffectiveScenarioReproducesTheRun) {
  const fs::path a = temp_dir("det_a"), b = temp_dir("det_b"), c = temp_dir("det_c");
  ASSERT_EQ(run_vsnet("run " + kDefault + " --out " + a.string()).code, 0);
  ASSERT_EQ(run_vsnet("run " + kDefault + " --out " + b.string()).code, 0);
  ASSERT_EQ(run_vsnet("run " + (a / "effective_scenario.yaml").string() + " --out " + c.string()).code, 0);
  const std::string ra = without_timing(slurp(a / "result.json"));
  EXPECT_EQ(ra.find("\"timing\""), std::string::npos);
  EXPECT_EQ(ra, without_timing(slurp(b / "result.json")));
  EXPECT_EQ(ra, without_timing(slurp(c / "result.json")));
  EXPECT_EQ(slurp(a / "effective_scenario.yaml"), slurp(c / "effective_scenario.yaml"));
}

TEST(Cli, SetOverridesAndVariantNameInResult) {
  const fs::path out = temp_dir("set");
  const Outcome o = run_vsnet("run " + kDefault + " --no-trace --out " + out.string() +
                          " --set pipeline.guidance.params.v_max=0.3");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_FALSE(fs::exists(out / "trace.csv"));
  EXPECT_NE(slurp(out / "effective_scenario.yaml").find("\"v_max\": 0.3"), std::string::npos);
}

TEST(Cli, CollisionIsReportedWithLinkAndObstacle) {
  const std::string result = run_into_collision("wall", "wall.yaml", "", "panda_[a-z0-9]+", "wall");
  EXPECT_NE(result.find("\"collision_free\": false"), std::string::npos);
}

TEST(Cli, NanFromControllerIsAFaultWithResultWritten) {
  const fs::path out = temp_dir("nan");
  const std::string result = run_into_fault(out, "pipeline.controller.plugin=nan_controller", "controller_failed");
  EXPECT_NE(result.find("non-finite"), std::string::npos) << result;
  // the 50 good ticks before the fault are in the trace (+ header)
  std::ifstream trace(out / "trace.csv");
  int lines = 0;
  for (std::string l; std::getline(trace, l);) ++lines;
  EXPECT_EQ(lines, 51);
}

TEST(Cli, ThrowingPlannerIsAFault) {
  const std::string result =
      run_into_fault(temp_dir("throw"), "pipeline.planner.plugin=throwing_planner", "planning_failed");
  EXPECT_NE(result.find("out of cheese"), std::string::npos);
}

TEST(Cli, BadInputIsExitTwoWithFileLineKey) {
  {
    const Outcome o = run_vsnet("run " + scenario("bad_param.yaml"));
    EXPECT_EQ(o.code, 2);
    EXPECT_TRUE(std::regex_search(o.err, std::regex("^error: .*bad_param\\.yaml:9:14: "
                                                    "pipeline\\.controller\\.params\\.no_such_param: ")))
        << o.err;
    EXPECT_NE(o.err.find("lambda"), std::string::npos) << "should list the declared parameters: " << o.err;
  }
  {
    const Outcome o = run_vsnet("run " + kDefault + " --set pipeline.guidance.params.v_max=-1");
    EXPECT_EQ(o.code, 2);
    EXPECT_NE(o.err.find("pipeline.guidance.params.v_max"), std::string::npos) << o.err;
  }
  {
    const Outcome o = run_vsnet("run " + kDefault + " --set pipeline.planner.plugin=warp_drive");
    EXPECT_EQ(o.code, 2);
    EXPECT_NE(o.err.find("pipeline.planner.plugin"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("straight_line"), std::string::npos) << "should list available: " << o.err;
  }
  {
    const Outcome o = run_vsnet("run " + kDefault + " --set pipeline.planner.plugin=dls");
    EXPECT_EQ(o.code, 2);
    EXPECT_NE(o.err.find("controller"), std::string::npos) << "wrong kind: " << o.err;
  }
  EXPECT_EQ(run_vsnet("run /nonexistent/s.yaml").code, 2);
  EXPECT_EQ(run_vsnet("run " + kDefault + " --bogus").code, 2);
  EXPECT_EQ(run_vsnet("run").code, 2);
  EXPECT_EQ(run_vsnet("frobnicate").code, 2);
}

TEST(Cli, ValidateEveryAssetScenarioAndRejectEveryBadFixture) {
  std::string files;
  for (const auto& e : fs::recursive_directory_iterator(kSource + "/assets/scenarios"))
    if (e.path().extension() == ".yaml") files += " " + e.path().string();
  const Outcome good = run_vsnet("validate" + files);
  EXPECT_EQ(good.code, 0) << good.err;
  int bad_files = 0;
  for (const auto& e : fs::directory_iterator(kSource + "/tests/scenarios_bad")) {
    if (e.path().extension() != ".yaml") continue;
    // fixtures with a variant or --set line need those to fail; the rest fail as they are
    const std::string text = slurp(e.path());
    if (text.find("# variant:") != std::string::npos || text.find("# set:") != std::string::npos) continue;
    const Outcome o = run_vsnet("validate " + e.path().string());
    EXPECT_EQ(o.code, 2) << e.path();
    EXPECT_EQ(o.err.rfind("error: ", 0), 0u) << e.path() << ": " << o.err;
    ++bad_files;
  }
  EXPECT_GE(bad_files, 25);
}

TEST(Cli, SmokeRunEveryAssetScenario) {
  for (const auto& e : fs::recursive_directory_iterator(kSource + "/assets/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    const fs::path out = temp_dir("smoke_" + e.path().stem().string());
    const Outcome o = run_vsnet("run " + e.path().string() + " --no-trace --out " + out.string());
    EXPECT_TRUE(o.code == 0 || o.code == 1) << e.path() << ": " << o.err;
    EXPECT_TRUE(fs::exists(out / "result.json")) << e.path();
  }
}

TEST(Cli, PluginsListsTheBaselines) {
  const Outcome text = run_vsnet("plugins");
  EXPECT_EQ(text.code, 0);
  const Outcome json = run_vsnet("plugins --json");
  EXPECT_EQ(json.code, 0);
  for (const char* name : {"straight_line", "polyline", "pursuit", "dls"}) {
    EXPECT_NE(text.out.find(name), std::string::npos) << name;
    EXPECT_NE(json.out.find(std::string("\"name\": \"") + name + "\""), std::string::npos) << name;
  }
  EXPECT_NE(json.out.find("\"lambda\""), std::string::npos);
}

TEST(Cli, CheckFindsContactBetweenRowsOnlyWithSubsteps) {
  const fs::path dir = temp_dir("check");
  // two rows: joint 1 from -1 to +1 rad at the ready pose; the hand passes the
  // post at q1 = 0, between the rows
  {
    std::ofstream trace(dir / "sweep.csv");
    trace << "t,q1,q2,q3,q4,q5,q6,q7\n"
          << "0,-1,-0.785398,0,-2.356194,0,1.570796,0.785398\n"
          << "1,1,-0.785398,0,-2.356194,0,1.570796,0.785398\n";
  }
  const Outcome hit = run_vsnet("check " + scenario("post.yaml") + " --trace " + (dir / "sweep.csv").string());
  EXPECT_EQ(hit.code, 1) << hit.out << hit.err;
  EXPECT_TRUE(std::regex_search(hit.out, std::regex("contact t=0\\.[0-9]+ s panda_hand / post"))) << hit.out;
  const Outcome miss = run_vsnet("check " + scenario("post.yaml") + " --substeps 1 --trace " +
                             (dir / "sweep.csv").string());
  EXPECT_EQ(miss.code, 0) << miss.out;
  // a recorded, collision-free run re-checks clean
  const fs::path out = temp_dir("check_run");
  ASSERT_EQ(run_vsnet("run " + kDefault + " --out " + out.string()).code, 0);
  const Outcome clean = run_vsnet("check " + kDefault + " --trace " + (out / "trace.csv").string());
  EXPECT_EQ(clean.code, 0) << clean.out;
  EXPECT_NE(clean.out.find("collision-free"), std::string::npos);
  // a malformed trace is bad input
  {
    std::ofstream bad(dir / "bad.csv");
    bad << "t,q1,q2,q3,q4,q5,q6,q7\n0,1,2,x,4,5,6,7\n";
  }
  const Outcome malformed = run_vsnet("check " + kDefault + " --trace " + (dir / "bad.csv").string());
  EXPECT_EQ(malformed.code, 2) << malformed.err;
  EXPECT_NE(malformed.err.find("bad.csv:2: column q3"), std::string::npos) << malformed.err;
}

TEST(Cli, VersionAndHelp) {
  const Outcome v = run_vsnet("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind("vsnet 0.1.0", 0), 0u);
  for (const char* cmd : {"run", "validate", "plugins", "check", "compare", "merge", "map"}) {
    const Outcome h = run_vsnet(std::string(cmd) + " --help");
    EXPECT_EQ(h.code, 0) << cmd;
    EXPECT_NE(h.out.find(std::string("usage: vsnet ") + cmd), std::string::npos) << cmd;
  }
}

TEST(Cli, PluginWhoseConstructorThrowsIsAFault) {
  const Outcome o = run_vsnet("run " + kDefault + " --no-trace --out " + temp_dir("ctor").string() +
                          " --plugin-path " + kBinary + "/test_plugins/refused" +
                          " --set pipeline.controller.plugin=throwing");
  EXPECT_EQ(o.code, 3) << o.err;
  EXPECT_NE(o.err.find("flux capacitor"), std::string::npos) << o.err;
}

TEST(Cli, MapWritesTheOccupancyAsOctomap) {
  const fs::path dir = temp_dir("map");
  const Outcome o = run_vsnet("map " + kDefault + " --out " + (dir / "map.bt").string());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_GT(fs::file_size(dir / "map.bt"), 0u);
  EXPECT_EQ(run_vsnet("map " + kDefault).code, 2);
}

TEST(Cli, ResultReportsTheDistanceTransformTime) {
  const fs::path out = temp_dir("edt_ms");
  ASSERT_EQ(run_vsnet("run " + kDefault + " --no-trace --out " + out.string()).code, 0);
  const auto result = vsnet::read_flat_json((out / "result.json").string());
  const double wall = number(result, "timing.edt_ms"), cpu = number(result, "timing.edt_cpu_ms");
  EXPECT_GT(wall, 0.0);
  // one thread builds the map: its CPU time is positive and at most the wall
  // time (10 us of slack for the two clocks' reads, a system call each; a
  // unit slip or the whole process's CPU time would be far off)
  EXPECT_GT(cpu, 0.0);
  EXPECT_LE(cpu, wall + 1e-2);
}

TEST(Cli, AGrazeUnderBulletsEdgeRoundingIsAContact) {
  // The wrist passes box3's edge by less than Bullet's 1 mm edge rounding:
  // Bullet alone saw no contact (the run "reached" with min clearance
  // -0.65 mm); the exact clearance makes it one, at its first micrometre.
  const std::string result = run_into_collision("graze", "graze.yaml", " --no-trace", "panda_link7", "box3");
  EXPECT_LT(number(vsnet::parse_flat_json(result), "min_clearance_m"), 0.0);
}
