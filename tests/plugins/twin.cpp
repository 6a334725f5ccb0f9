// Built twice (twin_a, twin_b), both declaring guidance "twin"; TWIN_VERSION
// tells them apart.
#include "vsnet/plugin/plugin_api.h"

namespace {

struct Still : vsnet::Guidance {
  explicit Still(const vsnet::Params&) {}
  void reset() override {}
  vsnet::Reference update(const vsnet::Curve&, const vsnet::RobotState&, const Eigen::Quaterniond&,
                          const vsnet::DistanceField*) override {
    return {};
  }
};

constexpr vsnet::PluginInfo kInfo =
    vsnet::make_plugin_info<Still>("twin", TWIN_VERSION, "test: duplicate name");

}  // namespace

VSNET_PLUGIN(kInfo)
