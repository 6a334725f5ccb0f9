#pragma once
// Internal to engine/scenario: the archives that read a scenario tree
// through the structs' visit() (archive.h): KeyList collects the keys a block
// allows; BlockReader reads one mapping block: its type, then its keys
// (unknown and misplaced keys first: a typo should not hide behind a type
// error), then each field in visit order, so that the first error in the
// file's order of fields is the one reported.

#include <concepts>
#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "vsnet/scenario/scenario.h"
#include "vsnet/scenario/yaml_reader.h"

namespace vsnet::scenario_detail {

/// The key path a message names: `path`, or `variants.NAME.path` when the
/// value at `mark` was written in variant NAME's overrides.
std::string shown_path(std::string_view path, const SourceMark& mark);

/// [a-z0-9_-]+: a scenario or variant name (output folders are named after it).
bool is_valid_name(const std::string& s);

/// The keys a visit names, in visit order.
class KeyList {
 public:
  template <class T>
  void operator()(std::string_view key, T&, const Field& = {}) {
    add(key);
  }
  template <class Fields>
  void block(std::string_view key, Fields&&) {
    add(key);
  }
  template <class E>
  void choice(E&,
              std::initializer_list<std::pair<std::string_view, std::type_identity_t<E>>> options) {
    for (const auto& option : options) add(option.first);
  }
  template <class T>
  void one_or_list(std::string_view one, std::string_view many, std::vector<T>&, const Field&) {
    add(one);
    add(many);
  }
  void reserved(std::string_view key) { add(key); }

  bool has(std::string_view key) const;
  /// "a, b, c", for messages.
  std::string joined() const;

 private:
  void add(std::string_view key);
  std::vector<std::string_view> keys_;
};

/// A config struct with a visit().
template <class T>
concept Visitable = requires(T& value, KeyList& keys) { value.visit(keys); };

class BlockReader;

/// The checks that span the fields of one block, run when it has been read;
/// a block without such checks has none.
template <class T>
void check_block(const T&, const BlockReader&) {}
void check_block(const MapConfig::Bounds& bounds, const BlockReader& block);
void check_block(const MapConfig& map, const BlockReader& block);
void check_block(const Motion& motion, const BlockReader& block);
/// Also fills each keyframe's left-out rpy with the previous orientation.
void check_block(ObstacleConfig& obstacle, const BlockReader& block);

/// One mapping block of the scenario tree, read into a config struct.
class BlockReader {
 public:
  /// Reads the mapping `node` at `path` into `value`. A null `node` (or a
  /// null node: `key:` with nothing after it) is an absent block, which
  /// `fallback` marks; every field then keeps its default. `whole`: the
  /// block is required, and so are its Need::WithBlock fields.
  template <Visitable T>
  static void read(const YamlNode* node, const std::string& path, const ReadContext& ctx,
                   const SourceMark& fallback, bool whole, T& value) {
    read_fields(node, path, ctx, fallback, whole, [&value](auto& a) { value.visit(a); },
                [&value](const BlockReader& block) { check_block(value, block); });
  }

  template <class T>
  void operator()(std::string_view key, T& value, const Field& field = {}) {
    read_value(get(key, field), path(key), value, field);
  }
  template <class Fields>
  void block(std::string_view key, Fields&& fields) {
    read_fields(get(key, {}), path(key), ctx_, mark_, false, fields, [](const BlockReader&) {});
  }
  template <class E>
  void choice(E& kind,
              std::initializer_list<std::pair<std::string_view, std::type_identity_t<E>>> options) {
    std::vector<std::string_view> keys;
    for (const auto& option : options) keys.push_back(option.first);
    kind = options.begin()[choose(keys)].second;
  }
  template <Visitable T>
  void one_or_list(std::string_view one, std::string_view many, std::vector<T>& list,
                   const Field& field);
  void reserved(std::string_view) {}  // read before the visit

  const std::string& path() const { return path_; }
  /// Whether the block was written (not absent, not null).
  bool present() const { return node_ != nullptr; }
  std::string path(std::string_view key) const { return join_path(path_, key); }
  const ReadContext& ctx() const { return ctx_; }
  /// Throws the error `what` at `at`, naming `key_path` as shown_path() does.
  [[noreturn]] void fail(const SourceMark& at, std::string_view key_path,
                         std::string_view what) const;

 private:
  BlockReader(const YamlNode* node, std::string path, const ReadContext& ctx,
              const SourceMark& fallback, bool whole);

  template <class Fields, class Check>
  static void read_fields(const YamlNode* node, const std::string& path, const ReadContext& ctx,
                          const SourceMark& fallback, bool whole, Fields&& fields,
                          Check&& check) {
    BlockReader block(node, path, ctx, fallback, whole);
    KeyList keys;
    fields(keys);
    block.check_keys(keys);
    fields(block);
    check(block);
  }

