#pragma once
// Runs the built vsnet executable the way a user or a script does, for the
// CLI tests: exit code, stdout and stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <cmath>
#include <string>

#include "temp_dir.h"
#include "vsnet/runner/json_reader.h"

namespace cli_harness {

namespace fs = std::filesystem;

inline const std::string kSource = VSNET_SOURCE_DIR;
inline const std::string kBinary = VSNET_BINARY_DIR;
inline const std::string kVsnet = kBinary + "/vsnet";

struct Outcome {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

using vsnet::test::temp_dir;  // temp_dir.h

/// Runs `PREFIX vsnet ARGS` through the shell, from the folder `cwd` ("": this one).
inline Outcome run_vsnet_prefixed(const std::string& prefix, const std::string& args,
                                  const fs::path& cwd = {}) {
  const fs::path err_file = fs::temp_directory_path() / ("vsnet_cli_err_" + std::to_string(::getpid()));
  const std::string cd = cwd.empty() ? "" : "cd '" + cwd.string() + "' && ";
  const std::string cmd = cd + prefix + kVsnet + " " + args + " 2>" + err_file.string();
  Outcome o;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) o.out.append(buf, n);
  const int status = ::pclose(pipe);
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.err = slurp(err_file);
  return o;
}

/// Runs `vsnet ARGS` through the shell, from the folder `cwd` ("": this one).
inline Outcome run_vsnet(const std::string& args, const fs::path& cwd = {}) {
  return run_vsnet_prefixed("", args, cwd);
}

/// The same, killed after `seconds` (exit code 137): a hang fails the test
/// instead of stalling the suite.
inline Outcome run_vsnet_timed(const std::string& args, int seconds) {
  return run_vsnet_prefixed("timeout --signal=KILL " + std::to_string(seconds) + " ", args);
}

/// A scalar of a result.json read with vsnet::read_flat_json ("" when absent).
inline std::string text(const vsnet::FlatJson& j, const std::string& key) {
  const auto it = j.find(key);
  return it == j.end() ? "" : it->second.text;
}
/// The same as a number; NaN when absent or null.
inline double number(const vsnet::FlatJson& j, const std::string& key) {
  const std::string t = text(j, key);
  return t.empty() || t == "null" ? std::nan("") : std::stod(t);
}

}  // namespace cli_harness
