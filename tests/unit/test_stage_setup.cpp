// A scenario's plugin parameters reach the plugin: whole numbers of any size
// read as Integer parameters (the shortest text of 100000 is "1e+05", which
// an integer parser refuses), and bad ones are reported at the scenario key.
#include <gtest/gtest.h>

#include "vsnet/common/format_double.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/setup.h"
#include "vsnet/scenario/scenario.h"

namespace vsnet {
namespace {

const std::string kDefault = VSNET_SOURCE_DIR "/assets/scenarios/default.yaml";

class StageSetupTest : public ::testing::Test {
 protected:
  StageSetup controller(const std::string& set) {
    const Scenario s = load_scenario(kDefault, "", {"pipeline.controller.plugin=qp_soft", set});
    return setup_stage(s, registry_, Stage::Controller);
  }
  PluginRegistry registry_{{VSNET_BINARY_DIR "/plugins"}};
};

TEST_F(StageSetupTest, WholeNumbersOfAnySizeReadAsIntegers) {
  for (int ticks : {7, 10000, 100000, 1000000, 200000000})
    EXPECT_EQ(controller("pipeline.controller.params.failure_ticks=" + std::to_string(ticks))
                  .params.integer("failure_ticks"),
              ticks);
  EXPECT_EQ(controller("pipeline.controller.params.failure_ticks=1.0e5")
                .params.integer("failure_ticks"),
            100000);
}

TEST_F(StageSetupTest, NumbersKeepTheirExactValue) {
  for (double w : {0.0001, 2e-6, 12345.678, 100000.0, 3e10})
    EXPECT_EQ(controller("pipeline.controller.params.slack_weight=" + format_double(w))
                  .params.number("slack_weight"),
              w);
}

TEST_F(StageSetupTest, AFractionIsNoIntegerAndTheMessageNamesTheKey) {
  try {
    controller("pipeline.controller.params.failure_ticks=2.5");
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--set pipeline.controller.params.failure_ticks=2.5: "
                                          "pipeline.controller.params.failure_ticks: expected",
                                          0),
              0u)
        << e.what();
  }
}

}  // namespace
}  // namespace vsnet
