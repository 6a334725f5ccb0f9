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

}  // namespace
