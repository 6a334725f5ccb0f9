// A controller whose declared default is outside its own range.
#include "idle_stages.h"

namespace {

constexpr vsnet::ParamSpec kParams[] = {
    {.name = "gain", .type = vsnet::ParamType::Number, .default_value = "2.5", .unit = "1/s",
     .min = 0.0, .max = 1.0, .doc = "out of range by default"},
};

constexpr vsnet::PluginInfo kInfo =
    vsnet::make_plugin_info<idle_stages::Controller>("bad_default", "0.0.1", "test: invalid default", kParams);

}  // namespace

VSNET_PLUGIN(kInfo)
