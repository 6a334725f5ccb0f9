#include "vsnet/scenario/yaml_reader.h"

#include <charconv>
#include <cmath>
#include <filesystem>

#include <yaml-cpp/yaml.h>

namespace vsnet::scenario_detail {
namespace fs = std::filesystem;

YamlEntry* YamlNode::find(std::string_view key) {
  for (YamlEntry& e : entries)
    if (e.key == key) return &e;
  return nullptr;
}

const YamlEntry* YamlNode::find(std::string_view key) const {
  return const_cast<YamlNode*>(this)->find(key);
}

std::string format_message(const std::string& file, const SourceMark& mark,
                           std::string_view key_path, std::string_view what) {
  std::string out;
  if (!mark.set_arg.empty())
    out = "--set " + mark.set_arg + ": ";
  else if (mark.line > 0)
    out = file + ":" + std::to_string(mark.line) + ":" + std::to_string(mark.column) + ": ";
  else
    out = file + ": ";
  if (!key_path.empty()) out.append(key_path).append(": ");
  out.append(what);
  return out;
}

void ReadContext::fail(const SourceMark& mark, std::string_view path,
                       std::string_view what) const {
  throw ScenarioError(format_message(file, mark, path, what));
}

void ReadContext::record(const std::string& path, const SourceMark& mark) const {
  if (marks) (*marks)[path] = mark;
}

SourceMark lookup_mark(const std::map<std::string, SourceMark>& marks, std::string p) {
  while (!p.empty()) {
    if (auto it = marks.find(p); it != marks.end()) return it->second;
    const std::size_t cut = p.find_last_of(".[");
    p.resize(cut == std::string::npos ? 0 : cut);
  }
  return {};
}

namespace {

SourceMark mark_of(const YAML::Mark& m, const std::string& set_arg) {
  if (!set_arg.empty()) return {0, 0, set_arg};
  if (m.is_null()) return {};
  return {m.line + 1, m.column + 1, ""};
}

// yaml-cpp keeps an alias as a second reference to its anchor's node: the
// tree it returns is a graph, which may share a node many times over (a
// 600-byte "alias bomb" expands to billions) or contain itself (an alias
// inside its own anchor). Converting it to our tree expands every alias, so
// the conversion is bounded: nesting depth, node count, and no node inside
// itself.
struct ConvertBudget {
  std::size_t nodes = 0;
  std::vector<YAML::Node> ancestors;  // the nodes being converted, outermost first
};

YamlNode convert(const YAML::Node& in, const std::string& file, const std::string& set_arg,
                 const std::string& path, ConvertBudget& budget);

// Converts a child of the node on top of budget.ancestors.
YamlNode convert_child(const YAML::Node& child, const std::string& file, const std::string& set_arg,
                       const std::string& path, ConvertBudget& budget) {
  const SourceMark mark = mark_of(child.Mark(), set_arg);
  for (const YAML::Node& a : budget.ancestors)
    if (a.is(child))
      throw ScenarioError(format_message(file, mark, path,
                                         "expected an alias to a node outside itself, got an alias cycle"));
  if (budget.ancestors.size() >= kMaxYamlDepth)
    throw ScenarioError(format_message(file, mark, path,
                                       "expected YAML nested at most " + std::to_string(kMaxYamlDepth) +
                                           " levels deep, got deeper"));
  return convert(child, file, set_arg, path, budget);
}

// `path` is the key path of `in`, for the duplicate-key message.
YamlNode convert(const YAML::Node& in, const std::string& file, const std::string& set_arg,
                 const std::string& path, ConvertBudget& budget) {
  YamlNode out;
  out.mark = mark_of(in.Mark(), set_arg);
  if (++budget.nodes > kMaxYamlNodes)
    throw ScenarioError(format_message(file, out.mark, path,
                                       "expected at most " + std::to_string(kMaxYamlNodes) +
                                           " values with every alias expanded, got more"));
  budget.ancestors.push_back(in);
  switch (in.Type()) {
    case YAML::NodeType::Scalar:
      out.kind = YamlNode::Kind::Scalar;
      out.scalar = in.Scalar();
      // yaml-cpp tags plain scalars "?"; quoted ones "!" (or an explicit tag).
      out.quoted = in.Tag() != "?";
      break;
    case YAML::NodeType::Sequence:
      out.kind = YamlNode::Kind::Sequence;
      for (const YAML::Node& item : in)
        out.items.push_back(convert_child(item, file, set_arg, index_path(path, out.items.size()), budget));
      break;
    case YAML::NodeType::Map:
      out.kind = YamlNode::Kind::Map;
      for (const auto& kv : in) {
        SourceMark key_mark = mark_of(kv.first.Mark(), set_arg);
        if (!kv.first.IsScalar())
          throw ScenarioError(format_message(file, key_mark, "",
                                             "expected a plain key, got a complex key"));
        const std::string key = kv.first.Scalar();
        // yaml-cpp keeps both copies of a repeated key; a second one is a typo.
        if (const YamlEntry* first = out.find(key))
          throw ScenarioError(format_message(
              file, key_mark, join_path(path, key),
              "expected each key once, got it again (first at line " +
                  std::to_string(first->key_mark.line) + ")"));
        out.entries.push_back(
            {key, key_mark, convert_child(kv.second, file, set_arg, join_path(path, key), budget)});
      }
      break;
    default:  // Null, Undefined
      break;
  }
  budget.ancestors.pop_back();
  return out;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// The YAML 1.2 core-schema spellings of infinity and NaN.
bool is_yaml_nonfinite(std::string_view s) {
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.remove_prefix(1);
  return s == ".inf" || s == ".Inf" || s == ".INF" || s == ".nan" || s == ".NaN" ||
         s == ".NAN";
}

}  // namespace

NumberParse parse_number(const YamlNode& node, double& out) {
  if (node.kind != YamlNode::Kind::Scalar || node.quoted) return NumberParse::NotNumber;
  std::string_view s = node.scalar;
  if (is_yaml_nonfinite(s)) return NumberParse::NonFinite;
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);  // from_chars rejects a leading '+'
  if (s.empty()) return NumberParse::NotNumber;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  if (ec != std::errc() || end != s.data() + s.size()) return NumberParse::NotNumber;
  return std::isfinite(out) ? NumberParse::Ok : NumberParse::NonFinite;
}

YamlNode parse_yaml(const std::string& text, const std::string& file,
                    const std::string& set_arg) {
  if (text.size() > kMaxYamlBytes)
    throw ScenarioError(format_message(file, mark_of(YAML::Mark::null_mark(), set_arg), "",
                                       "expected at most " + std::to_string(kMaxYamlBytes) +
                                           " bytes of YAML, got " + std::to_string(text.size())));
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(format_message(file, mark_of(e.mark, set_arg), "",
                                       "expected valid YAML, got a syntax error: " + e.msg));
  }
  ConvertBudget budget;
  return convert(root, file, set_arg, "", budget);
}

