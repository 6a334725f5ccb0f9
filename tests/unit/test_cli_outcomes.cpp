// A run explains its end, and the other commands agree with it (issue 18,
// items 2, 3 and 6), through the real `vsnet` executable:
// - the trace holds the state the run ended in, and `vsnet check` on it
//   says what result.json says (a collision, a limit violation, a timeout);
// - result.json's "why", the summary line and results.csv say what held a
//   run that failed (errors against the tolerance, the damper pair, the
//   joint at its limit);
// - `vsnet validate` refuses a scenario that cannot work (a start in
//   contact, a goal out of reach or in an obstacle) naming the pair, and
//   what it names is what a run meets.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "cli_harness.h"
#include "vsnet/runner/batch.h"
#include "vsnet/runner/json_reader.h"
#include "vsnet/runner/trace_writer.h"

using namespace cli_harness;

namespace {

const std::string kWall = kSource + "/tests/scenarios_cli/wall.yaml";
const std::string kBlocked = kSource + "/assets/scenarios/whole_arm_blocked.yaml";
const std::string kJ1Negative = kSource + "/assets/scenarios/thesis/5_4_1_j1_negative.yaml";
const std::string kFeasibility = kSource + "/tests/scenarios_bad/feasibility";

struct CaseRun {
  Outcome outcome;
  vsnet::FlatJson result;
  fs::path dir;
};

CaseRun run_case(const std::string& file, const std::string& variant, const std::string& name,
             const std::string& extra = "") {
  CaseRun r;
  r.dir = temp_dir("outcomes_" + name);
  r.outcome = run_vsnet("run " + file + " --variant " + variant + " --out " + r.dir.string() + extra);
  r.result = vsnet::read_flat_json((r.dir / "result.json").string());
  return r;
}

// "link / obstacle" of every contact result.json lists.
std::set<std::string> result_pairs(const vsnet::FlatJson& j) {
  std::set<std::string> pairs;
  for (int i = 0; j.count("contacts[" + std::to_string(i) + "].link"); ++i)
    pairs.insert(text(j, "contacts[" + std::to_string(i) + "].link") + " / " +
                 text(j, "contacts[" + std::to_string(i) + "].obstacle"));
  return pairs;
}

// The same pairs from `vsnet check`'s "contact t=... s LINK / OBSTACLE depth ..." lines.
std::set<std::string> check_pairs(const std::string& out) {
  std::set<std::string> pairs;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("contact t=", 0) != 0) continue;
    const std::size_t from = line.find(" s ") + 3, to = line.find(" depth ");
    pairs.insert(line.substr(from, to - from));
  }
  return pairs;
}

double last_trace_t(const fs::path& dir) {
  const vsnet::TraceTable table = vsnet::read_trace((dir / "trace.csv").string());
  return table.rows.back()[static_cast<std::size_t>(table.column("t"))];
}

// `vsnet check` on the run's own trace: the same verdict and the same pairs.
void expect_check_agrees(const std::string& file, const std::string& variant, const CaseRun& run) {
  const Outcome check =
      run_vsnet("check " + file + " --variant " + variant + " --trace " + (run.dir / "trace.csv").string());
  const bool collision_free = text(run.result, "collision_free") == "true";
  EXPECT_EQ(check.code, collision_free ? 0 : 1) << variant << ": " << check.out << check.err;
  EXPECT_EQ(check_pairs(check.out), result_pairs(run.result)) << variant << ": " << check.out;
}

}  // namespace

TEST(RunEnd, CollisionTraceEndsAtTheContactAndCheckFindsIt) {
  const CaseRun run = run_case(kWall, "base", "collision");
  ASSERT_EQ(run.outcome.code, 1) << run.outcome.err;
  ASSERT_EQ(text(run.result, "status"), "collision");
  // the last row is the state the contact monitor judged (t = sim_s), not the tick before
  EXPECT_DOUBLE_EQ(last_trace_t(run.dir), number(run.result, "timing.sim_s"));
  EXPECT_DOUBLE_EQ(last_trace_t(run.dir), number(run.result, "contacts[0].t"));
  expect_check_agrees(kWall, "base", run);
  EXPECT_EQ(text(run.result, "why.contact.link"), "panda_hand");
  EXPECT_EQ(text(run.result, "why.contact.obstacle"), "wall");
}

