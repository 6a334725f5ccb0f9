// Scenario loading: parse, apply the variant and the --set overrides to the
// tree, then read it through Scenario::visit() with the BlockReader (which
// checks keys, types and lengths) and the checks that span fields.

#include "vsnet/scenario/scenario.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vsnet/common/format_double.h"
#include "vsnet/scenario/scenario_reader.h"
#include "vsnet/scenario/yaml_reader.h"

namespace vsnet {
namespace fs = std::filesystem;
using namespace scenario_detail;

std::string bundled_urdf_path() { return VSNET_ASSET_DIR "/robots/panda.urdf"; }

// The thesis's pipeline: the one place the default plugin names live.
// The contract's default: the thesis's pipeline (A* on the distance field,
// relaxed B-spline, line-of-sight guidance, the soft QP controller).
const char* default_plugin(Stage stage) {
  switch (stage) {
    // the whole-arm pipeline (issue 15): on unseen scenes (scripts/random_clutter,
    // assets/scenarios/whole_arm/) it reaches more goals than the thesis's, without
    // contact; the thesis pipeline is one pipeline block away (README)
    case Stage::Planner: return "rrt_connect";
    case Stage::Trajectory: return "joint_profile";
    case Stage::Guidance: return "joint_track";
    case Stage::Controller: return "qp_soft";
  }
  return "?";
}

const ParamEntry* PluginConfig::find(std::string_view key) const {
  for (const ParamEntry& p : params)
    if (p.key == key) return &p;
  return nullptr;
}

PluginConfig& PipelineConfig::operator[](Stage stage) {
  switch (stage) {
    case Stage::Planner: return planner;
    case Stage::Trajectory: return trajectory;
    case Stage::Guidance: return guidance;
    case Stage::Controller: break;
  }
  return controller;
}

const PluginConfig& PipelineConfig::operator[](Stage stage) const {
  return const_cast<PipelineConfig&>(*this)[stage];
}

SourceMark Scenario::mark(std::string_view key_path) const {
  return lookup_mark(marks, std::string(key_path));
}

ScenarioError error_at(const Scenario& scenario, const SourceMark& mark,
                       std::string_view key_path, std::string_view what) {
  return ScenarioError(
      format_message(scenario.source_path, mark, shown_path(key_path, mark), what));
}

namespace scenario_detail {

void check_block(const MapConfig::Bounds& bounds, const BlockReader& block) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (bounds.max[i] > bounds.min[i]) continue;
    const std::string p = index_path(block.path("max"), i);
    block.fail(block.ctx().lookup(p), p,
               "expected more than map.bounds.min[" + std::to_string(i) + "] = " +
                   format_double(bounds.min[i]) + ", got " + format_double(bounds.max[i]));
  }
}

// The grid the world module builds covers the bounds with whole voxels.
void check_block(const MapConfig& map, const BlockReader& block) {
  double count = 1;
  std::string dims;
  for (std::size_t i = 0; i < 3; ++i) {
    const double n =
        std::ceil((map.bounds.max[i] - map.bounds.min[i]) / map.voxel_size - 1e-9);
    count *= n;
    dims += (i ? " x " : "") + format_double(n);
  }
  if (count > static_cast<double>(map.max_voxels)) {
    const std::string p = block.path("voxel_size");
    block.fail(block.ctx().lookup(p), p,
               "expected at most map.max_voxels = " + std::to_string(map.max_voxels) +
                   " voxels, got " + dims + " = " + format_double(count));
  }
}

}  // namespace scenario_detail

