// A valid controller whose constructor throws: create() must turn that into
// a message, never let it cross the boundary.
#include <stdexcept>

#include "vsnet/plugin/plugin_api.h"

namespace {

struct Throwing : vsnet::Controller {
  explicit Throwing(const vsnet::Params& params) {
    // a ParamError from the engine's Params, caught inside the plugin
    if (params.boolean("bad_lookup")) params.number("no_such_parameter");
    throw std::runtime_error("cannot configure: the flux capacitor is missing");
  }
  void reset() override {}
  vsnet::ControlStatus update(const vsnet::ControllerInput&, vsnet::ControllerOutput&) override {
    return vsnet::ControlStatus::Failed;
  }
};

constexpr vsnet::ParamSpec kParams[] = {
    {.name = "bad_lookup", .type = vsnet::ParamType::Bool, .default_value = "false",
     .doc = "read an undeclared parameter in the constructor"},
};

constexpr vsnet::PluginInfo kInfo =
    vsnet::make_plugin_info<Throwing>("throwing", "0.0.1", "test: constructor throws", kParams);

}  // namespace

VSNET_PLUGIN(kInfo)
