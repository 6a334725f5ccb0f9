// The reading half of the scenario archives: each typed value with the
// message its check gives (the wording the tests/scenarios_bad fixtures fix).

#include "vsnet/scenario/scenario_reader.h"

#include <cmath>
#include <filesystem>

#include "vsnet/common/format_double.h"

namespace vsnet::scenario_detail {
namespace fs = std::filesystem;

namespace {

Bound bound_of(Range range) {
  switch (range) {
    case Range::Positive: return Bound::Positive;
    case Range::NonNegative: return Bound::NonNegative;
    case Range::Any: break;
  }
  return Bound::Any;
}

bool is_yaml_bool(const YamlNode& node) {
  if (node.quoted) return false;
  const std::string& s = node.scalar;
  return s == "true" || s == "True" || s == "TRUE" || s == "false" || s == "False" ||
         s == "FALSE";
}

// A plugin parameter: kept as written (number, bool, string or list of
// numbers) until the runner checks it against the plugin's declaration.
ParamValue read_param(const YamlNode& node, const std::string& path, const ReadContext& ctx) {
  ParamValue v;
  switch (node.kind) {
    case YamlNode::Kind::Scalar: {
      double x;
      const NumberParse number = parse_number(node, x);
      if (number == NumberParse::NonFinite)
        ctx.fail(node.mark, path, "expected a finite number, got " + node.scalar);
      if (number == NumberParse::Ok) {
        v.type = ParamValue::Type::Number;
        v.number = x;
        v.text = format_double(x);  // canonical, so the effective scenario reads back equal
      } else if (is_yaml_bool(node)) {
        v.type = ParamValue::Type::Bool;
        v.boolean = read_bool(node, path, ctx);
        v.text = v.boolean ? "true" : "false";
      } else {
        v.type = ParamValue::Type::String;
        v.text = node.scalar;
      }
      break;
    }
    case YamlNode::Kind::Sequence:
      v.type = ParamValue::Type::NumberList;
      v.numbers = read_numbers(node, path, ctx);
      v.text.assign(1, '[');
      for (std::size_t i = 0; i < v.numbers.size(); ++i) {
        if (i) v.text += ", ";
        append_double(v.text, v.numbers[i]);
      }
      v.text += "]";
      break;
    default:
      ctx.fail(node.mark, path,
               "expected a number, true/false, a string or a list of numbers, got " +
                   describe(node));
  }
  ctx.record(path, node.mark);
  return v;
}

}  // namespace

bool is_valid_name(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-'))
      return false;
  return true;
}

std::string shown_path(std::string_view path, const SourceMark& mark) {
  if (mark.variant.empty()) return std::string(path);
  return join_path(join_path("variants", mark.variant), path);
}

bool KeyList::has(std::string_view key) const {
  for (std::string_view k : keys_)
    if (k == key) return true;
  return false;
}

std::string KeyList::joined() const {
  std::string list;
  for (std::string_view k : keys_) list += (list.empty() ? "" : ", ") + std::string(k);
  return list;
}

void KeyList::add(std::string_view key) {
  if (!has(key)) keys_.push_back(key);
}

BlockReader::BlockReader(const YamlNode* node, std::string path, const ReadContext& ctx,
                         const SourceMark& fallback, bool whole)
    : node_(node), path_(std::move(path)), ctx_(ctx), mark_(node ? node->mark : fallback),
      whole_(whole) {
  // `key:` with nothing after it is a null node: treat it as an empty block.
  if (node_ && node_->kind == YamlNode::Kind::Null) node_ = nullptr;
  if (node_ && node_->kind != YamlNode::Kind::Map)
    fail(node_->mark, path_, "expected a mapping, got " + describe(*node_));
  ctx_.record(path_, mark_);
}

void BlockReader::fail(const SourceMark& at, std::string_view key_path,
                       std::string_view what) const {
  ctx_.fail(at, shown_path(key_path, at), what);
}

void BlockReader::check_keys(const KeyList& keys) const {
  if (!node_) return;
  for (const YamlEntry& e : node_->entries)
    if (!keys.has(e.key))
      fail(e.key_mark, path(e.key),
           "expected one of " + keys.joined() + ", got unknown key \"" + e.key + "\"");
}

const YamlEntry* BlockReader::entry(std::string_view key) const {
  return node_ ? node_->find(key) : nullptr;
}

const YamlNode* BlockReader::get(std::string_view key, const Field& field) const {
  if (const YamlEntry* e = entry(key)) return &e->value;
  ctx_.record(path(key), mark_);
  if (field.need == Need::Required || (field.need == Need::WithBlock && whole_))
    fail(mark_, path(key), "expected " + std::string(field.what) + " (required), got nothing");
  return nullptr;
}

std::size_t BlockReader::choose(const std::vector<std::string_view>& keys) const {
  std::string names;
  for (std::string_view k : keys) names += (names.empty() ? "" : ", ") + std::string(k);
  const YamlEntry* chosen = nullptr;
  std::size_t index = 0;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const YamlEntry* e = entry(keys[i]);
    if (!e) continue;
    if (chosen)
      fail(e->key_mark, path(keys[i]),
           "expected exactly one of " + names + ", got " + chosen->key + " and " + e->key);
    chosen = e;
    index = i;
  }
  if (!chosen) fail(mark_, path_, "expected exactly one of " + names + ", got none");
  return index;
}

