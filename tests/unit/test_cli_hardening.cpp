// Inputs that once gave a wrong verdict, a crash or a hang (issue 17), through
// the real `vsnet` executable: every fixture under tests/scenarios_bad/setup/
// is refused by `validate` AND by `run` with exit 2 and exactly the message
// its `# expect:` line names (the file loads; what it points to is bad).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_harness.h"
#include "vsnet/runner/batch.h"

using namespace cli_harness;

namespace {

const std::string kSetupBad = kSource + "/tests/scenarios_bad/setup";

// The `# expect:` line with {file} and {dir} filled in.
std::string expected_message(const fs::path& file) {
  std::ifstream in(file);
  std::string line, expect;
  while (std::getline(in, line) && line.rfind("# ", 0) == 0)
    if (line.rfind("# expect: ", 0) == 0) expect = line.substr(10);
  for (const auto& [key, value] :
       {std::pair<std::string, std::string>{"{file}", file.string()},
        {"{dir}", file.parent_path().string()}})
    for (std::size_t at; (at = expect.find(key)) != std::string::npos;) expect.replace(at, key.size(), value);
  return expect;
}

std::vector<fs::path> setup_fixtures() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kSetupBad))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(CliHardening, ValidateRefusesEverySetupFixtureWithItsMessage) {
  const std::vector<fs::path> files = setup_fixtures();
  EXPECT_GE(files.size(), 18u);
  for (const fs::path& file : files) {
    const std::string expect = expected_message(file);
    ASSERT_FALSE(expect.empty()) << file << " has no `# expect:` line";
    // `timeout` turns a hang (a joint cycle walked forever) into a failure
    const Outcome o = run_vsnet_timed("validate " + file.string(), 60);
    EXPECT_EQ(o.code, 2) << file.filename();
    EXPECT_EQ(o.err, "error: " + expect + "\n") << file.filename();
  }
}

TEST(CliHardening, RunRefusesEverySetupFixtureBeforeSimulating) {
  const fs::path out = temp_dir("hardening_run");
  for (const fs::path& file : setup_fixtures()) {
    const Outcome o =
        run_vsnet_timed("run " + file.string() + " --no-trace --out " + (out / file.stem()).string(), 120);
    EXPECT_EQ(o.code, 2) << file.filename() << ": " << o.out << o.err;
    EXPECT_EQ(o.err, "error: " + expected_message(file) + "\n") << file.filename();
  }
}

TEST(CliHardening, CorruptResultsCsvInMergeIsExitTwoWithFileAndLine) {
  const fs::path dir = temp_dir("hardening_merge");
  std::string header;
  for (const std::string& h : vsnet::results_csv_header()) header += (header.empty() ? "" : ",") + h;
  auto merge_error = [&](const std::string& row) {
    std::ofstream(dir / "results.csv") << header << "\n" << row << "\n";
    const Outcome o = run_vsnet("merge " + dir.string() + " --out " + (dir / "merged").string());
    EXPECT_EQ(o.code, 2) << row << ": " << o.err;
    return o.err;
  };
  const std::string file = (dir / "results.csv").string();
  // 21 fields; the 6th (time_to_goal_s) was read with std::stod when printing: exit 3
  EXPECT_EQ(merge_error("s,base,reached,true,0,abc,,,,,,0,0,,,,msg,,,,"),
            "error: " + file + ":2: time_to_goal_s: expected a number or nothing, got \"abc\"\n");
  EXPECT_EQ(merge_error("s,base,reached,true,zero,1.5,,,,,,0,0,,,,msg,,,,"),
            "error: " + file + ":2: exit_code: expected an integer\n");
  EXPECT_EQ(merge_error("s,base,reached"), "error: " + file + ":2: expected 21 fields, got 3\n");
  EXPECT_EQ(merge_error("s,base,reached,true,0,1.5,,,,,,x,0,,,,msg,,,,"),
            "error: " + file + ":2: contacts: expected an integer, got \"x\"\n");
  // a good row merges, and an error row (no contacts, no violations) too
  std::ofstream(dir / "results.csv") << header << "\ns,base,reached,true,0,1.5,,,,,,0,0,,,,msg,,,,\n"
                                    << "s,v,error,false,3,,,,,,,,,,,,crashed,,,,\n";
  EXPECT_EQ(run_vsnet("merge " + dir.string() + " --out " + (dir / "merged").string()).code, 0);
}

TEST(CliHardening, AGoodOctomapLoadsSilently) {
  // OctoMap printed "Reading binary octree type OcTree" on stderr for every file
  const fs::path dir = temp_dir("hardening_bt");
  std::ofstream(dir / "s.yaml") << "name: bt\nrobot: {initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]}\n"
                                   "world: {obstacles: [{name: scan, octomap: "
                                << kSource << "/tests/scenarios_good/maps/shelf.bt}]}\n"
                                   "task: {goal: {xyz: [0.5, 0, 0.4], rpy: [3.14159, 0, 0]}}\n";
  const Outcome o = run_vsnet("validate " + (dir / "s.yaml").string());
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.err, "");
}

TEST(CliHardening, CheckRefusesPartlyNumericCellsAndAHeaderOnlyTrace) {
  const fs::path dir = temp_dir("hardening_check");
  const std::string scenario = kSource + "/assets/scenarios/default.yaml";
  auto check = [&](const std::string& text) {
    std::ofstream(dir / "t.csv") << text;
    return run_vsnet("check " + scenario + " --trace " + (dir / "t.csv").string());
  };
  const std::string header = "t,q1,q2,q3,q4,q5,q6,q7\n";
  const std::string file = (dir / "t.csv").string();
  // a header alone was "collision-free", exit 0
  Outcome o = check(header);
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err, "error: " + file + ": expected at least one row of joint positions, got none\n");
  // "0.5abc" was read as 0.5 and "0x10" as 0
  o = check(header + "0,0.5abc,-0.785,0,-2.356,0,1.571,0.785\n");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err, "error: " + file + ":2: column q1: expected a finite number, got \"0.5abc\"\n");
  o = check(header + "0,0x10,-0.785,0,-2.356,0,1.571,0.785\n");
  EXPECT_EQ(o.code, 2) << o.err;
  // spaces around numbers stay fine
  EXPECT_EQ(check(header + "0, 0 ,-0.785,0,-2.356,0,1.571,0.785\n").code, 0);
}

TEST(CliHardening, AStartExactlyOnJointLimitsDoesNotTripTheReflex) {
  // joints 2, 4 and 6 exactly on a limit (upper, upper, upper); qp_soft
  // commands joint 6 inward, Bullet's soft limit still lets it drift 6e-6 rad
  // past in the first millisecond: that was "limit violation at t=0.001 s"
  const fs::path out = temp_dir("hardening_on_limit");
  const Outcome o = run_vsnet("run " + kSource + "/assets/scenarios/default.yaml --no-trace --out " +
                              out.string() +
                              " --set 'robot.initial_q=[0, 1.7628, 0, -0.0698, 0, 3.7525, 0.785]'"
                              " --set 'task.goal.xyz=[0.6, 0, 0.5]'");
  EXPECT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_NE(o.out.find("reached (success)"), std::string::npos) << o.out;
}

}  // namespace