void deep_merge(YamlNode& base, const YamlNode& over) {
  if (base.kind != YamlNode::Kind::Map || over.kind != YamlNode::Kind::Map) {
    base = over;
    return;
  }
  for (const YamlEntry& e : over.entries) {
    if (YamlEntry* mine = base.find(e.key))
      deep_merge(mine->value, e.value);
    else
      base.entries.push_back(e);
  }
}

std::string describe(const YamlNode& node) {
  switch (node.kind) {
    case YamlNode::Kind::Null:
      return "nothing";
    case YamlNode::Kind::Scalar: {
      double x;
      if (parse_number(node, x) != NumberParse::NotNumber) return node.scalar;
      return quote(node.scalar);
    }
    case YamlNode::Kind::Sequence:
      return node.items.empty() ? "an empty list" : "a list of " + std::to_string(node.items.size());
    case YamlNode::Kind::Map:
      return "a mapping";
  }
  return "?";
}

std::string join_path(std::string_view parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  return std::string(parent) + "." + std::string(key);
}

std::string index_path(std::string_view parent, std::size_t index) {
  return std::string(parent) + "[" + std::to_string(index) + "]";
}

double read_number(const YamlNode& node, const std::string& path, const ReadContext& ctx,
                   Bound bound, std::string_view unit) {
  const std::string u = unit.empty() ? "" : " " + std::string(unit);
  const std::string expected = bound == Bound::Positive      ? "a positive number"
                               : bound == Bound::NonNegative ? "a number >= 0"
                                                             : "a number";
  double x = 0;
  const NumberParse parsed = parse_number(node, x);
  if (parsed == NumberParse::NonFinite)
    ctx.fail(node.mark, path, "expected a finite number" + u + ", got " + describe(node));
  const bool in_range = bound == Bound::Positive      ? x > 0
                        : bound == Bound::NonNegative ? x >= 0
                                                      : true;
  if (parsed == NumberParse::NotNumber || !in_range)
    ctx.fail(node.mark, path, "expected " + expected + u + ", got " + describe(node));
  ctx.record(path, node.mark);
  return x;
}

