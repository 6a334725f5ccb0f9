// effective_scenario.yaml is complete and portable: every plugin parameter
// with the value the run used, the limits file named, bundled files as
// `bundled:...`, no path into the source tree; copied to another folder and
// run from a third, it gives the same result.json (timing aside) and trace.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "cli_harness.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/setup.h"
#include "vsnet/scenario/scenario.h"

using namespace cli_harness;

namespace {

const std::string kThesis = kSource + "/assets/scenarios/thesis/";
const std::string kDefault = kSource + "/assets/scenarios/default.yaml";

// result.json without its timing block, with the variant name blanked: the
// effective scenario has no variants, so its rerun is always "base"
std::string comparable_result(const fs::path& file) {
  std::string json = slurp(file);
  const auto begin = json.find("\"timing\": {");
  const auto end = json.find("\"plugins\": {");
  if (begin != std::string::npos && end != std::string::npos) json.erase(begin, end - begin);
  return std::regex_replace(json, std::regex("\"variant\": \"[a-z0-9_-]+\""), "\"variant\": \"\"");
}

// trace.csv without its last column (controller_us, a wall time)
std::string comparable_trace(const fs::path& file) {
  std::ifstream in(file);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

struct Case {
  std::string file, variant;
};

// Runs `c` into `name`/original, copies its effective scenario to
// `name`/elsewhere/copy.yaml and runs that from `name`/cwd.
void expect_rerun_is_identical(const Case& c, const std::string& name) {
  const fs::path root = temp_dir(name), original = root / "original", elsewhere = root / "elsewhere",
                 cwd = root / "cwd";
  fs::create_directories(elsewhere);
  fs::create_directories(cwd);
  const std::string variant = c.variant.empty() ? "" : " --variant " + c.variant;
  const Outcome first = run_vsnet("run " + c.file + variant + " --out " + original.string());
  ASSERT_LT(first.code, 2) << first.err;
  fs::copy_file(original / "effective_scenario.yaml", elsewhere / "copy.yaml");
  const Outcome again = run_vsnet("run ../elsewhere/copy.yaml --out rerun", cwd);
  ASSERT_EQ(again.code, first.code) << again.out << again.err;
  EXPECT_EQ(comparable_result(cwd / "rerun" / "result.json"),
            comparable_result(original / "result.json"))
      << c.file << " " << c.variant;
  EXPECT_EQ(comparable_trace(cwd / "rerun" / "trace.csv"), comparable_trace(original / "trace.csv"));
  // and the effective scenario of the rerun is the same file
  EXPECT_EQ(slurp(cwd / "rerun" / "effective_scenario.yaml"), slurp(elsewhere / "copy.yaml"));
}

}  // namespace

TEST(EffectiveScenario, NamesEveryParameterOfEveryPluginWithTheValueUsed) {
  const fs::path out = temp_dir("effective_params");
  // v030 gives the guidance's v_max; everything else is a default
  const std::string run = "run " + kThesis + "5_3_speed.yaml --variant v030 --no-trace --out ";
  ASSERT_EQ(run_vsnet(run + out.string()).code, 0);
  const std::string text = slurp(out / "effective_scenario.yaml");
  const vsnet::Scenario given = vsnet::load_scenario(kThesis + "5_3_speed.yaml", "v030");
  const vsnet::Scenario effective = vsnet::load_scenario((out / "effective_scenario.yaml").string());
  const vsnet::PluginRegistry registry(vsnet::PluginRegistry::default_search_path());
  for (vsnet::Stage stage : vsnet::kStages) {
    const vsnet::PluginConfig& written = effective.pipeline[stage];
    ASSERT_EQ(written.plugin, given.pipeline[stage].plugin);
    // the oracle: the plugin's own schema, with the scenario's values applied
    const vsnet::PluginInfo& info = registry.find(vsnet::to_kind(stage), written.plugin);
    const vsnet::Params used = vsnet::setup_stage(given, registry, stage).params;
    // read back through the same schema, each value is the one the run used
    const vsnet::Params reread = vsnet::setup_stage(effective, registry, stage).params;
    ASSERT_EQ(written.params.size(), info.param_count) << written.plugin;
    for (std::size_t i = 0; i < info.param_count; ++i) {
      EXPECT_EQ(written.params[i].key, info.params[i].name);
      EXPECT_EQ(reread.text(info.params[i].name), used.text(info.params[i].name))
          << written.plugin << "." << info.params[i].name;
    }
  }
  EXPECT_NE(text.find("\"v_max\": 0.3"), std::string::npos) << text;
  EXPECT_EQ(text.find("params: {}"), std::string::npos) << text;
}

TEST(EffectiveScenario, NamesFilesPortablyAndNeverTheSourceTree) {
  const fs::path out = temp_dir("effective_paths");
  ASSERT_EQ(run_vsnet("run " + kDefault + " --no-trace --out " + out.string()).code, 0);
  const std::string text = slurp(out / "effective_scenario.yaml");
  EXPECT_NE(text.find("\n  urdf: \"bundled:robots/panda.urdf\"\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n  limits: \"bundled:robots/panda_limits.yaml\"\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("limits: \"\""), std::string::npos) << text;
  EXPECT_EQ(text.find(kSource), std::string::npos) << text;
}

TEST(EffectiveScenario, CopiedAnywhereItRerunsWithTheSameResult) {
  expect_rerun_is_identical({kDefault, ""}, "rerun_default");
  // a variant that ends in a limit violation
  expect_rerun_is_identical({kThesis + "5_4_1_j1_negative.yaml", "no_joint_term"}, "rerun_violation");
}

TEST(EffectiveScenario, AUserFileGivenRelativeIsWrittenAbsoluteAndStillFound) {
  // an OctoMap of one box beside the path, named relative to its scenario
  const fs::path dir = temp_dir("rerun_octomap_src");
  {
    std::ofstream(dir / "box.yaml")
        << "name: box\n"
           "robot: {initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]}\n"
           "world: {ground: false, obstacles: [{name: b, box: [0.2, 0.2, 0.3], "
           "pose: {xyz: [0.45, 0.35, 0.15]}}]}\n"
           "map: {robot_base_as_obstacle: false, bounds: {min: [0.3, 0.2, 0], max: [0.6, 0.5, 0.4]}}\n"
           "task: {goal: {xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}}\n";
  }
  const std::string map = "map " + (dir / "box.yaml").string() + " --out " + (dir / "box.bt").string();
  ASSERT_EQ(run_vsnet(map).code, 0);
  {
    std::ofstream(dir / "scan.yaml")
        << "name: scan\n"
           "robot: {initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]}\n"
           "world: {obstacles: [{name: scan, octomap: box.bt}]}\n"
           "task: {goal: {xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}, timeout: 20}\n";
  }
  expect_rerun_is_identical({(dir / "scan.yaml").string(), ""}, "rerun_octomap");
  const fs::path copy = fs::path(kBinary) / "test_tmp" / "rerun_octomap" / "elsewhere" / "copy.yaml";
  const std::string text = slurp(copy);
  EXPECT_NE(text.find("octomap: \"" + (dir / "box.bt").string() + "\""), std::string::npos) << text;
}
