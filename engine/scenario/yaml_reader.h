#pragma once
// Internal to engine/scenario: a YAML tree that remembers where each value
// came from (file mark or --set argument), and the one typed reader every
// scenario block is parsed with. The tree is ours rather than yaml-cpp's so
// that merging variants and --set overrides cannot lose those marks.

#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "vsnet/scenario/scenario.h"

namespace vsnet::scenario_detail {

struct YamlEntry;

struct YamlNode {
  enum class Kind { Null, Scalar, Sequence, Map };
  Kind kind = Kind::Null;
  std::string scalar;
  bool quoted = false;             // quoted (or tagged) scalars are strings, never numbers
  std::vector<YamlNode> items;     // Sequence
  std::vector<YamlEntry> entries;  // Map, in file order
  SourceMark mark;

  YamlEntry* find(std::string_view key);
  const YamlEntry* find(std::string_view key) const;
};

struct YamlEntry {
  std::string key;
  SourceMark key_mark;
  YamlNode value;
};

/// Bounds on a scenario's YAML: its size, how deep it nests, and how many
/// values it holds once every alias is expanded (aliases may not form cycles).
inline constexpr std::size_t kMaxYamlBytes = 8u << 20;
inline constexpr std::size_t kMaxYamlDepth = 64;
inline constexpr std::size_t kMaxYamlNodes = 500'000;

/// Parses YAML text. With `set_arg`, every node is marked as coming from that
/// --set argument. Throws ScenarioError on a syntax error, a duplicate key or
/// a bound above exceeded.
YamlNode parse_yaml(const std::string& text, const std::string& file,
                    const std::string& set_arg = "");

/// Mappings merge key by key, recursively; anything else replaces.
void deep_merge(YamlNode& base, const YamlNode& over);

/// `FILE:LINE:COL: key.path: what` (or `--set k=v: key.path: what`).
std::string format_message(const std::string& file, const SourceMark& mark,
                           std::string_view key_path, std::string_view what);

/// The "got ..." part of a message: `"fast"`, `-1`, `a list of 2`, `a mapping`.
std::string describe(const YamlNode& node);

/// "a.b" + "c" -> "a.b.c"; "" + "c" -> "c".
std::string join_path(std::string_view parent, std::string_view key);
std::string index_path(std::string_view parent, std::size_t index);

/// The mark of `path` in `marks`, else of its nearest recorded parent, else {}.
SourceMark lookup_mark(const std::map<std::string, SourceMark>& marks, std::string path);

/// What every reader needs: the file (for messages and relative paths) and
/// the table of marks being filled.
struct ReadContext {
  std::string file;  // as given, for messages
  std::string dir;   // absolute folder relative paths resolve against
  std::map<std::string, SourceMark>* marks = nullptr;

  [[noreturn]] void fail(const SourceMark& mark, std::string_view path,
                         std::string_view what) const;
  void record(const std::string& path, const SourceMark& mark) const;
  /// The recorded mark of `path` or of its nearest recorded parent.
  SourceMark lookup(const std::string& path) const { return lookup_mark(*marks, path); }
};

enum class Bound { Any, Positive, NonNegative };

// Typed reads of one value; each checks the type and records the mark.
double read_number(const YamlNode& node, const std::string& path, const ReadContext& ctx,
                   Bound bound = Bound::Any, std::string_view unit = "");
bool read_bool(const YamlNode& node, const std::string& path, const ReadContext& ctx);
std::string read_string(const YamlNode& node, const std::string& path, const ReadContext& ctx);
std::vector<double> read_numbers(const YamlNode& node, const std::string& path,
                                 const ReadContext& ctx);
Vec3 read_vec3(const YamlNode& node, const std::string& path, const ReadContext& ctx,
               Bound bound = Bound::Any, std::string_view unit = "");
enum class NumberParse { Ok, NotNumber, NonFinite };
/// Reads a plain scalar as a YAML number (quoted scalars are never numbers).
NumberParse parse_number(const YamlNode& node, double& out);

/// A mapping block: checks the node is a mapping (a null one counts as empty)
/// whose keys are all `allowed`, then reads fields with defaults.
class MapReader {
 public:
  /// `node` may be null (block absent): `fallback` is then its mark.
  MapReader(const YamlNode* node, std::string path, const ReadContext& ctx,
            std::initializer_list<std::string_view> allowed, const SourceMark& fallback);

  const std::string& path() const { return path_; }
  const SourceMark& mark() const { return mark_; }
  const ReadContext& ctx() const { return ctx_; }
  std::string path(std::string_view key) const { return join_path(path_, key); }

  /// The value at `key`, or nullptr (its default's mark is recorded as ours).
  const YamlNode* get(std::string_view key) const;
  const YamlEntry* entry(std::string_view key) const;
  /// The value at `key`; a missing one is an error (`expects` says what it should be).
  const YamlNode& require(std::string_view key, std::string_view expects) const;
  /// A nested block.
  MapReader map(std::string_view key, std::initializer_list<std::string_view> allowed) const;

  double number(std::string_view key, double fallback, Bound bound = Bound::Any,
                std::string_view unit = "") const;
  bool boolean(std::string_view key, bool fallback) const;
  std::string string(std::string_view key, const std::string& fallback) const;
  Vec3 vec3(std::string_view key, const Vec3& fallback, Bound bound = Bound::Any) const;
  /// {xyz, rpy}; with `required`, both must be given.
  Pose pose(std::string_view key, const Pose& fallback, bool required = false) const;
  /// A file path, resolved against the scenario's folder; must exist.
  std::string file(std::string_view key, const std::string& fallback) const;

 private:
  const YamlNode* node_;
  std::string path_;
  const ReadContext& ctx_;
  SourceMark mark_;
};

}  // namespace vsnet::scenario_detail
