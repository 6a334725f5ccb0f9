// Built twice (twin_a, twin_b), both declaring guidance "twin"; TWIN_VERSION
// tells them apart.
#include "vsnet/plugin/plugin_api.h"

namespace {

struct Still : vsnet::Guidance {
  explicit Still(const vsnet::Params&) {}
  void reset() override {}
  vsnet::GuidanceStatus update(const vsnet::GuidanceInput&, vsnet::GuidanceOutput&) override {
    return vsnet::GuidanceStatus::Ok;
  }
};

constexpr vsnet::PluginInfo kInfo =
    vsnet::make_plugin_info<Still>("twin", TWIN_VERSION, "test: duplicate name");

}  // namespace

VSNET_PLUGIN(kInfo)
