#include "vsnet/app/compare.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "vsnet/app/cli_args.h"
#include "vsnet/runner/batch.h"

namespace vsnet {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the vsnet executable (/proc/self/exe)");
  return p.string();
}

struct Running {
  std::size_t index = 0;
  Clock::time_point start;
};

// Forks `vsnet run` for one case, its output into <case>/log.txt.
pid_t spawn(const std::string& exe, const BatchCase& c, const std::vector<std::string>& plugin_paths) {
  fs::create_directories(c.out_dir);
  // a stale result from an earlier batch must not pass for this run's
  fs::remove(fs::path(c.out_dir) / "result.json");
  std::vector<std::string> args = {exe, "run", c.file, "--variant", c.variant, "--out", c.out_dir};
  for (const auto& p : plugin_paths) {
    args.push_back("--plugin-path");
    args.push_back(p);
  }
  const std::string log = (fs::path(c.out_dir) / "log.txt").string();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

void progress(std::size_t done, std::size_t total, int failures, Clock::time_point start) {
  if (!::isatty(2)) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  const double eta = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(total - done) : 0.0;
  std::fprintf(stderr, "\r[%zu/%zu] failures %d, elapsed %.0f s, ETA %.0f s   ", done, total, failures,
               elapsed, eta);
  if (done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

// The rows of an earlier results.csv in the output folder (none without one).
std::vector<CaseRow> earlier_rows(const std::string& results_path) {
  if (!fs::exists(results_path)) return {};
  try {
    return read_results_csv(results_path);
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--resume: ") + e.what());
  }
}

bool same_case(const CaseRow& row, const BatchCase& c) {
  return row.scenario == c.scenario && row.variant == c.variant;
}

std::vector<CaseRow> rows_of_other_cases(const std::vector<CaseRow>& earlier,
                                         const std::vector<BatchCase>& cases) {
  std::vector<CaseRow> kept;
  for (const CaseRow& row : earlier) {
    bool ours = false;
    for (const BatchCase& c : cases) ours = ours || same_case(row, c);
    if (!ours) kept.push_back(row);
  }
  return kept;
}

// A case skipped on resume: its earlier row (exit code and all) when the
// folder has one that is not an error, else the row read from its result.json.
CaseRow finished_row(const std::vector<CaseRow>& earlier, const BatchCase& c) {
  for (const CaseRow& row : earlier)
    if (same_case(row, c) && row.status != "error") return row;
  CaseRow row = row_from_result(c, 0, "");
  row.exit_code = row.success ? 0 : 1;
  return row;
}

}  // namespace

int compare_command(int argc, char** argv) {
  const Args args = parse_args(argc, argv, 2, {"variants", "jobs", "out", "shard", "timeout", "plugin-path"},
                               {"resume"});
  if (args.positional.empty()) throw UsageError("compare takes one or more scenario files");
  const std::string out = args.get("out", "out/compare");
  const int jobs = parse_positive_int(args, "jobs", static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  const double timeout_s = parse_positive_double(args, "timeout", 900.0);
  std::vector<BatchCase> cases = enumerate_cases(args.positional, args.get("variants"), out);
  if (args.has("shard")) {
    try {
      cases = select_shard(cases, args.get("shard"));
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
  fs::create_directories(out);
  const std::string results_path = (fs::path(out) / "results.csv").string();
  const std::string exe = self_executable();
  const std::vector<std::string> plugin_paths = args.all("plugin-path");

  // resumed: the folder's rows of other cases (other files, variants or
  // shards) stay, and a finished case keeps its row
  const std::vector<CaseRow> earlier =
      args.has("resume") ? earlier_rows(results_path) : std::vector<CaseRow>{};
  std::vector<CaseRow> rows = rows_of_other_cases(earlier, cases);
  std::vector<std::size_t> queue;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (args.has("resume") && fs::exists(fs::path(cases[i].out_dir) / "result.json")) {
      rows.push_back(finished_row(earlier, cases[i]));
    } else {
      queue.push_back(i);
    }
  }
  const auto start = Clock::now();
  int failures = 0;
  for (const auto& r : rows) failures += r.success ? 0 : 1;
  const std::size_t total = rows.size() + queue.size();
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  if (!rows.empty()) write_results_csv(rows, results_path);
  progress(rows.size(), total, failures, start);
  while (next < queue.size() || !running.empty()) {
    while (next < queue.size() && static_cast<int>(running.size()) < jobs) {
      const std::size_t index = queue[next++];
      running[spawn(exe, cases[index], plugin_paths)] = {index, Clock::now()};
    }
    // reap finished children; kill the ones over their wall time
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    std::string error;
    pid_t finished = 0;
    if (pid > 0 && running.count(pid)) {
      finished = pid;
      if (WIFSIGNALED(status)) error = "crashed with signal " + std::to_string(WTERMSIG(status));
    } else {
      for (auto& [p, r] : running) {
        if (std::chrono::duration<double>(Clock::now() - r.start).count() > timeout_s) {
          ::kill(p, SIGKILL);
          ::waitpid(p, &status, 0);
          finished = p;
          error = "timed out after " + std::to_string(static_cast<int>(timeout_s)) + " s wall time";
          break;
        }
      }
      if (!finished) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
    }
    const Running r = running[finished];
    running.erase(finished);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    CaseRow row = row_from_result(cases[r.index], code, error);
    failures += row.success ? 0 : 1;
    rows.push_back(row);
    // written as each case finishes: an interrupted batch keeps what it finished
    write_results_csv(rows, results_path);
    progress(rows.size(), total, failures, start);
  }
  if (rows.empty()) write_results_csv(rows, results_path);
  const std::vector<CaseRow> sorted = read_results_csv(results_path);
  std::fputs(format_table(sorted).c_str(), stdout);
  std::fprintf(stderr, "wrote %s (%zu cases)\n", results_path.c_str(), sorted.size());
  // the exit code is this batch's: a kept row of another case does not count
  for (const auto& row : sorted)
    for (const BatchCase& c : cases)
      if (same_case(row, c) && row.status == "error") return 1;
  return 0;
}

int merge_command(int argc, char** argv) {
  const Args args = parse_args(argc, argv, 2, {"out"}, {});
  if (args.positional.empty()) throw UsageError("merge takes one or more compare output folders");
  std::vector<CaseRow> rows;
  std::map<std::pair<std::string, std::string>, std::string> seen;
  for (const auto& dir : args.positional) {
    const std::string path = (fs::path(dir) / "results.csv").string();
    if (!fs::exists(path)) throw UsageError(path + ": no results.csv in this folder");
    for (auto& row : read_results_csv(path)) {
      const auto key = std::make_pair(row.scenario, row.variant);
      if (seen.count(key))
        throw UsageError(path + ": case " + row.scenario + "/" + row.variant + " is also in " + seen[key]);
      seen[key] = path;
      rows.push_back(std::move(row));
    }
  }
  const std::string out = args.get("out", "out/merged");
  fs::create_directories(out);
  const std::string results_path = (fs::path(out) / "results.csv").string();
  write_results_csv(rows, results_path);
  std::fputs(format_table(read_results_csv(results_path)).c_str(), stdout);
  std::fprintf(stderr, "wrote %s (%zu cases)\n", results_path.c_str(), rows.size());
  return 0;
}

}  // namespace vsnet
