#pragma once
// Reads JSON into a flat map of dotted paths ("timing.controller_us.median",
// "contacts[0].link") to scalar text, enough for tools that consume
// result.json (compare, merge) without a JSON library.

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

namespace vsnet {

struct JsonScalar {
  enum class Type { Null, Bool, Number, String };
  Type type = Type::Null;
  std::string text;  // the number's text, the string's (unescaped) contents, "true"/"false"
};

using FlatJson = std::map<std::string, JsonScalar>;

/// Bounds on what is read: nesting depth and (read_flat_json) file size.
inline constexpr std::size_t kMaxJsonDepth = 64;
inline constexpr std::uintmax_t kMaxJsonBytes = 64u << 20;

/// Throws std::runtime_error("offset N: ...") on malformed input.
FlatJson parse_flat_json(const std::string& text);
FlatJson read_flat_json(const std::string& path);

}  // namespace vsnet
