// results.csv, the file `vsnet compare`, `--resume` and `vsnet merge` share:
// its columns (a contract: the header is spelled out here, independently of
// the table in batch.cpp), a round trip through write and read, each column
// taken from its result.json key, and the messages for a malformed file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "vsnet/runner/batch.h"
#include "temp_dir.h"
#include "vsnet/runner/trace_writer.h"

namespace {
namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) { return vsnet::test::temp_dir("results_csv_" + name); }

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

TEST(ResultsCsv, HeaderIsTheDocumentedColumnsInOrder) {
  EXPECT_EQ(vsnet::results_csv_header(),
            (std::vector<std::string>{"scenario", "variant", "status", "success", "exit_code",
                                      "time_to_goal_s", "cross_track_max_m", "cross_track_rms_m",
                                      "min_clearance_m", "min_clearance_link",
                                      "joint_limit_margin_min_rad", "contacts", "limit_violations",
                                      "controller_us_median", "controller_us_p99", "wall_s",
                                      "message", "result_path", "final_position_error_m",
                                      "final_orientation_error_rad", "why"}));
}

TEST(ResultsCsv, RowsReadBackAsWrittenSortedByCase) {
  vsnet::CaseRow a;
  a.scenario = "s2";
  a.variant = "base";
  a.status = "reached";
  a.success = true;
  a.exit_code = 0;
  a.time_to_goal_s = "1.25";
  a.min_clearance_link = "panda_link7";
  a.message = "said \"so\", then\nstopped";  // quotes, a comma and a newline: quoted
  vsnet::CaseRow b = a;
  b.scenario = "s1";
  b.success = false;
  b.exit_code = 3;
  b.message = "";
  b.wall_s = "0.5";
  const fs::path path = temp_dir("round_trip") / "results.csv";
  vsnet::write_results_csv({a, b}, path.string());
  const std::vector<vsnet::CaseRow> rows = vsnet::read_results_csv(path.string());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(vsnet::results_csv_line(rows[0]), vsnet::results_csv_line(b));
  EXPECT_EQ(vsnet::results_csv_line(rows[1]), vsnet::results_csv_line(a));
  EXPECT_EQ(rows[1].message, a.message);
  EXPECT_TRUE(rows[1].success);
  EXPECT_FALSE(rows[0].success);
  EXPECT_EQ(rows[0].exit_code, 3);
  EXPECT_EQ(vsnet::results_csv_line(b), "s1,base,reached,false,3,1.25,,,,panda_link7,,,,,,0.5,,,,,");
}

TEST(ResultsCsv, EachColumnComesFromItsResultJsonKey) {
  const fs::path dir = temp_dir("from_json");
  write_file(dir / "result.json", R"({
  "status": "reached", "success": true, "message": "ok",
  "time_to_goal_s": 4.5,
  "cross_track_error_m": {"max": 0.012, "rms": 0.004},
  "min_clearance_m": 0.031, "min_clearance_link": "panda_hand",
  "joint_limit_margin_min_rad": 0.2,
  "contacts": [{"link": "panda_link5"}, {"link": "panda_link6"}],
  "limit_violations": {"position": 1, "velocity": 2, "acceleration": 0, "jerk": 4},
  "timing": {"controller_us": {"median": 11.5, "p99": 30}, "wall_s": 2.25},
  "final_position_error_m": 0.0015, "final_orientation_error_rad": 0.226,
  "why": {"summary": "orientation error 0.226 rad > 0.02 rad, stalled", "task": 1}
})");
  const vsnet::CaseRow r =
      vsnet::row_from_result({"f.yaml", "s", "fast", dir.string()}, 0, "");
  EXPECT_EQ(vsnet::results_csv_line(r),
            "s,fast,reached,true,0,4.5,0.012,0.004,0.031,panda_hand,0.2,2,7,11.5,30,2.25,ok," +
                (dir / "result.json").string() + ",0.0015,0.226,\"orientation error 0.226 rad > 0.02 rad, stalled\"");
}

