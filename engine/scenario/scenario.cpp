// Scenario loading: parse, apply the variant and the --set overrides to the
// tree, then read it through Scenario::visit() with the BlockReader (which
// checks keys, types and lengths) and the checks that span fields.

#include "vsnet/scenario/scenario.h"

#include <dlfcn.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vsnet/common/format_double.h"
#include "vsnet/common/install_layout.h"
#include "vsnet/scenario/scenario_limits.h"
#include "vsnet/scenario/scenario_reader.h"
#include "vsnet/scenario/scenario_variants.h"
#include "vsnet/scenario/yaml_reader.h"

namespace vsnet {
namespace fs = std::filesystem;
using namespace scenario_detail;

namespace {
// An address inside the engine library, for dladdr().
void asset_anchor() {}
}  // namespace

std::string bundled_asset_dir() {
  // computed once: the executable and the library do not move while loaded
  static const std::string dir = [] {
    const fs::path module = module_dir_of(reinterpret_cast<void*>(&asset_anchor));
    fs::path found = find_in_ancestors(module, VSNET_ASSETS_FROM_PREFIX, "robots/panda.urdf", 3);
    // nothing found: name where an installed library would look, for the message
    if (found.empty()) found = (module / VSNET_ASSETS_FROM_LIBDIR).lexically_normal();
    return found.string();
  }();
  return dir;
}

std::string bundled_urdf_path() { return bundled_asset_dir() + "/robots/panda.urdf"; }

std::string portable_path(const std::string& path) {
  if (path.empty()) return path;
  // the asset folder of a build tree is a link into the source tree: compare
  // where both really are
  std::error_code ec;
  const fs::path assets = fs::weakly_canonical(bundled_asset_dir(), ec);
  if (ec) return path;
  const fs::path file = fs::weakly_canonical(path, ec);
  if (ec) return path;
  const fs::path rest = file.lexically_relative(assets);
  if (rest.empty() || *rest.begin() == "..") return path;
  return std::string(kBundledPrefix) + rest.generic_string();
}

std::string default_limits_path(const std::string& urdf) {
  const fs::path p(urdf);
  const fs::path limits = p.parent_path() / (p.stem().string() + "_limits.yaml");
  std::error_code ec;
  return fs::is_regular_file(limits, ec) ? limits.string() : "";
}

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

void check_block(const Motion& motion, const BlockReader& block) {
  const std::string list_path = block.path("keyframes");
  if (block.present() && motion.keyframes.empty())
    block.fail(block.ctx().lookup(list_path), list_path,
               "expected at least one keyframe {t, xyz, rpy}, got none");
  for (std::size_t i = 1; i < motion.keyframes.size(); ++i) {
    const double before = motion.keyframes[i - 1].t, now = motion.keyframes[i].t;
    if (now > before) continue;
    const std::string p = index_path(list_path, i) + ".t";
    block.fail(block.ctx().lookup(p), p,
               "expected more than keyframes[" + std::to_string(i - 1) +
                   "].t = " + format_double(before) + " (strictly increasing), got " +
                   format_double(now));
  }
}

void check_block(ObstacleConfig& obstacle, const BlockReader& block) {
  if (obstacle.kind == ObstacleConfig::Kind::Octomap && obstacle.moves()) {
    const std::string p = block.path("motion");
    block.fail(block.ctx().lookup(p), p,
               "expected no motion on an octomap obstacle (only primitives move), got " +
                   std::to_string(obstacle.motion.keyframes.size()) +
                   (obstacle.motion.keyframes.size() == 1 ? " keyframe" : " keyframes"));
  }
  Vec3 orientation = obstacle.pose.rpy;
  for (Keyframe& k : obstacle.motion.keyframes) {
    if (std::isnan(k.rpy[0])) k.rpy = orientation;
    orientation = k.rpy;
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

// The item of a sequence of mappings whose `name` is `name`, or nullptr.
YamlNode* item_named(YamlNode& list, const std::string& name) {
  for (YamlNode& item : list.items) {
    const YamlEntry* e = item.kind == YamlNode::Kind::Map ? item.find("name") : nullptr;
    if (e && e->value.kind == YamlNode::Kind::Scalar && e->value.scalar == name) return &item;
  }
  return nullptr;
}

// "pallet, pole" (the names of a list's items), for messages.
std::string item_names(const YamlNode& list) {
  std::string names;
  for (const YamlNode& item : list.items) {
    const YamlEntry* e = item.kind == YamlNode::Kind::Map ? item.find("name") : nullptr;
    if (e && e->value.kind == YamlNode::Kind::Scalar)
      names += (names.empty() ? "" : ", ") + e->value.scalar;
  }
  return names.empty() ? "none has a name" : "named " + names;
}

// `key.path=value`: the value replaces (or adds) the node at key.path; a new
// key is added as given and rejected by validation if unknown. A segment
// into a list is an index or, for a list of named blocks, an item's name
// (world.obstacles.pole.pose.xyz).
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
      const std::size_t i = seg.size() > 9 ? at->items.size() : std::stoul(seg);  // no stoul overflow
      if (i >= at->items.size())
        ctx.fail(mark, walked,
                 "expected an index below " + std::to_string(at->items.size()) + ", got " + seg);
      next = &at->items[i];
    } else if (at->kind == YamlNode::Kind::Sequence) {
      // a list of named blocks (world.obstacles): an item by its name
      next = item_named(*at, seg);
      if (!next)
        ctx.fail(mark, here, "expected an index or the name of an item (" + item_names(*at) +
                                 "), got \"" + seg + "\"");
      walked = here + "[" + std::to_string(next - at->items.data()) + "]";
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

namespace {

// The file's tree with `variants` taken out (its names into s.variant_names).
YamlNode parse_root(const std::string& yaml, const ReadContext& ctx, Scenario& s, YamlNode& variants) {
  YamlNode root = parse_yaml(yaml, ctx.file);
  const SourceMark top{1, 1, ""};
  if (root.kind == YamlNode::Kind::Null)
    ctx.fail(top, "", "expected a mapping of scenario keys, got an empty document");
  if (root.kind != YamlNode::Kind::Map)
    ctx.fail(root.mark, "", "expected a mapping of scenario keys, got " + describe(root));
  s.variant_names = take_variants(root, variants, ctx);
  return root;
}

// Applies `variant` ("" or "base": none) and the --set arguments to `root`,
// then reads it into `s` and validates it.
void read_variant(YamlNode root, const YamlNode& variants, const std::string& variant,
                  const std::vector<std::string>& sets, const ReadContext& ctx, Scenario& s) {
  const SourceMark top{1, 1, ""};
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
  // the limits the robot model reads anyway, named, so that the effective
  // scenario says which file it used
  if (s.robot.limits.empty()) s.robot.limits = default_limits_path(s.robot.urdf);
  check_scenario_limits(s);  // engine/scenario/scenario_limits.h: what a run may cost
}

std::string read_scenario_file(const std::string& path) {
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
  return text.str();
}

std::string folder_of(const std::string& source_path) {
  return fs::absolute(fs::path(source_path)).parent_path().lexically_normal().string();
}

}  // namespace

Scenario parse_scenario(const std::string& yaml, const std::string& source_path,
                        const std::string& variant, const std::vector<std::string>& sets) {
  Scenario s;
  s.source_path = source_path;
  const std::string dir = folder_of(source_path);
  const ReadContext ctx{source_path, dir, &s.marks};
  YamlNode variants;
  YamlNode root = parse_root(yaml, ctx, s, variants);
  read_variant(std::move(root), variants, variant, sets, ctx, s);
  return s;
}

Scenario load_scenario(const std::string& path, const std::string& variant,
                       const std::vector<std::string>& sets) {
  return parse_scenario(read_scenario_file(path), path, variant, sets);
}

std::vector<Scenario> load_scenario_variants(const std::string& path) {
  const std::string yaml = read_scenario_file(path);
  const std::string dir = folder_of(path);
  // parsed once: each variant copies the base tree (without the variants),
  // not the whole file, so the work grows linearly with their number
  Scenario first;
  first.source_path = path;
  YamlNode variants;
  const YamlNode root = parse_root(yaml, ReadContext{path, dir, &first.marks}, first, variants);
  std::vector<Scenario> all;
  all.reserve(first.variant_names.size() + 1);
  for (std::size_t i = 0; i <= first.variant_names.size(); ++i) {
    Scenario s;
    s.source_path = path;
    s.variant_names = first.variant_names;
    s.marks = first.marks;
    const ReadContext ctx{path, dir, &s.marks};
    read_variant(root, variants, i == 0 ? "" : first.variant_names[i - 1], {}, ctx, s);
    all.push_back(std::move(s));
  }
  return all;
}

}  // namespace vsnet
