#pragma once
// JSON string escaping, shared by the plugin listings (plugin_registry.cpp)
// and the result writer (runner/json_writer.cpp). Lives in plugin/, the
// lowest module that needs it.

#include <string>
#include <string_view>

namespace vsnet {

/// The body of a JSON string literal for s (no quotes around it): '"', '\\',
/// newline, tab and carriage return as their two-character escapes, every
/// other control character below 0x20 as \u00XX; the rest (UTF-8 included)
/// byte for byte.
std::string json_escape(std::string_view s);

}  // namespace vsnet