const YamlNode* BlockReader::list_node(const YamlNode* node, const std::string& path,
                                       const Field& field) const {
  if (!node || node->kind == YamlNode::Kind::Null) return nullptr;
  if (node->kind != YamlNode::Kind::Sequence)
    fail(node->mark, path, "expected " + std::string(field.what) + ", got " + describe(*node));
  ctx_.record(path, node->mark);
  return node;
}

void BlockReader::read_value(const YamlNode* node, const std::string& path, double& value,
                             const Field& field) const {
  if (node)
    value = typed(*node, path, [&](const std::string& shown) {
      return read_number(*node, shown, ctx_, bound_of(field.range), field.unit);
    });
}

void BlockReader::read_value(const YamlNode* node, const std::string& path, bool& value,
                             const Field&) const {
  if (node)
    value = typed(*node, path,
                  [&](const std::string& shown) { return read_bool(*node, shown, ctx_); });
}

void BlockReader::read_value(const YamlNode* node, const std::string& path, std::int64_t& value,
                             const Field& field) const {
  if (!node) return;
  const double x = typed(*node, path, [&](const std::string& shown) {
    return read_number(*node, shown, ctx_, bound_of(field.range));
  });
  // 9e15 < 2^53: every whole number up to it is exact in a double
  if (x != std::floor(x) || x > 9e15)
    fail(node->mark, path, "expected a whole number, got " + node->scalar);
  value = static_cast<std::int64_t>(x);
}

void BlockReader::read_value(const YamlNode* node, const std::string& path, std::string& value,
                             const Field& field) const {
  if (field.text == Text::File) {
    value = file_path(node, path, value);
    return;
  }
  if (node) value = string_at(*node, path);
  const SourceMark& at = node ? node->mark : mark_;
  if (field.text == Text::OptionalFile && !value.empty()) value = file_path(node, path, "");
  if (field.text == Text::Name && !is_valid_name(value))
    fail(at, path, "expected a name of [a-z0-9_-]+, got \"" + value + "\"");
  if (!field.non_empty.empty() && value.empty())
    fail(at, path, "expected " + std::string(field.non_empty) + ", got \"\"");
  if (field.text == Text::PluginName &&
      (value.find('/') != std::string::npos || (value.size() >= 3 && value.ends_with(".so"))))
    fail(at, path,
         "expected a plugin name (found on the plugin path), got a path \"" + value + "\"");
}

void BlockReader::read_value(const YamlNode* node, const std::string& path, Vec3& value,
                             const Field& field) const {
  if (node)
    value = typed(*node, path, [&](const std::string& shown) {
      return read_vec3(*node, shown, ctx_, bound_of(field.range), field.unit);
    });
  if (!field.unit_vector) return;
  const double norm = std::sqrt(value[0] * value[0] + value[1] * value[1] + value[2] * value[2]);
  if (!(norm > 1e-12))
    fail(ctx_.lookup(path), path, "expected a non-zero vector, got [0, 0, 0]");
  // Leave an already-unit vector alone, so that re-loading the effective
  // scenario gives the same bits.
  if (std::abs(norm - 1.0) > 1e-12)
    for (double& x : value) x /= norm;
}

