#pragma once
// Batches of runs for `vsnet compare` and `vsnet merge`: the case list
// (scenario x variant), deterministic shards, one results.csv row per case
// read back from its result.json, and the comparison table.

#include <string>
#include <vector>

namespace vsnet {

struct BatchCase {
  std::string file;      // the scenario file as given
  std::string scenario;  // its name
  std::string variant;   // "base" or a variant name
  std::string out_dir;   // <out>/<scenario>/<variant>
};

/// Every scenario x selected variant, in argument order then file order of
/// the variants ("base" first). `variants`: "" or "all" = base and every
/// variant of each file; else a comma list, each applied where the file has
/// it ("base" always exists; a name no file has is a ScenarioError). Loads
/// and validates every file first: bad input fails before anything runs.
std::vector<BatchCase> enumerate_cases(const std::vector<std::string>& files, const std::string& variants,
                                       const std::string& out_dir);

/// "K/N" (1 <= K <= N): the cases whose index i has i % N == K - 1. Throws
/// std::invalid_argument for a malformed spec.
std::vector<BatchCase> select_shard(const std::vector<BatchCase>& cases, const std::string& spec);

/// One row of results.csv (its columns: the one table of them in batch.cpp).
struct CaseRow {
  std::string scenario, variant, status, message;
  bool success = false;
  int exit_code = 0;
  std::string time_to_goal_s, cross_track_max_m, cross_track_rms_m, min_clearance_m,
      min_clearance_link, joint_limit_margin_min_rad, contacts, limit_violations,
      controller_us_median, controller_us_p99, wall_s;  // as written in result.json ("" if null)
  std::string result_path;
  // appended after result_path (the file's columns are only ever appended)
  std::string final_position_error_m, final_orientation_error_rad, why;  // why: result.json's why.summary
};

/// The row of a finished case: from its result.json when there is one,
/// otherwise status "error" with `error_message`.
/// A result.json that cannot be read or holds a value results.csv cannot
/// (truncated by a full disk, hand-edited) also gives an error row.
CaseRow row_from_result(const BatchCase& c, int exit_code, const std::string& error_message);
/// The exit code `vsnet run` returned for a row read from its result.json:
/// 0 success, 3 a fault (its message starts with "fault: "), else 1.
int exit_code_of(const CaseRow& row);

std::vector<std::string> results_csv_header();
std::string results_csv_line(const CaseRow& row);
/// Sorted by (scenario, variant): shards merged give the same file as one run.
void write_results_csv(std::vector<CaseRow> rows, const std::string& path);
/// Throws std::runtime_error("FILE:LINE: ...") for a malformed file. A file
/// written by an older vsnet (its header a leading part of today's: columns
/// are only appended) reads with the newer columns empty.
std::vector<CaseRow> read_results_csv(const std::string& path);
/// The stdout table: status, success, time to goal, max cross-track, min
/// clearance, joint-limit margin, controller us, final position and
/// orientation errors, and why a failed run ended where it did.
std::string format_table(const std::vector<CaseRow>& rows);

}  // namespace vsnet
