// The plugin-parameter parser (engine/plugin/params.cpp): make_params with the
// typed ParamInput values the scenario reader gives it, and with YAML texts
// (parse_param_text), against a schema holding every parameter type. Bad
// values are a ParamError; anything else escaping, a crash or UB is a finding.
#include <fuzzer/FuzzedDataProvider.h>

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "vsnet/plugin/plugin_api.h"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr vsnet::ParamSpec kSchema[] = {
    {.name = "gain", .type = vsnet::ParamType::Number, .default_value = "0.5", .min = 0.0, .max = 10.0},
    {.name = "free", .type = vsnet::ParamType::Number, .default_value = "-1e300", .min = -kInf},
    {.name = "steps", .type = vsnet::ParamType::Integer, .default_value = "3", .min = 1, .max = 1e6},
    {.name = "on", .type = vsnet::ParamType::Bool, .default_value = "true"},
    {.name = "profile", .type = vsnet::ParamType::String, .default_value = "linear",
     .choices = "linear|exponential"},
    {.name = "label", .type = vsnet::ParamType::String, .default_value = "x"},
    {.name = "axis", .type = vsnet::ParamType::Vector, .default_value = "[0, 0, 1]", .min = -1.0,
     .max = 1.0, .size = 3},
    {.name = "weights", .type = vsnet::ParamType::Vector, .default_value = "[]"},
};

vsnet::PluginInfo schema_info() {
  vsnet::PluginInfo info;
  info.kind = vsnet::PluginKind::Controller;
  info.name = "fuzzed";
  info.params = kSchema;
  info.param_count = sizeof kSchema / sizeof kSchema[0];
  return info;
}

// A key: mostly a declared one, sometimes anything.
std::string key(FuzzedDataProvider& in) {
  const std::size_t pick = in.ConsumeIntegralInRange<std::size_t>(0, std::size(kSchema));
  return pick < std::size(kSchema) ? kSchema[pick].name : in.ConsumeRandomLengthString(16);
}

vsnet::ParamInput typed(FuzzedDataProvider& in) {
  vsnet::ParamInput v;
  v.type = static_cast<vsnet::ParamInput::Type>(in.ConsumeIntegralInRange<int>(0, 3));
  v.number = in.ConsumeFloatingPoint<double>();
  v.boolean = in.ConsumeBool();
  v.string = in.ConsumeRandomLengthString(32);
  const std::size_t n = in.ConsumeIntegralInRange<std::size_t>(0, 5);
  for (std::size_t i = 0; i < n; ++i) v.numbers.push_back(in.ConsumeFloatingPoint<double>());
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const vsnet::PluginInfo info = schema_info();
  FuzzedDataProvider in(data, size);
  std::vector<std::pair<std::string, vsnet::ParamInput>> values;
  std::vector<std::pair<std::string, std::string>> texts;
  const std::size_t n = in.ConsumeIntegralInRange<std::size_t>(0, 6);
  for (std::size_t i = 0; i < n; ++i) {
    values.emplace_back(key(in), typed(in));
    texts.emplace_back(key(in), in.ConsumeRandomLengthString(64));
  }
  try {
    const vsnet::Params p = vsnet::make_params(info, values);
    for (const auto& v : p.values()) (void)p.text(v.name);
  } catch (const vsnet::ParamError&) {
  }
  try {
    (void)vsnet::make_params(info, texts);
  } catch (const vsnet::ParamError&) {
  }
  return 0;
}
