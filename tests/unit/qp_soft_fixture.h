#pragma once
// What the two qp_soft test files share: the Panda (loaded once per suite),
// the build's plugin registry and the controller made from it.
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "vsnet/plugin/plugin_registry.h"

namespace vsnet::test {

using Params_ = std::vector<std::pair<std::string, std::string>>;

class QpSoftFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new RobotModel(RobotModel::load_urdf(VSNET_SOURCE_DIR "/assets/robots/panda.urdf"));
  }
  static void TearDownTestSuite() {
    delete model_;
    model_ = nullptr;
  }
  inline static RobotModel* model_ = nullptr;

  PluginRegistry registry_{{VSNET_BINARY_DIR "/plugins"}};

  PluginInstance<Controller> make(const Params_& params = {}) {
    return registry_.create_controller("qp_soft",
                                       registry_.make_params(PluginKind::Controller, "qp_soft", params));
  }
};

}  // namespace vsnet::test
