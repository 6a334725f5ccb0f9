// Parameter validation: raw YAML text from a scenario -> typed Params.
#include <charconv>
#include <cmath>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "vsnet/plugin/plugin_api.h"

namespace vsnet {

const char* to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::Planner: return "planner";
    case PluginKind::Trajectory: return "trajectory";
    case PluginKind::Guidance: return "guidance";
    case PluginKind::Controller: return "controller";
  }
  return "unknown";
}

bool parse_plugin_kind(std::string_view text, PluginKind& kind) {
  for (PluginKind k : kAllPluginKinds) {
    if (text == to_string(k)) {
      kind = k;
      return true;
    }
  }
  return false;
}

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::Number: return "number";
    case ParamType::Integer: return "integer";
    case ParamType::Bool: return "bool";
    case ParamType::String: return "string";
    case ParamType::Vector: return "vector";
  }
  return "unknown";
}

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::Ok: return "ok";
    case PlanStatus::NoPath: return "no_path";
    case PlanStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}

const char* to_string(ControlStatus status) {
  switch (status) {
    case ControlStatus::Ok: return "ok";
    case ControlStatus::Degraded: return "degraded";
    case ControlStatus::Failed: return "failed";
  }
  return "unknown";
}

ParamError::ParamError(std::string key, std::string message)
    : std::runtime_error(key + ": " + message), key_(std::move(key)), message_(std::move(message)) {}

ParamError::~ParamError() = default;

namespace {

// Shortest text that reads back to the same double, so listings and
// effective_scenario.yaml show "0.05", not "0.050000000000000003".
std::string format_number(double v) {
  char buffer[64];
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, result.ptr);
}

std::string format_bound(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return format_number(v);
}

std::string describe(const YAML::Node& node, const std::string& raw) {
  switch (node.Type()) {
    case YAML::NodeType::Sequence: return "a list " + raw;
    case YAML::NodeType::Map: return "a map " + raw;
    case YAML::NodeType::Null: return "nothing";
    default: return "\"" + node.Scalar() + "\"";
  }
}

// Plain (unquoted) scalars only: "0.5" in quotes is a string in YAML.
bool parse_double(const YAML::Node& node, double& out) {
  if (!node.IsScalar() || node.Tag() == "!") return false;
  const std::string& s = node.Scalar();
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (begin != end && *begin == '+') ++begin;
  auto result = std::from_chars(begin, end, out);
  return result.ec == std::errc() && result.ptr == end && begin != end;
}

bool parse_int(const YAML::Node& node, long long& out) {
  if (!node.IsScalar() || node.Tag() == "!") return false;
  const std::string& s = node.Scalar();
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (begin != end && *begin == '+') ++begin;
  auto result = std::from_chars(begin, end, out);
  return result.ec == std::errc() && result.ptr == end && begin != end;
}

std::string range_text(const ParamSpec& spec) {
  return "[" + format_bound(spec.min) + ", " + format_bound(spec.max) + "]";
}

std::vector<std::string> split_choices(const char* choices) {
  std::vector<std::string> out;
  std::string_view rest(choices);
  while (true) {
    auto bar = rest.find('|');
    out.emplace_back(rest.substr(0, bar));
    if (bar == std::string_view::npos) break;
    rest.remove_prefix(bar + 1);
  }
  return out;
}

