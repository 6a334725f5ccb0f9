// `vsnet compare` and `vsnet merge`: one process per case, crashes and hangs
// lose only their case, --resume, and shards merged equal the unsharded sweep.
#include <gtest/gtest.h>

#include "cli_harness.h"
#include "vsnet/runner/batch.h"

using namespace cli_harness;

namespace {

const std::string kBatch = kSource + "/tests/scenarios_cli/batch.yaml";
const std::string kFaulty = " --plugin-path " + kBinary + "/test_plugins/faulty";

// results.csv rows without what differs between two runs of the same case
std::vector<std::string> comparable(const fs::path& results) {
  std::vector<std::string> lines;
  for (auto row : vsnet::read_results_csv(results.string())) {
    row.wall_s = row.controller_us_median = row.controller_us_p99 = row.result_path = "";
    lines.push_back(vsnet::results_csv_line(row));
  }
  return lines;
}

}  // namespace

TEST(Compare, EveryCaseInItsOwnProcessCrashAndHangLoseOnlyTheirCase) {
  const fs::path out = temp_dir("compare_all");
  const Outcome o = run_vsnet("compare " + kBatch + kFaulty + " --jobs 2 --timeout 5 --out " + out.string());
  EXPECT_EQ(o.code, 1) << "a case errored: " << o.out << o.err;
  const auto rows = vsnet::read_results_csv((out / "results.csv").string());
  ASSERT_EQ(rows.size(), 5u);
  std::map<std::string, vsnet::CaseRow> by_variant;
  for (const auto& r : rows) by_variant[r.variant] = r;
  EXPECT_EQ(by_variant["base"].status, "reached");
  EXPECT_EQ(by_variant["fast"].status, "reached");
  EXPECT_EQ(by_variant["slow"].status, "reached");
  EXPECT_LT(std::stod(by_variant["fast"].time_to_goal_s), std::stod(by_variant["slow"].time_to_goal_s));
  EXPECT_EQ(by_variant["crash"].status, "error");
  EXPECT_NE(by_variant["crash"].message.find("signal 11"), std::string::npos) << by_variant["crash"].message;
  EXPECT_EQ(by_variant["hang"].status, "error");
  EXPECT_NE(by_variant["hang"].message.find("timed out"), std::string::npos) << by_variant["hang"].message;
  EXPECT_TRUE(fs::exists(out / "batch" / "fast" / "result.json"));
  EXPECT_TRUE(fs::exists(out / "batch" / "fast" / "trace.csv"));
  // the table on stdout
  EXPECT_NE(o.out.find("scenario"), std::string::npos);
  EXPECT_NE(o.out.find("fast"), std::string::npos);
}

TEST(Compare, ShardsMergedEqualTheUnshardedSweep) {
  const std::string files = " " + kBatch + " " + kSource + "/assets/scenarios/default.yaml";
  const std::string variants = " --variants base,fast,slow";
  const fs::path whole = temp_dir("sweep_whole"), a = temp_dir("sweep_a"), b = temp_dir("sweep_b"),
                 merged = temp_dir("sweep_merged");
  ASSERT_EQ(run_vsnet("compare" + files + variants + " --out " + whole.string()).code, 0);
  ASSERT_EQ(run_vsnet("compare" + files + variants + " --shard 1/2 --out " + a.string()).code, 0);
  ASSERT_EQ(run_vsnet("compare" + files + variants + " --shard 2/2 --out " + b.string()).code, 0);
  EXPECT_EQ(vsnet::read_results_csv((a / "results.csv").string()).size() +
                vsnet::read_results_csv((b / "results.csv").string()).size(),
            4u);
  const Outcome m = run_vsnet("merge " + a.string() + " " + b.string() + " --out " + merged.string());
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(comparable(merged / "results.csv"), comparable(whole / "results.csv"));
  // merging a shard twice is an error, not a silent duplicate
  EXPECT_EQ(run_vsnet("merge " + a.string() + " " + a.string() + " --out " + merged.string()).code, 2);
}

TEST(Compare, ResumeSkipsFinishedCases) {
  const fs::path out = temp_dir("resume");
  const std::string cmd = "compare " + kBatch + " --variants base,fast --out " + out.string();
  ASSERT_EQ(run_vsnet(cmd).code, 0);
  const auto fast_log = out / "batch" / "fast" / "log.txt";
  fs::remove(out / "batch" / "base" / "result.json");
  fs::remove(fast_log);
  ASSERT_EQ(run_vsnet(cmd + " --resume").code, 0);
  EXPECT_TRUE(fs::exists(out / "batch" / "base" / "result.json")) << "base was re-run";
  EXPECT_FALSE(fs::exists(fast_log)) << "fast was skipped";
  EXPECT_EQ(vsnet::read_results_csv((out / "results.csv").string()).size(), 2u);
}

TEST(Compare, ResumeIntoAFolderHoldingOtherCasesKeepsTheirRows) {
  const fs::path out = temp_dir("resume_others");
  const std::string to = " --out " + out.string();
  ASSERT_EQ(run_vsnet("compare " + kBatch + " --variants base,fast" + to).code, 0);
  const std::vector<std::string> batch_rows = comparable(out / "results.csv");
  ASSERT_EQ(batch_rows.size(), 2u);
  // another file, then another variant of the first, into the same folder
  ASSERT_EQ(run_vsnet("compare " + kSource + "/assets/scenarios/default.yaml --resume" + to).code, 0);
  ASSERT_EQ(run_vsnet("compare " + kBatch + " --variants slow --resume" + to).code, 0);
  const auto rows = vsnet::read_results_csv((out / "results.csv").string());
  std::vector<std::string> cases;
  for (const auto& r : rows) cases.push_back(r.scenario + "/" + r.variant);
  EXPECT_EQ(cases, (std::vector<std::string>{"batch/base", "batch/fast", "batch/slow", "default/base"}));
  // the rows not rerun are the very rows written before
  const std::vector<std::string> now = comparable(out / "results.csv");
  EXPECT_EQ(now[0], batch_rows[0]);
  EXPECT_EQ(now[1], batch_rows[1]);
  // a malformed results.csv is reported, not overwritten
  { std::ofstream(out / "results.csv") << "not,a,results,file\n"; }
  const Outcome bad = run_vsnet("compare " + kBatch + " --variants base --resume" + to);
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("results.csv:1: not a vsnet results.csv header"), std::string::npos) << bad.err;
}

TEST(Compare, BadInput) {
  EXPECT_EQ(run_vsnet("compare").code, 2);
  EXPECT_EQ(run_vsnet("compare " + kBatch + " --variants nosuch").code, 2);
  EXPECT_EQ(run_vsnet("compare " + kBatch + " --shard 3/2").code, 2);
  EXPECT_EQ(run_vsnet("compare " + kBatch + " --jobs 0").code, 2);
  EXPECT_EQ(run_vsnet("compare /nonexistent.yaml").code, 2);
  EXPECT_EQ(run_vsnet("merge /nonexistent_dir").code, 2);
}