// Columns are only appended: a file an older vsnet wrote (its header a
// leading part of today's) reads, the newer columns empty; and is written
// back with today's header.
TEST(ResultsCsv, AnOlderFileWithFewerColumnsReads) {
  const fs::path dir = temp_dir("older");
  const std::string old_header =
      "scenario,variant,status,success,exit_code,time_to_goal_s,cross_track_max_m,"
      "cross_track_rms_m,min_clearance_m,min_clearance_link,joint_limit_margin_min_rad,contacts,"
      "limit_violations,controller_us_median,controller_us_p99,wall_s,message,result_path\n";
  write_file(dir / "results.csv", old_header + "s,base,timeout,false,1,,0.01,0.005,0.1,panda_hand,0.2,0,0,3.1,5.2,0.8,"
                                               "task 1 not reached within 5 s,/r.json\n");
  const std::vector<vsnet::CaseRow> rows = vsnet::read_results_csv((dir / "results.csv").string());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].message, "task 1 not reached within 5 s");
  EXPECT_EQ(rows[0].result_path, "/r.json");
  EXPECT_EQ(rows[0].final_position_error_m, "");
  EXPECT_EQ(rows[0].why, "");
  // a leading part only: a reordered or foreign header is still refused
  write_file(dir / "swapped.csv", "variant,scenario\n");
  EXPECT_THROW(vsnet::read_results_csv((dir / "swapped.csv").string()), std::runtime_error);
}

TEST(ResultsCsv, MalformedFilesNameTheLineAndColumn) {
  const fs::path dir = temp_dir("malformed");
  const std::string header =
      "scenario,variant,status,success,exit_code,time_to_goal_s,cross_track_max_m,"
      "cross_track_rms_m,min_clearance_m,min_clearance_link,joint_limit_margin_min_rad,contacts,"
      "limit_violations,controller_us_median,controller_us_p99,wall_s,message,result_path,"
      "final_position_error_m,final_orientation_error_rad,why\n";
  auto error_of = [&](const std::string& name, const std::string& text) -> std::string {
    write_file(dir / name, text);
    try {
      vsnet::read_results_csv((dir / name).string());
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(no error)";
  };
  const std::string p = (dir / "x.csv").string();
  EXPECT_EQ(error_of("x.csv", header + "s,base,reached,true,zero,,,,,,,,,,,,,,,,\n"),
            p + ":2: exit_code: expected an integer");
  EXPECT_EQ(error_of("x.csv", header + "s,base,reached,true,0,,,,,,,,,,,,,,abc,,\n"),
            p + ":2: final_position_error_m: expected a number or nothing, got \"abc\"");
  EXPECT_EQ(error_of("x.csv", header + "s,base\n"), p + ":2: expected 21 fields, got 2");
  EXPECT_EQ(error_of("x.csv", "scenario,variant\n"), p + ":1: not a vsnet results.csv header");
  EXPECT_EQ(error_of("x.csv", ""), p + ":1: empty file");
}

}  // namespace

// /dev/full fails every write with ENOSPC: a full disk without mounting one.
TEST(TraceWriterDiskFull, AFailedWriteThrowsAtFinishNotSilently) {
  vsnet::TraceWriter trace;
  trace.open("/dev/full", 7);
  vsnet::TraceRow row;
  row.q = row.dq = row.cmd_dq = Eigen::VectorXd::Zero(7);
  for (int i = 0; i < 100; ++i) trace.write(row);  // more than stdio's buffer
  try {
    trace.finish();
    FAIL() << "finish() reported a cut trace as written";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: cannot write the trace (No space left on device)"),
              std::string::npos)
        << e.what();
  }
  vsnet::TraceWriter fine;
  const std::string path = (temp_dir("trace_fine") / "trace.csv").string();
  fine.open(path, 7);
  fine.write(row);
  EXPECT_NO_THROW(fine.finish());
  std::filesystem::remove(path);
}
