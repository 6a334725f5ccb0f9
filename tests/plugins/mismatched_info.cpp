// A planner whose PluginInfo does not match this engine, built twice:
// MISMATCHED_API_VERSION declares the next API version (the registry must
// refuse it before touching anything else in its info), MISMATCHED_INFO_SIZE
// another PluginInfo size (same API version, other headers).
#include "idle_stages.h"

namespace {

constexpr vsnet::PluginInfo make_info() {
#if defined(MISMATCHED_API_VERSION)
  vsnet::PluginInfo info =
      vsnet::make_plugin_info<idle_stages::Planner>("wrong_api", "0.0.1", "test: wrong API version");
  info.api_version = vsnet::kPluginApiVersion + 1;
#elif defined(MISMATCHED_INFO_SIZE)
  vsnet::PluginInfo info =
      vsnet::make_plugin_info<idle_stages::Planner>("wrong_size", "0.0.1", "test: wrong info size");
  info.info_size = sizeof(vsnet::PluginInfo) + 8;
#else
#error "define MISMATCHED_API_VERSION or MISMATCHED_INFO_SIZE"
#endif
  return info;
}

constexpr vsnet::PluginInfo kInfo = make_info();

}  // namespace

VSNET_PLUGIN(kInfo)