// Parses and checks one value; `raw` is the text as given, for messages.
Params::Value parse_value(const ParamSpec& spec, const std::string& raw) {
  const std::string key = spec.name;
  YAML::Node node;
  try {
    node = YAML::Load(raw);
  } catch (const YAML::Exception& e) {
    throw ParamError(key, "not valid YAML (" + e.msg + "): \"" + raw + "\"");
  }
  Params::Value value;
  value.name = spec.name;
  value.type = spec.type;
  // `what` as in "expected <what> in [0, 1]", `finite` as in "expected <finite>"
  auto check_range = [&](double v, const char* what, const char* finite) {
    if (!std::isfinite(v)) {
      throw ParamError(key, std::string("expected ") + finite + ", got \"" + raw + "\"");
    }
    if (v < spec.min || v > spec.max) {
      throw ParamError(key, std::string("expected ") + what + " in " + range_text(spec) +
                                (spec.unit && *spec.unit ? std::string(" ") + spec.unit : "") +
                                ", got " + format_number(v));
    }
  };
  switch (spec.type) {
    case ParamType::Number: {
      double v;
      if (!parse_double(node, v)) {
        throw ParamError(key, "expected a number, got " + describe(node, raw));
      }
      check_range(v, "a number", "a finite number");
      value.number = v;
      value.text = format_number(v);
      break;
    }
    case ParamType::Integer: {
      long long v;
      if (!parse_int(node, v) || v < std::numeric_limits<int>::min() ||
          v > std::numeric_limits<int>::max()) {
        throw ParamError(key, "expected an integer, got " + describe(node, raw));
      }
      check_range(static_cast<double>(v), "an integer", "an integer");
      value.integer = static_cast<int>(v);
      value.number = static_cast<double>(v);
      value.text = std::to_string(v);
      break;
    }
    case ParamType::Bool: {
      const std::string s = node.IsScalar() && node.Tag() != "!" ? node.Scalar() : "";
      if (s == "true" || s == "True" || s == "TRUE") {
        value.boolean = true;
      } else if (s == "false" || s == "False" || s == "FALSE") {
        value.boolean = false;
      } else {
        throw ParamError(key, "expected true or false, got " + describe(node, raw));
      }
      value.text = value.boolean ? "true" : "false";
      break;
    }
    case ParamType::String: {
      if (!node.IsScalar() && !node.IsNull()) {
        throw ParamError(key, "expected a string, got " + describe(node, raw));
      }
      value.string = node.IsNull() ? "" : node.Scalar();
      if (spec.choices != nullptr) {
        bool found = false;
        for (const auto& choice : split_choices(spec.choices)) found |= choice == value.string;
        if (!found) {
          throw ParamError(key, std::string("expected one of ") + spec.choices + ", got \"" +
                                    value.string + "\"");
        }
      }
      value.text = value.string;
      break;
    }
    case ParamType::Vector: {
      if (!node.IsSequence()) {
        throw ParamError(key, "expected a list of numbers, got " + describe(node, raw));
      }
      std::string text = "[";
      for (std::size_t i = 0; i < node.size(); ++i) {
        double v;
        if (!parse_double(node[i], v)) {
          throw ParamError(key, "expected a list of numbers, element " + std::to_string(i) +
                                    " is " + describe(node[i], YAML::Dump(node[i])));
        }
        check_range(v, "numbers", "finite numbers");
        value.vector.push_back(v);
        text += (i ? ", " : "") + format_number(v);
      }
      value.text = text + "]";
      if (spec.size != 0 && value.vector.size() != spec.size) {
        throw ParamError(key, "expected a list of " + std::to_string(spec.size) +
                                  " numbers, got " + std::to_string(value.vector.size()));
      }
      break;
    }
  }
  return value;
}

}  // namespace

Params make_params(const PluginInfo& info,
                   const std::vector<std::pair<std::string, std::string>>& raw) {
  // unknown and repeated keys first: a typo should not hide behind a type error
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const std::string& key = raw[i].first;
    bool declared = false;
    for (std::size_t p = 0; p < info.param_count; ++p) declared |= key == info.params[p].name;
    if (!declared) {
      std::string names;
      for (std::size_t p = 0; p < info.param_count; ++p) {
        names += (p ? ", " : "") + std::string(info.params[p].name);
      }
      throw ParamError(key, std::string("unknown parameter of ") + to_string(info.kind) + " '" +
                                info.name + "' (" +
                                (info.param_count ? "declared: " + names : "it has none") + ")");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (raw[j].first == key) throw ParamError(key, "given twice");
    }
  }
  Params params;
  params.kind_ = info.kind;
  params.plugin_ = info.name;
  for (std::size_t p = 0; p < info.param_count; ++p) {
    const ParamSpec& spec = info.params[p];
    const std::string* given = nullptr;
    for (const auto& [key, text] : raw) {
      if (key == spec.name) given = &text;
    }
    if (given != nullptr) {
      params.values_.push_back(parse_value(spec, *given));
      continue;
    }
    try {
      params.values_.push_back(parse_value(spec, spec.default_value ? spec.default_value : ""));
    } catch (const ParamError& e) {
      // a default that fails its own schema is the plugin author's bug
      throw ParamError(spec.name, "invalid default in the plugin's schema: " + e.message());
    }
  }
  return params;
}

const Params::Value& Params::get(std::string_view name, ParamType type) const {
  for (const Value& v : values_) {
    if (v.name == name) {
      // an Integer is also readable as a Number
      if (v.type == type || (type == ParamType::Number && v.type == ParamType::Integer)) return v;
      throw ParamError(std::string(name), std::string("is declared as ") + to_string(v.type) +
                                              ", read as " + to_string(type));
    }
  }
  throw ParamError(std::string(name), "no such parameter" +
                                          (plugin_.empty() ? std::string(" (empty Params)")
                                                           : " of '" + plugin_ + "'"));
}

double Params::number(std::string_view name) const { return get(name, ParamType::Number).number; }
int Params::integer(std::string_view name) const { return get(name, ParamType::Integer).integer; }
bool Params::boolean(std::string_view name) const { return get(name, ParamType::Bool).boolean; }
const std::string& Params::string(std::string_view name) const {
  return get(name, ParamType::String).string;
}
const std::vector<double>& Params::vector(std::string_view name) const {
  return get(name, ParamType::Vector).vector;
}

const std::string& Params::text(std::string_view name) const {
  for (const Value& v : values_) {
    if (v.name == name) return v.text;
  }
  throw ParamError(std::string(name), "no such parameter");
}

bool Params::has(std::string_view name) const {
  for (const Value& v : values_) {
    if (v.name == name) return true;
  }
  return false;
}

}  // namespace vsnet