// check judges the scenario the run had: a variant or --set that moves an
// obstacle changes the verdict (check once took the file's base only).
TEST(RunEnd, CheckTakesTheRunsVariantAndSets) {
  const CaseRun run = run_case(kWall, "base", "check_set");
  ASSERT_EQ(text(run.result, "status"), "collision");
  const std::string trace = " --trace " + (run.dir / "trace.csv").string();
  EXPECT_EQ(run_vsnet("check " + kWall + trace).code, 1);
  const Outcome moved = run_vsnet("check " + kWall + trace + " --set 'world.obstacles.wall.pose.xyz=[2, 2, 2]'");
  EXPECT_EQ(moved.code, 0) << moved.out << moved.err;
  const Outcome bad = run_vsnet("check " + kWall + trace + " --variant no_such_variant");
  EXPECT_EQ(bad.code, 2) << bad.err;
}

TEST(RunEnd, LimitViolationTraceEndsAtTheAbortAndCheckAgrees) {
  const CaseRun run = run_case(kJ1Negative, "no_joint_term", "limit");
  ASSERT_EQ(run.outcome.code, 1) << run.outcome.err;
  ASSERT_EQ(text(run.result, "status"), "limit_violation");
  EXPECT_DOUBLE_EQ(last_trace_t(run.dir), number(run.result, "timing.sim_s"));
  expect_check_agrees(kJ1Negative, "no_joint_term", run);
  // why: joint 1 driven onto its lower position limit, said in the structured
  // field and the line. The controller keeps the command inside the limit
  // (the position limit wins over acceleration), so the reflex trips on the
  // stop's acceleration at that joint, not on its position.
  EXPECT_EQ(text(run.result, "why.limit_violation.joint"), "1");
  EXPECT_EQ(text(run.result, "why.limit_violation.kind"), "acceleration");
  EXPECT_GT(std::abs(number(run.result, "why.limit_violation.value")), number(run.result, "why.limit_violation.limit"));
  EXPECT_EQ(text(run.result, "why.joint_limit.joint"), "1");
  EXPECT_EQ(text(run.result, "why.joint_limit.side"), "lower");
  EXPECT_EQ(text(run.result, "why.joint_limit.at_limit"), "true");
  EXPECT_NE(run.outcome.out.find("joint 1 "), std::string::npos) << run.outcome.out;
  EXPECT_NE(run.outcome.out.find("past its lower limit"), std::string::npos) << run.outcome.out;
}

TEST(RunEnd, TimeoutHeldByADamperSaysWhichPairAndWhichError) {
  const CaseRun run = run_case(kBlocked, "base", "timeout");
  ASSERT_EQ(run.outcome.code, 1) << run.outcome.err;
  ASSERT_EQ(text(run.result, "status"), "timeout");
  expect_check_agrees(kBlocked, "base", run);
  // a timeout adds no row: its last state is the outcome of the last tick, judged free
  EXPECT_NEAR(last_trace_t(run.dir), number(run.result, "timing.sim_s") - 0.001, 1e-9);
  EXPECT_EQ(text(run.result, "why.position.within"), "false");
  EXPECT_DOUBLE_EQ(number(run.result, "why.position.error_m"), number(run.result, "final_position_error_m"));
  EXPECT_DOUBLE_EQ(number(run.result, "why.orientation.error_rad"), number(run.result, "final_orientation_error_rad"));
  EXPECT_EQ(text(run.result, "why.stalled"), "true");
  // the arm stops at the damper's stopping distance d_s = 0.05 m from the pole
  EXPECT_EQ(text(run.result, "why.damper.link"), "panda_link4");
  EXPECT_EQ(text(run.result, "why.damper.obstacle"), "pole");
  EXPECT_NEAR(number(run.result, "why.damper.distance_m"), 0.05, 0.002);
  const std::string& line = run.outcome.out;
  EXPECT_NE(line.find("ori err "), std::string::npos) << line;
  EXPECT_NE(line.find("position error "), std::string::npos) << line;
  EXPECT_NE(line.find("stalled"), std::string::npos) << line;
  EXPECT_NE(line.find("nearest damper pair panda_link4 / pole at "), std::string::npos) << line;
  EXPECT_NE(line.find(text(run.result, "why.summary")), std::string::npos) << line;
}

