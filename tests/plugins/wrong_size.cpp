// A planner whose PluginInfo has another size: same API version, other headers.
#include "vsnet/plugin/plugin_api.h"

namespace {

struct Nothing : vsnet::Planner {
  explicit Nothing(const vsnet::Params&) {}
  vsnet::PlanStatus plan(const vsnet::PlannerInput&, vsnet::Path&) override {
    return vsnet::PlanStatus::NoPath;
  }
};

constexpr vsnet::PluginInfo make_info() {
  vsnet::PluginInfo info = vsnet::make_plugin_info<Nothing>("wrong_size", "0.0.1", "test: wrong info size");
  info.info_size = sizeof(vsnet::PluginInfo) + 8;
  return info;
}

constexpr vsnet::PluginInfo kInfo = make_info();

}  // namespace

VSNET_PLUGIN(kInfo)
