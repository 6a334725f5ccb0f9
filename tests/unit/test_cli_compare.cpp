// `vsnet compare` and `vsnet merge`: one process per case, crashes and hangs
// lose only their case, --resume, and shards merged equal the unsharded sweep.
#include <fcntl.h>
#include <signal.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <thread>

#include "cli_harness.h"
#include "vsnet/runner/batch.h"
#include "vsnet/runner/trace_writer.h"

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

// ---- nothing lost, nothing misreported (issue 17)

namespace {

// batch.yaml with a variant whose planner throws: `vsnet run` exits 3 (a fault)
fs::path batch_with_fault(const fs::path& dir) {
  const fs::path file = dir / "faulting.yaml";
  std::ofstream(file) << slurp(kBatch) << "  fault: {pipeline: {planner: {plugin: throwing_planner}}}\n";
  return file;
}

std::map<std::string, vsnet::CaseRow> rows_by_variant(const fs::path& results) {
  std::map<std::string, vsnet::CaseRow> by_variant;
  for (const auto& r : vsnet::read_results_csv(results.string())) by_variant[r.variant] = r;
  return by_variant;
}

// Mounts a tmpfs of `kib` KiB at `dir` (a full disk made small); false where
// mounting is not allowed (not root, no CAP_SYS_ADMIN).
bool mount_small_disk(const fs::path& dir, int kib) {
  const std::string cmd = "mount -t tmpfs -o size=" + std::to_string(kib) + "k tmpfs '" + dir.string() +
                          "' 2>/dev/null";
  return std::system(cmd.c_str()) == 0;
}
void unmount(const fs::path& dir) { std::system(("umount '" + dir.string() + "'").c_str()); }

}  // namespace

TEST(CompareIntegrity, ResumeKeepsTheExitCodeOfAFault) {
  const fs::path out = temp_dir("resume_fault");
  const std::string cmd = "compare " + batch_with_fault(out).string() + " --variants base,fault" + kFaulty +
                          " --out " + (out / "cmp").string();
  ASSERT_EQ(run_vsnet(cmd).code, 0);
  ASSERT_EQ(rows_by_variant(out / "cmp" / "results.csv")["fault"].exit_code, 3);
  // the row is lost (the parent died before writing it): result.json tells
  fs::remove(out / "cmp" / "results.csv");
  ASSERT_EQ(run_vsnet(cmd + " --resume").code, 0);
  const auto rows = rows_by_variant(out / "cmp" / "results.csv");
  EXPECT_EQ(rows.at("fault").exit_code, 3) << rows.at("fault").message;
  EXPECT_EQ(rows.at("base").exit_code, 0);
}

TEST(CompareIntegrity, ResumeRerunsATruncatedEmptyOrCorruptResult) {
  const fs::path out = temp_dir("resume_truncated");
  const std::string cmd = "compare " + kBatch + " --variants base,fast,slow --out " + out.string();
  ASSERT_EQ(run_vsnet(cmd).code, 0);
  const fs::path base = out / "batch" / "base" / "result.json", fast = out / "batch" / "fast" / "result.json",
                 slow = out / "batch" / "slow" / "result.json";
  const std::string whole = slurp(base);
  { std::ofstream(base) << whole.substr(0, whole.size() / 2); }  // what a full disk leaves
  { std::ofstream(fast); }                                        // empty
  std::string corrupt = slurp(slow);
  const auto at = corrupt.find("\"position\": ", corrupt.find("\"limit_violations\""));
  ASSERT_NE(at, std::string::npos) << corrupt;
  corrupt.insert(at + 12, "\"many\", \"x\": ");  // limit_violations.position: not a number
  { std::ofstream(slow) << corrupt; }
  const Outcome o = run_vsnet(cmd + " --resume");
  ASSERT_EQ(o.code, 0) << o.err;
  for (const auto& [variant, row] : rows_by_variant(out / "results.csv"))
    EXPECT_EQ(row.status, "reached") << variant << ": " << row.message;
  // re-run: whole again (its timings differ, so not the same bytes)
  EXPECT_GT(slurp(base).size(), whole.size() / 2 + 1) << "base was not re-run";
  EXPECT_NO_THROW(vsnet::read_flat_json(base.string()));
}