// A scene without obstacles writes min_clearance_m = inf on every row: its
// trace must still be one `vsnet check` reads (it once refused it, exit 2).
TEST(RunEnd, CheckReadsTheTraceOfASceneWithoutObstacles) {
  const std::string file = kSource + "/tests/scenarios_good/minimal.yaml";
  const CaseRun run = run_case(file, "base", "no_obstacles");
  ASSERT_EQ(run.outcome.code, 0) << run.outcome.err;
  expect_check_agrees(file, "base", run);
  // +inf is let through there only: in a joint, or -inf, it is still bad input
  const fs::path dir = temp_dir("outcomes_inf");
  const std::string header = "t,q1,q2,q3,q4,q5,q6,q7,min_clearance_m\n";
  for (const std::string& row : {std::string("0,inf,-0.785,0,-2.356,0,1.571,0.785,inf\n"),
                                 std::string("0,0,-0.785,0,-2.356,0,1.571,0.785,-inf\n")}) {
    std::ofstream(dir / "t.csv") << header << row;
    const Outcome o = run_vsnet("check " + file + " --trace " + (dir / "t.csv").string());
    EXPECT_EQ(o.code, 2) << row;
    EXPECT_NE(o.err.find("expected a finite number"), std::string::npos) << o.err;
  }
}

TEST(RunEnd, SuccessHasNoWhyAndItsLineBothErrors) {
  const CaseRun run = run_case(kSource + "/assets/scenarios/default.yaml", "base", "success");
  ASSERT_EQ(run.outcome.code, 0) << run.outcome.err;
  EXPECT_EQ(run.result.count("why.summary"), 0u);
  EXPECT_NE(run.outcome.out.find("pos err "), std::string::npos);
  EXPECT_NE(run.outcome.out.find("ori err "), std::string::npos);
  EXPECT_EQ(run.outcome.out.find(" — "), std::string::npos) << run.outcome.out;
}

TEST(RunEnd, CompareTableAndResultsCsvShowBothErrorsAndWhy) {
  const fs::path out = temp_dir("outcomes_compare");
  const Outcome o = run_vsnet("compare " + kWall + " --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.err;
  const std::vector<vsnet::CaseRow> rows = vsnet::read_results_csv((out / "results.csv").string());
  ASSERT_EQ(rows.size(), 1u);
  const vsnet::FlatJson result = vsnet::read_flat_json(rows[0].result_path);
  EXPECT_EQ(rows[0].final_position_error_m, text(result, "final_position_error_m"));
  EXPECT_EQ(rows[0].final_orientation_error_rad, text(result, "final_orientation_error_rad"));
  EXPECT_EQ(rows[0].why, text(result, "why.summary"));
  EXPECT_FALSE(rows[0].why.empty());
  for (const char* column : {"pos_err_mm", "ori_err_rad", "why"})
    EXPECT_NE(o.out.find(column), std::string::npos) << o.out;
  // the table says the event (the contact) and what held the robot
  EXPECT_NE(o.out.find(rows[0].message + "; " + rows[0].why), std::string::npos) << o.out;
}

// ---- validate: can the scenario work?

TEST(Validate, RefusesEveryInfeasibleFixtureWithItsMessage) {
  int files = 0;
  for (const auto& e : fs::directory_iterator(kFeasibility)) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    ASSERT_EQ(first.rfind("# expect: ", 0), 0u) << e.path();
    std::string expect = first.substr(10);
    expect.replace(expect.find("{file}"), 6, e.path().string());
    const Outcome o = run_vsnet("validate " + e.path().string());
    EXPECT_EQ(o.code, 2) << e.path().filename();
    EXPECT_EQ(o.err, "error: " + expect + "\n") << e.path().filename();
    ++files;
  }
  EXPECT_GE(files, 5);
}