void BlockReader::read_value(const YamlNode* node, const std::string& path,
                             std::vector<double>& value, const Field& field) const {
  if (!node) return;
  value = typed(*node, path,
                [&](const std::string& shown) { return read_numbers(*node, shown, ctx_); });
  if (!field.non_empty.empty() && value.empty())
    fail(node->mark, path, "expected " + std::string(field.non_empty) + ", got an empty list");
}

void BlockReader::read_value(const YamlNode* node, const std::string& path,
                             std::vector<Vec3>& value, const Field& field) const {
  const YamlNode* items = list_node(node, path, field);
  if (!items) return;
  for (std::size_t i = 0; i < items->items.size(); ++i) {
    const YamlNode& item = items->items[i];
    value.push_back(typed(item, index_path(path, i),
                          [&](const std::string& shown) { return read_vec3(item, shown, ctx_); }));
  }
}

void BlockReader::read_value(const YamlNode* node, const std::string& path,
                             std::vector<ParamEntry>& value, const Field&) const {
  if (!node || node->kind == YamlNode::Kind::Null) return;
  if (node->kind != YamlNode::Kind::Map)
    fail(node->mark, path, "expected a mapping of parameters, got " + describe(*node));
  ctx_.record(path, node->mark);
  for (const YamlEntry& e : node->entries) {
    const std::string key_path = join_path(path, e.key);
    value.push_back(
        {e.key,
         typed(e.value, key_path,
               [&](const std::string& shown) { return read_param(e.value, shown, ctx_); }),
         key_path, e.key_mark, e.value.mark});
  }
}

std::string BlockReader::file_path(const YamlNode* node, const std::string& path,
                                   const std::string& fallback) const {
  const std::string given =
      node ? string_at(*node, path) : fallback;
  const SourceMark& at = node ? node->mark : mark_;
  if (given.empty()) fail(at, path, "expected a file path, got an empty string");
  fs::path resolved(given);
  if (given.starts_with(kBundledPrefix))
    resolved = fs::path(bundled_asset_dir()) / given.substr(kBundledPrefix.size());
  else if (resolved.is_relative())
    resolved = fs::path(ctx_.dir) / resolved;
  resolved = resolved.lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec))
    fail(at, path,
         "expected an existing file, got \"" + given + "\" (" +
             (fs::exists(resolved, ec) ? "not a regular file: " : "no such file: ") +
             resolved.string() + ")");
  return resolved.string();
}

std::string BlockReader::string_at(const YamlNode& node, const std::string& path) const {
  return typed(node, path,
               [&](const std::string& shown) { return read_string(node, shown, ctx_); });
}

void BlockReader::refile_marks(const std::string& shown, const std::string& path) const {
  std::map<std::string, SourceMark>& marks = *ctx_.marks;
  for (auto it = marks.lower_bound(shown); it != marks.end() && it->first.starts_with(shown);) {
    const std::string rest = it->first.substr(shown.size());  // "", "[2]" or ".key"
    if (!rest.empty() && rest[0] != '[' && rest[0] != '.') {
      ++it;
      continue;
    }
    marks[path + rest] = it->second;
    it = marks.erase(it);
  }
}

void BlockReader::check_unique_name(std::vector<std::pair<std::string, SourceMark>>& seen,
                                    const std::string& name, const std::string& item_path,
                                    std::string_view what) const {
  const std::string name_path = join_path(item_path, "name");
  const SourceMark at = ctx_.lookup(name_path);
  for (const auto& [earlier, first] : seen)
    if (earlier == name)
      fail(at, name_path,
           "expected a unique " + std::string(what) + ", got \"" + name +
               "\" again (first at line " + std::to_string(first.line) + ")");
  seen.emplace_back(name, at);
}

}  // namespace vsnet::scenario_detail
