// A controller whose declared default is outside its own range.
#include "vsnet/plugin/plugin_api.h"

namespace {

struct Nothing : vsnet::Controller {
  explicit Nothing(const vsnet::Params&) {}
  void reset() override {}
  vsnet::ControlStatus update(const vsnet::ControllerInput&, vsnet::ControllerOutput&) override {
    return vsnet::ControlStatus::Failed;
  }
};

constexpr vsnet::ParamSpec kParams[] = {
    {.name = "gain", .type = vsnet::ParamType::Number, .default_value = "2.5", .unit = "1/s",
     .min = 0.0, .max = 1.0, .doc = "out of range by default"},
};

constexpr vsnet::PluginInfo kInfo =
    vsnet::make_plugin_info<Nothing>("bad_default", "0.0.1", "test: invalid default", kParams);

}  // namespace

VSNET_PLUGIN(kInfo)