TEST(Validate, TheStartPairsItNamesAreThoseARunMeets) {
  const std::string file = kFeasibility + "/start_collides.yaml";
  // a pipeline that plans through anything (straight line, no checks), so the run steps
  const std::string no_checks =
      " --set pipeline.planner.plugin=straight_line --set pipeline.trajectory.plugin=polyline"
      " --set pipeline.guidance.plugin=pursuit --set pipeline.controller.plugin=dls";
  const CaseRun run = run_case(file, "base", "start_collides", no_checks);
  ASSERT_EQ(text(run.result, "status"), "collision") << run.outcome.out << run.outcome.err;
  EXPECT_DOUBLE_EQ(number(run.result, "contacts[0].t"), 0.001);
  const Outcome v = run_vsnet("validate " + file);
  ASSERT_EQ(v.code, 2);
  for (const std::string& pair : result_pairs(run.result))
    EXPECT_NE(v.err.find(pair + " penetrating"), std::string::npos) << pair << " not in: " << v.err;
}

TEST(Validate, AGoalInsideAMovingObstacleAtTimeZeroIsNotRefused) {
  const fs::path dir = temp_dir("outcomes_moving_goal");
  const std::string head =
      "name: moving-goal\n"
      "robot: {initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]}\n"
      "world:\n"
      "  obstacles:\n"
      "    - {name: ball, sphere: 0.1, pose: {xyz: [0.5, -0.3, 0.35]}";
  const std::string tail = "task: {goal: {xyz: [0.5, -0.3, 0.35], rpy: [3.14159265, 0, 0]}, timeout: 5}\n";
  // the ball leaves the goal within a second: the arm meets it nowhere
  std::ofstream(dir / "moving.yaml") << head << ", motion: {keyframes: [{t: 1.0, xyz: [0.5, 0.6, 1.2]}]}}\n" << tail;
  std::ofstream(dir / "static.yaml") << head << "}\n" << tail;
  const Outcome moving = run_vsnet("validate " + (dir / "moving.yaml").string());
  EXPECT_EQ(moving.code, 0) << moving.err;
  const Outcome still = run_vsnet("validate " + (dir / "static.yaml").string());
  EXPECT_EQ(still.code, 2);
  EXPECT_NE(still.err.find("task.goal: expected a goal the arm can reach without contact"), std::string::npos)
      << still.err;
  EXPECT_NE(still.err.find(" / ball penetrating"), std::string::npos) << still.err;
}

// A run that ended in planning never ran its controller: no damper held
// anything, so why.damper is null and the clause names no pair (the
// approach point of the thesis planner lies in the cage's roof band).
TEST(RunEnd, APlanThatFailsNamesNoDamperPair) {
  const CaseRun run = run_case(kSource + "/assets/scenarios/whole_arm/cage.yaml", "thesis", "plan_failed");
  ASSERT_EQ(text(run.result, "status"), "planning_failed") << run.outcome.err;
  ASSERT_TRUE(run.result.count("why.damper"));
  EXPECT_EQ(run.result.at("why.damper").type, vsnet::JsonScalar::Type::Null);
  EXPECT_EQ(text(run.result, "why.summary").find("damper"), std::string::npos) << text(run.result, "why.summary");
}