namespace {

// Removes `variants` from the tree (it is not part of the effective scenario)
// and checks its shape; returns the names in order.
std::vector<std::string> take_variants(YamlNode& root, YamlNode& variants,
                                       const ReadContext& ctx) {
  std::vector<std::string> names;
  auto it = root.entries.begin();
  while (it != root.entries.end() && it->key != "variants") ++it;
  if (it == root.entries.end()) return names;
  variants = std::move(it->value);
  if (variants.kind == YamlNode::Kind::Null) variants.mark = it->key_mark;
  root.entries.erase(it);
  if (variants.kind == YamlNode::Kind::Null) return names;
  if (variants.kind != YamlNode::Kind::Map)
    ctx.fail(variants.mark, "variants",
             "expected a mapping of variant name -> overrides, got " + describe(variants));
  for (const YamlEntry& e : variants.entries) {
    const std::string path = join_path("variants", e.key);
    if (!is_valid_name(e.key))
      ctx.fail(e.key_mark, path, "expected a name of [a-z0-9_-]+, got \"" + e.key + "\"");
    if (e.key == "base")
      ctx.fail(e.key_mark, path, "expected a name other than base (the unmodified scenario), got base");
    if (e.value.kind != YamlNode::Kind::Map)
      ctx.fail(e.value.mark, path,
               "expected a mapping of overrides, got " + describe(e.value));
    names.push_back(e.key);
  }
  return names;
}

// `key.path=value`: the value replaces (or adds) the node at key.path; a new
// key is added as given and rejected by validation if unknown.
void apply_set(YamlNode& root, const std::string& arg, const ReadContext& ctx) {
  const SourceMark mark{0, 0, arg};
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    ctx.fail(mark, "", "expected KEY.PATH=VALUE, got \"" + arg + "\"");
  const std::string key = arg.substr(0, eq);
  YamlNode value = parse_yaml(arg.substr(eq + 1), ctx.file, arg);

  YamlNode* at = &root;
  std::string walked;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string seg = key.substr(start, dot == std::string::npos ? dot : dot - start);
    if (seg.empty()) ctx.fail(mark, key, "expected a dotted key path, got an empty segment");
    const std::string here = walked;
    walked = at->kind == YamlNode::Kind::Sequence ? here + "[" + seg + "]" : join_path(here, seg);
    YamlNode* next = nullptr;
    if (at->kind == YamlNode::Kind::Null) at->kind = YamlNode::Kind::Map;  // `params:` empty
    if (at->kind == YamlNode::Kind::Map) {
      YamlEntry* e = at->find(seg);
      if (!e) {
        at->entries.push_back({seg, mark, YamlNode{YamlNode::Kind::Map, "", false, {}, {}, mark}});
        e = &at->entries.back();
      }
      next = &e->value;
    } else if (at->kind == YamlNode::Kind::Sequence &&
               seg.find_first_not_of("0123456789") == std::string::npos) {
      const std::size_t i = std::stoul(seg);
      if (i >= at->items.size())
        ctx.fail(mark, walked,
                 "expected an index below " + std::to_string(at->items.size()) + ", got " + seg);
      next = &at->items[i];
    } else {
      ctx.fail(mark, here, "expected a mapping to set " + seg + " in, got " + describe(*at));
    }
    if (dot == std::string::npos) {
      *next = std::move(value);
      return;
    }
    at = next;
    start = dot + 1;
  }
}

// Marks every value and key of a variant's overrides as written there, so
// that messages name them variants.NAME.key.path.
void tag_variant(YamlNode& node, const std::string& variant) {
  node.mark.variant = variant;
  for (YamlNode& item : node.items) tag_variant(item, variant);
  for (YamlEntry& e : node.entries) {
    e.key_mark.variant = variant;
    tag_variant(e.value, variant);
  }
}

// TaskConfig::approach_given: which tasks write their approach block (after
// variants and --set), so that planners which invent no approach use one
// only where it was asked for.
void note_written_approaches(const YamlNode& root, Scenario& s) {
  std::vector<const YamlNode*> tasks;
  if (const YamlEntry* one = root.find("task")) tasks.push_back(&one->value);
  if (const YamlEntry* many = root.find("tasks"))
    for (const YamlNode& item : many->value.items) tasks.push_back(&item);
  for (std::size_t i = 0; i < tasks.size() && i < s.tasks.size(); ++i)
    s.tasks[i].approach_given = tasks[i]->kind == YamlNode::Kind::Map && tasks[i]->find("approach") != nullptr;
}

}  // namespace

Scenario parse_scenario(const std::string& yaml, const std::string& source_path,
                        const std::string& variant, const std::vector<std::string>& sets) {
  Scenario s;
  s.source_path = source_path;
  const fs::path dir = fs::absolute(fs::path(source_path)).parent_path();
  const ReadContext ctx{source_path, dir.lexically_normal().string(), &s.marks};

  YamlNode root = parse_yaml(yaml, source_path);
  const SourceMark top{1, 1, ""};
  if (root.kind == YamlNode::Kind::Null)
    ctx.fail(top, "", "expected a mapping of scenario keys, got an empty document");
  if (root.kind != YamlNode::Kind::Map)
    ctx.fail(root.mark, "", "expected a mapping of scenario keys, got " + describe(root));

  YamlNode variants;
  s.variant_names = take_variants(root, variants, ctx);
  if (!variant.empty() && variant != "base") {
    const YamlEntry* v = variants.find(variant);
    if (!v) {
      std::string list = "base";
      for (const std::string& n : s.variant_names) list += ", " + n;
      ctx.fail(variants.mark.line ? variants.mark : top, "variants",
               "expected a variant name (one of " + list + "), got \"" + variant + "\"");
    }
    YamlNode overrides = v->value;
    tag_variant(overrides, variant);
    deep_merge(root, overrides);
    s.variant = variant;
  }
  for (const std::string& arg : sets) apply_set(root, arg, ctx);
  // Variants are only read from the file's top level, before any override.
  if (const YamlEntry* again = root.find("variants"))
    ctx.fail(again->key_mark, "variants",
             "expected variants only at the top level of the file, got them inside an override");

  BlockReader::read(&root, "", ctx, root.mark, false, s);
  note_written_approaches(root, s);
  return s;
}

Scenario load_scenario(const std::string& path, const std::string& variant,
                       const std::vector<std::string>& sets) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw ScenarioError(path + ": expected a scenario file, got no such file");
  if (fs::is_directory(path, ec))
    throw ScenarioError(path + ": expected a scenario file, got a directory");
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  if (in.is_open()) text << in.rdbuf();
  if (!in.is_open() || in.bad())
    throw ScenarioError(path + ": expected a readable scenario file, got a read error");
  return parse_scenario(text.str(), path, variant, sets);
}

}  // namespace vsnet
