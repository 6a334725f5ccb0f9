// Whole-arm avoidance (issue 9) as checked outcomes: the whole_arm_*
// scenarios run by the built vsnet executable, the thesis's QP (no dampers)
// against qp_soft's default velocity dampers.
#include <gtest/gtest.h>

#include <cmath>

#include "cli_harness.h"
#include "vsnet/runner/json_reader.h"

using namespace cli_harness;

namespace {

constexpr double kDs = 0.05;  // [m] qp_soft's default stopping distance

const std::string kScenarios = kSource + "/assets/scenarios/";

vsnet::FlatJson run(const std::string& scenario, const std::string& variant) {
  const fs::path out = temp_dir("whole_arm_" + scenario + "_" + variant);
  const Outcome o = run_vsnet("run " + kScenarios + scenario + ".yaml --variant " + variant +
                              " --no-trace --out " + out.string());
  EXPECT_TRUE(o.code == 0 || o.code == 1) << o.out << o.err;
  return vsnet::read_flat_json((out / "result.json").string());
}

TEST(WholeArm, PoleThesisHitsItWithTheArm) {
  const auto r = run("whole_arm_pole", "thesis");
  EXPECT_EQ(text(r, "status"), "collision") << text(r, "message");
  EXPECT_EQ(text(r, "collision_free"), "false");
  EXPECT_NE(text(r, "min_clearance_link"), "panda_hand");  // the arm, not the tool
}

TEST(WholeArm, PoleDamperReachesCollisionFree) {
  const auto r = run("whole_arm_pole", "damper");
  EXPECT_EQ(text(r, "status"), "reached") << text(r, "message");
  EXPECT_EQ(text(r, "success"), "true");
  EXPECT_GE(number(r, "min_clearance_m"), kDs / 2);
}

TEST(WholeArm, BlockedThesisHitsItWithTheArm) {
  const auto r = run("whole_arm_blocked", "thesis");
  EXPECT_EQ(text(r, "status"), "collision") << text(r, "message");
}

TEST(WholeArm, BlockedDamperStopsShortWithoutContact) {
  const auto r = run("whole_arm_blocked", "damper");
  EXPECT_EQ(text(r, "status"), "timeout") << text(r, "message");
  EXPECT_EQ(text(r, "collision_free"), "true");
  EXPECT_GE(number(r, "min_clearance_m"), kDs / 2);
}

}  // namespace
