#pragma once
// The four stages of the pipeline, in order: the kind of a plugin and the
// scenario's `pipeline:` keys (scenario.h's Stage is this enum). Part of the
// SDK through plugin_api.h; light enough for the scenario to include.

#include <string_view>

#define VSNET_API __attribute__((visibility("default")))

namespace vsnet {

enum class PluginKind { Planner, Trajectory, Guidance, Controller };
inline constexpr PluginKind kAllPluginKinds[] = {PluginKind::Planner, PluginKind::Trajectory,
                                                 PluginKind::Guidance, PluginKind::Controller};

/// "planner", "trajectory", "guidance", "controller".
VSNET_API const char* to_string(PluginKind kind);
/// Inverse of to_string; false when `text` names no kind.
VSNET_API bool parse_plugin_kind(std::string_view text, PluginKind& kind);

}  // namespace vsnet
