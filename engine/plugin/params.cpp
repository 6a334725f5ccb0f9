// Parameter validation: typed values from a scenario (or YAML text from a
// tool) -> checked Params.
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

const char* to_string(GuidanceStatus status) {
  switch (status) {
    case GuidanceStatus::Ok: return "ok";
    case GuidanceStatus::Failed: return "failed";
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

std::string list_text(const std::vector<double>& numbers) {
  std::string text = "[";
  for (std::size_t i = 0; i < numbers.size(); ++i) text += (i ? ", " : "") + format_number(numbers[i]);
  return text + "]";
}

// What was found, for messages: "a list [1, 2]", "\"abc\"".
std::string describe(const ParamInput& v) {
  switch (v.type) {
    case ParamInput::Type::NumberList: return "a list " + list_text(v.numbers);
    case ParamInput::Type::Number: return "\"" + format_number(v.number) + "\"";
    case ParamInput::Type::Bool: return v.boolean ? "\"true\"" : "\"false\"";
    case ParamInput::Type::String: break;
  }
  return "\"" + v.string + "\"";
}

// What a parameter of this type expects, as in "expected <this>, got ...".
const char* expectation(ParamType type) {
  switch (type) {
    case ParamType::Number: return "a number";
    case ParamType::Integer: return "an integer";
    case ParamType::Bool: return "true or false";
    case ParamType::String: return "a string";
    case ParamType::Vector: return "a list of numbers";
  }
  return "a value";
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

// `what` as in "expected <what> in [0, 1]", `finite` as in "expected <finite>".
void check_range(const ParamSpec& spec, double v, const char* what, const char* finite) {
  if (!std::isfinite(v)) {
    throw ParamError(spec.name, std::string("expected ") + finite + ", got \"" + format_number(v) + "\"");
  }
  if (v < spec.min || v > spec.max) {
    throw ParamError(spec.name, std::string("expected ") + what + " in " + range_text(spec) +
                                    (spec.unit && *spec.unit ? std::string(" ") + spec.unit : "") +
                                    ", got " + format_number(v));
  }
}

[[noreturn]] void wrong_type(const ParamSpec& spec, const ParamInput& input) {
  throw ParamError(spec.name, std::string("expected ") + expectation(spec.type) + ", got " + describe(input));
}

// Checks one typed value against its declaration; no text is parsed here.
Params::Value check_value(const ParamSpec& spec, const ParamInput& input) {
  using T = ParamInput::Type;
  Params::Value value;
  value.name = spec.name;
  value.type = spec.type;
  switch (spec.type) {
    case ParamType::Number:
      if (input.type != T::Number) wrong_type(spec, input);
      check_range(spec, input.number, "a number", "a finite number");
      value.number = input.number;
      value.text = format_number(input.number);
      break;
    case ParamType::Integer: {
      const double v = input.number;
      if (input.type != T::Number || !std::isfinite(v) || v != std::floor(v) ||
          v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
        wrong_type(spec, input);
      }
      check_range(spec, v, "an integer", "an integer");
      value.integer = static_cast<int>(v);
      value.number = v;
      value.text = std::to_string(value.integer);
      break;
    }
    case ParamType::Bool:
      if (input.type != T::Bool) wrong_type(spec, input);
      value.boolean = input.boolean;
      value.text = value.boolean ? "true" : "false";
      break;
    case ParamType::String:
      if (input.type != T::String) wrong_type(spec, input);
      value.string = input.string;
      if (spec.choices != nullptr) {
        bool found = false;
        for (const auto& choice : split_choices(spec.choices)) found |= choice == value.string;
        if (!found) {
          throw ParamError(spec.name, std::string("expected one of ") + spec.choices + ", got \"" +
                                          value.string + "\"");
        }
      }
      value.text = value.string;
      break;
    case ParamType::Vector:
      if (input.type != T::NumberList) wrong_type(spec, input);
      for (double v : input.numbers) check_range(spec, v, "numbers", "finite numbers");
      value.vector = input.numbers;
      value.text = list_text(input.numbers);
      if (spec.size != 0 && value.vector.size() != spec.size) {
        throw ParamError(spec.name, "expected a list of " + std::to_string(spec.size) +
                                        " numbers, got " + std::to_string(value.vector.size()));
      }
      break;
  }
  return value;
}

const ParamSpec* find_spec(const PluginInfo& info, const std::string& key) {
  for (std::size_t p = 0; p < info.param_count; ++p) {
    if (key == info.params[p].name) return &info.params[p];
  }
  return nullptr;
}

// YAML text -> a typed value; with the parameter's declaration a map or an
// empty value is refused in its terms ("expected a number, got nothing").
ParamInput parse_text(const std::string& key, const std::string& raw, const ParamSpec* spec) {
  YAML::Node node;
  try {
    node = YAML::Load(raw);
  } catch (const YAML::Exception& e) {
    throw ParamError(key, "not valid YAML (" + e.msg + "): \"" + raw + "\"");
  }
  ParamInput in;
  const std::string expected = std::string("expected ") + (spec ? expectation(spec->type) : "a parameter value");
  if (node.IsNull()) {
    if (spec != nullptr && spec->type != ParamType::String) throw ParamError(key, expected + ", got nothing");
    return in;  // an empty String
  }
  if (node.IsMap()) throw ParamError(key, expected + ", got a map " + raw);
  if (node.IsSequence()) {
    in.type = ParamInput::Type::NumberList;
    for (std::size_t i = 0; i < node.size(); ++i) {
      double v;
      if (!parse_double(node[i], v)) {
        throw ParamError(key, "expected a list of numbers, element " + std::to_string(i) + " is \"" +
                                  YAML::Dump(node[i]) + "\"");
      }
      in.numbers.push_back(v);
    }
    return in;
  }
  const std::string& s = node.Scalar();
  const bool quoted = node.Tag() == "!";
  if (!quoted && parse_double(node, in.number)) {
    in.type = ParamInput::Type::Number;
  } else if (!quoted && (s == "true" || s == "True" || s == "TRUE" || s == "false" || s == "False" ||
                         s == "FALSE")) {
    in.type = ParamInput::Type::Bool;
    in.boolean = s[0] == 't' || s[0] == 'T';
  } else {
    in.string = s;
  }
  return in;
}

}  // namespace

ParamInput parse_param_text(const std::string& key, const std::string& raw) {
  return parse_text(key, raw, nullptr);
}

Params make_params(const PluginInfo& info, const std::vector<std::pair<std::string, ParamInput>>& given) {
  // unknown and repeated keys first: a typo should not hide behind a type error
  for (std::size_t i = 0; i < given.size(); ++i) {
    const std::string& key = given[i].first;
    if (find_spec(info, key) == nullptr) {
      std::string names;
      for (std::size_t p = 0; p < info.param_count; ++p) {
        names += (p ? ", " : "") + std::string(info.params[p].name);
      }
      throw ParamError(key, std::string("unknown parameter of ") + to_string(info.kind) + " '" +
                                info.name + "' (" +
                                (info.param_count ? "declared: " + names : "it has none") + ")");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (given[j].first == key) throw ParamError(key, "given twice");
    }
  }
  Params params;
  params.kind_ = info.kind;
  params.plugin_ = info.name;
  for (std::size_t p = 0; p < info.param_count; ++p) {
    const ParamSpec& spec = info.params[p];
    const ParamInput* value = nullptr;
    for (const auto& [key, v] : given) {
      if (key == spec.name) value = &v;
    }
    if (value != nullptr) {
      params.values_.push_back(check_value(spec, *value));
      continue;
    }
    try {
      // the schema's defaults are YAML text in the plugin's constant array
      const std::string text = spec.default_value ? spec.default_value : "";
      params.values_.push_back(check_value(spec, parse_text(spec.name, text, &spec)));
    } catch (const ParamError& e) {
      // a default that fails its own schema is the plugin author's bug
      throw ParamError(spec.name, "invalid default in the plugin's schema: " + e.message());
    }
  }
  return params;
}

Params make_params(const PluginInfo& info, const std::vector<std::pair<std::string, std::string>>& raw) {
  std::vector<std::pair<std::string, ParamInput>> typed;
  typed.reserve(raw.size());
  for (const auto& [key, text] : raw) typed.emplace_back(key, parse_text(key, text, find_spec(info, key)));
  return make_params(info, typed);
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