  void check_keys(const KeyList& keys) const;
  const YamlEntry* entry(std::string_view key) const;
  /// The value at `key`; nullptr when missing (its default then takes the
  /// block's mark), an error when `field` needs it.
  const YamlNode* get(std::string_view key, const Field& field) const;
  /// The index of the one key of `keys` given; an error for none or two.
  std::size_t choose(const std::vector<std::string_view>& keys) const;
  /// The sequence at `path` (nullptr: absent or null, the list stays empty).
  const YamlNode* list_node(const YamlNode* node, const std::string& path,
                            const Field& field) const;

  // One value, by its C++ type; `node` is nullptr when the key is missing.
  void read_value(const YamlNode* node, const std::string& path, double& value,
                  const Field& field) const;
  void read_value(const YamlNode* node, const std::string& path, bool& value,
                  const Field& field) const;
  void read_value(const YamlNode* node, const std::string& path, std::int64_t& value,
                  const Field& field) const;
  void read_value(const YamlNode* node, const std::string& path, std::string& value,
                  const Field& field) const;
  void read_value(const YamlNode* node, const std::string& path, Vec3& value,
                  const Field& field) const;
  void read_value(const YamlNode* node, const std::string& path, std::vector<double>& value,
                  const Field& field) const;
  void read_value(const YamlNode* node, const std::string& path, std::vector<Vec3>& value,
                  const Field& field) const;
  void read_value(const YamlNode* node, const std::string& path, std::vector<ParamEntry>& value,
                  const Field& field) const;
  template <Visitable T>
  void read_value(const YamlNode* node, const std::string& path, T& value,
                  const Field& field) const {
    read(node, path, ctx_, mark_, field.need == Need::Required, value);
  }
  template <Visitable T>
  void read_value(const YamlNode* node, const std::string& path, std::vector<T>& list,
                  const Field& field) const;

  /// `read(shown)`: a typed read (yaml_reader.h) of the value at `path`,
  /// which names `shown` (shown_path()) in its messages and records its marks
  /// under it; they are filed under `path` again, where lookups expect them.
  template <class Read>
  auto typed(const YamlNode& node, const std::string& path, Read&& read) const {
    const std::string shown = shown_path(path, node.mark);
    auto value = read(shown);
    if (shown != path && ctx_.marks) refile_marks(shown, path);
    return value;
  }
  void refile_marks(const std::string& shown, const std::string& path) const;
  std::string string_at(const YamlNode& node, const std::string& path) const;

  /// A file path (given, or the default), resolved and checked to exist.
  std::string file_path(const YamlNode* node, const std::string& path,
                        const std::string& fallback) const;
  /// After a list's newest item: its `name` differs from those `seen` (name,
  /// where given); adds it there.
  void check_unique_name(std::vector<std::pair<std::string, SourceMark>>& seen,
                         const std::string& name, const std::string& item_path,
                         std::string_view what) const;

  const YamlNode* node_;  // nullptr: the block is absent
  std::string path_;
  const ReadContext& ctx_;
  SourceMark mark_;  // the block's (or, absent, its parent's)
  bool whole_;
};

template <Visitable T>
void BlockReader::read_value(const YamlNode* node, const std::string& path, std::vector<T>& list,
                             const Field& field) const {
  const YamlNode* items = list_node(node, path, field);
  if (!items) return;
  std::vector<std::pair<std::string, SourceMark>> seen;  // names so far, where given
  for (std::size_t i = 0; i < items->items.size(); ++i) {
    const std::string item_path = index_path(path, i);
    const YamlNode& item = items->items[i];
    read(&item, item_path, ctx_, item.mark, false, list.emplace_back());
    if constexpr (requires { list.back().name; })
      if (!field.unique.empty()) check_unique_name(seen, list.back().name, item_path, field.unique);
  }
}

template <Visitable T>
void BlockReader::one_or_list(std::string_view one, std::string_view many, std::vector<T>& list,
                              const Field& field) {
  const YamlEntry* single = entry(one);
  const YamlEntry* several = entry(many);
  if (single && several) {
    const YamlEntry* second = single->key_mark.line > several->key_mark.line ? single : several;
    fail(second->key_mark, path(second->key),
         "expected either " + std::string(one) + " or " + std::string(many) + ", got both");
  }
  if (!single && !several) {
    if (field.need == Need::Optional) return;
    fail(mark_, path(one), "expected " + std::string(field.what) + " (required), got nothing");
  }
  if (single) {
    list.assign(1, T{});
    read(&single->value, path(one), ctx_, single->key_mark, false, list[0]);
    return;
  }
  const YamlNode& items = several->value;
  if (items.kind != YamlNode::Kind::Sequence || items.items.empty())
    fail(items.mark, path(many),
         "expected a non-empty list of " + std::string(many) + ", got " + describe(items));
  ctx_.record(path(many), items.mark);
  list.clear();
  for (std::size_t i = 0; i < items.items.size(); ++i)
    read(&items.items[i], index_path(path(many), i), ctx_, items.mark, false, list.emplace_back());
}

}  // namespace vsnet::scenario_detail