TEST(CompareIntegrity, ResumeWaitsForTheRunsOfAKilledBatch) {
  const fs::path out = temp_dir("resume_killed");
  const std::string args = "compare " + kBatch + " --variants slow --out " + out.string();
  const pid_t parent = ::fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl(kVsnet.c_str(), "vsnet", "compare", kBatch.c_str(), "--variants", "slow", "--out",
            out.string().c_str(), (char*)nullptr);
    ::_exit(127);
  }
  const fs::path trace = out / "batch" / "slow" / "trace.csv";
  for (int i = 0; i < 600 && !(fs::exists(trace) && fs::file_size(trace) > 0); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(trace)) << "the case never started";
  // kill the batch, not its `vsnet run` child (which goes on writing)
  ::kill(parent, SIGKILL);
  ::waitpid(parent, nullptr, 0);
  const Outcome o = run_vsnet(args + " --resume");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.err.find("waiting for a run still writing to"), std::string::npos) << o.err;
  EXPECT_EQ(rows_by_variant(out / "results.csv").at("slow").status, "reached");
  EXPECT_NO_THROW(vsnet::read_trace(trace.string()));
}

TEST(CompareIntegrity, AnUnwritableOutIsBadInput) {
  const fs::path dir = temp_dir("unwritable_out");
  { std::ofstream(dir / "a_file") << "x"; }
  const std::string through_file = (dir / "a_file" / "out").string();
  const Outcome run = run_vsnet("run " + kSource + "/assets/scenarios/default.yaml --out " + through_file);
  EXPECT_EQ(run.code, 2) << run.err;
  EXPECT_NE(run.err.find("--out " + through_file + ": cannot create the folder"), std::string::npos) << run.err;
  const Outcome cmp = run_vsnet("compare " + kBatch + " --variants base --out " + (dir / "a_file").string());
  EXPECT_EQ(cmp.code, 2) << cmp.err;
}

TEST(CompareIntegrity, AFullDiskIsAnErrorNotASuccessWithCutFiles) {
  const fs::path disk = temp_dir("full_disk");
  if (!mount_small_disk(disk, 64)) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  // a run whose trace (~1 MB) does not fit
  const Outcome run = run_vsnet("run " + kSource + "/assets/scenarios/default.yaml --out " + (disk / "run").string());
  EXPECT_EQ(run.code, 3) << run.out << run.err;
  EXPECT_NE(run.err.find("cannot write the trace (No space left on device)"), std::string::npos) << run.err;
  EXPECT_EQ(run.out.find("(success)"), std::string::npos) << run.out;
  fs::remove_all(disk / "run");
  // merge into a folder holding a good results.csv, on a disk with no room left
  const fs::path good = temp_dir("full_disk_source");
  ASSERT_EQ(run_vsnet("compare " + kBatch + " --variants base,fast,slow --out " + good.string()).code, 0);
  fs::create_directories(disk / "merged");
  fs::copy_file(good / "results.csv", disk / "merged" / "results.csv");
  const std::string before = slurp(disk / "merged" / "results.csv");
  std::system(("dd if=/dev/zero of='" + (disk / "filler").string() + "' bs=1k count=128 2>/dev/null").c_str());
  const Outcome merge = run_vsnet("merge " + good.string() + " --out " + (disk / "merged").string());
  EXPECT_EQ(merge.code, 3) << merge.err;
  EXPECT_NE(merge.err.find("cannot write (No space left on device); the previous file is kept"),
            std::string::npos)
      << merge.err;
  EXPECT_EQ(slurp(disk / "merged" / "results.csv"), before);
  unmount(disk);
}
