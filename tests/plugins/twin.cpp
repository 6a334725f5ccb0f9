// Built twice (twin_a, twin_b), both declaring guidance "twin"; TWIN_VERSION
// tells them apart.
#include "idle_stages.h"

namespace {

constexpr vsnet::PluginInfo kInfo =
    vsnet::make_plugin_info<idle_stages::Guidance>("twin", TWIN_VERSION, "test: duplicate name");

}  // namespace

VSNET_PLUGIN(kInfo)