bool read_bool(const YamlNode& node, const std::string& path, const ReadContext& ctx) {
  // Only the YAML 1.2 spellings: "yes"/"on" are strings, not booleans.
  if (node.kind == YamlNode::Kind::Scalar && !node.quoted) {
    const std::string& s = node.scalar;
    ctx.record(path, node.mark);
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  ctx.fail(node.mark, path, "expected true or false, got " + describe(node));
}

std::string read_string(const YamlNode& node, const std::string& path, const ReadContext& ctx) {
  if (node.kind != YamlNode::Kind::Scalar)
    ctx.fail(node.mark, path, "expected a string, got " + describe(node));
  ctx.record(path, node.mark);
  return node.scalar;
}

std::vector<double> read_numbers(const YamlNode& node, const std::string& path,
                                 const ReadContext& ctx) {
  if (node.kind != YamlNode::Kind::Sequence)
    ctx.fail(node.mark, path, "expected a list of numbers, got " + describe(node));
  ctx.record(path, node.mark);
  std::vector<double> out;
  for (std::size_t i = 0; i < node.items.size(); ++i)
    out.push_back(read_number(node.items[i], index_path(path, i), ctx));
  return out;
}

Vec3 read_vec3(const YamlNode& node, const std::string& path, const ReadContext& ctx,
               Bound bound, std::string_view unit) {
  if (node.kind != YamlNode::Kind::Sequence)
    ctx.fail(node.mark, path, "expected a list of 3 numbers, got " + describe(node));
  if (node.items.size() != 3)
    ctx.fail(node.mark, path,
             "expected 3 numbers, got " + std::to_string(node.items.size()));
  ctx.record(path, node.mark);
  Vec3 out;
  for (std::size_t i = 0; i < 3; ++i)
    out[i] = read_number(node.items[i], index_path(path, i), ctx, bound, unit);
  return out;
}

MapReader::MapReader(const YamlNode* node, std::string path, const ReadContext& ctx,
                     std::initializer_list<std::string_view> allowed, const SourceMark& fallback)
    : node_(node), path_(std::move(path)), ctx_(ctx), mark_(node ? node->mark : fallback) {
  // `key:` with nothing after it is a null node: treat it as an empty block.
  if (node_ && node_->kind == YamlNode::Kind::Null) node_ = nullptr;
  if (node_ && node_->kind != YamlNode::Kind::Map)
    ctx_.fail(node_->mark, path_, "expected a mapping, got " + describe(*node_));
  ctx_.record(path_, mark_);
  if (!node_) return;
  for (const YamlEntry& e : node_->entries) {
    bool known = false;
    for (std::string_view a : allowed) known = known || a == e.key;
    if (known) continue;
    std::string list;
    for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    ctx_.fail(e.key_mark, join_path(path_, e.key),
              "expected one of " + list + ", got unknown key \"" + e.key + "\"");
  }
}

const YamlEntry* MapReader::entry(std::string_view key) const {
  return node_ ? node_->find(key) : nullptr;
}

const YamlNode* MapReader::get(std::string_view key) const {
  const YamlEntry* e = entry(key);
  if (!e) ctx_.record(path(key), mark_);
  return e ? &e->value : nullptr;
}

const YamlNode& MapReader::require(std::string_view key, std::string_view expects) const {
  const YamlNode* v = get(key);
  if (!v)
    ctx_.fail(mark_, path(key),
              "expected " + std::string(expects) + " (required), got nothing");
  return *v;
}

MapReader MapReader::map(std::string_view key,
                         std::initializer_list<std::string_view> allowed) const {
  return MapReader(get(key), path(key), ctx_, allowed, mark_);
}

double MapReader::number(std::string_view key, double fallback, Bound bound,
                         std::string_view unit) const {
  const YamlNode* v = get(key);
  return v ? read_number(*v, path(key), ctx_, bound, unit) : fallback;
}

bool MapReader::boolean(std::string_view key, bool fallback) const {
  const YamlNode* v = get(key);
  return v ? read_bool(*v, path(key), ctx_) : fallback;
}

std::string MapReader::string(std::string_view key, const std::string& fallback) const {
  const YamlNode* v = get(key);
  return v ? read_string(*v, path(key), ctx_) : fallback;
}

Vec3 MapReader::vec3(std::string_view key, const Vec3& fallback, Bound bound) const {
  const YamlNode* v = get(key);
  return v ? read_vec3(*v, path(key), ctx_, bound) : fallback;
}

Pose MapReader::pose(std::string_view key, const Pose& fallback, bool required) const {
  const YamlNode* v = required ? &require(key, "a pose {xyz, rpy}") : get(key);
  MapReader m(v, path(key), ctx_, {"xyz", "rpy"}, mark_);
  if (required) {
    return {read_vec3(m.require("xyz", "3 numbers [m]"), m.path("xyz"), ctx_),
            read_vec3(m.require("rpy", "3 numbers [rad]"), m.path("rpy"), ctx_)};
  }
  return {m.vec3("xyz", fallback.xyz), m.vec3("rpy", fallback.rpy)};
}

std::string MapReader::file(std::string_view key, const std::string& fallback) const {
  const YamlNode* v = get(key);
  const std::string p = path(key);
  const std::string given = v ? read_string(*v, p, ctx_) : fallback;
  const SourceMark& at = v ? v->mark : mark_;
  if (given.empty()) ctx_.fail(at, p, "expected a file path, got an empty string");
  fs::path resolved(given);
  if (resolved.is_relative()) resolved = fs::path(ctx_.dir) / resolved;
  resolved = resolved.lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec))
    ctx_.fail(at, p,
              "expected an existing file, got \"" + given + "\" (" +
                  (fs::exists(resolved, ec) ? "not a regular file: " : "no such file: ") +
                  resolved.string() + ")");
  return resolved.string();
}

}  // namespace vsnet::scenario_detail
