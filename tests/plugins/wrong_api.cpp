// A planner built for the next API version: the registry must refuse it
// before touching anything else in its info.
#include "vsnet/plugin/plugin_api.h"

namespace {

struct Nothing : vsnet::Planner {
  explicit Nothing(const vsnet::Params&) {}
  vsnet::PlanStatus plan(const vsnet::PlannerInput&, vsnet::Path&) override {
    return vsnet::PlanStatus::NoPath;
  }
};

constexpr vsnet::PluginInfo make_info() {
  vsnet::PluginInfo info = vsnet::make_plugin_info<Nothing>("wrong_api", "0.0.1", "test: wrong API version");
  info.api_version = vsnet::kPluginApiVersion + 1;
  return info;
}

constexpr vsnet::PluginInfo kInfo = make_info();

}  // namespace

VSNET_PLUGIN(kInfo)
