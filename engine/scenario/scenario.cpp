// Scenario loading: parse, apply the variant and the --set overrides to the
// tree, then read every block with the shared MapReader (which checks keys,
// types and lengths) and add the checks that span fields.

#include "vsnet/scenario/scenario.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vsnet/scenario/scenario_limits.h"
#include "vsnet/scenario/yaml_reader.h"

namespace vsnet {
namespace fs = std::filesystem;
using namespace scenario_detail;

std::string bundled_urdf_path() { return VSNET_ASSET_DIR "/robots/panda.urdf"; }

const char* to_string(Stage stage) {
  switch (stage) {
    case Stage::Planner: return "planner";
    case Stage::Trajectory: return "trajectory";
    case Stage::Guidance: return "guidance";
    case Stage::Controller: return "controller";
  }
  return "?";
}

// The thesis's pipeline: the one place the default plugin names live.
// The contract's default: the thesis's pipeline (A* on the distance field,
// relaxed B-spline, line-of-sight guidance, the soft QP controller).
const char* default_plugin(Stage stage) {
  switch (stage) {
    case Stage::Planner: return "edt_astar";
    case Stage::Trajectory: return "relaxed_bspline";
    case Stage::Guidance: return "los";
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
  return ScenarioError(format_message(scenario.source_path, mark, key_path, what));
}

namespace {

bool is_valid_name(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-'))
      return false;
  return true;
}

std::string read_name(const YamlNode& node, const std::string& path, const ReadContext& ctx) {
  std::string s = read_string(node, path, ctx);
  if (!is_valid_name(s))
    ctx.fail(node.mark, path, "expected a name of [a-z0-9_-]+, got \"" + s + "\"");
  return s;
}

RobotConfig read_robot(const MapReader& root) {
  const MapReader m = root.map("robot", {"urdf", "limits", "base", "initial_q", "tool"});
  const ReadContext& ctx = m.ctx();
  RobotConfig r;
  r.urdf = m.file("urdf", r.urdf);
  if (const YamlNode* v = m.get("limits"); v && !read_string(*v, m.path("limits"), ctx).empty())
    r.limits = m.file("limits", "");
  r.base = m.pose("base", r.base);
  const YamlNode& q = m.require("initial_q", "a list of joint positions [rad]");
  r.initial_q = read_numbers(q, m.path("initial_q"), ctx);
  if (r.initial_q.empty())
    ctx.fail(q.mark, m.path("initial_q"),
             "expected a list of joint positions [rad], got an empty list");
  const MapReader t = m.map("tool", {"parent", "xyz", "rpy"});
  r.tool.parent = t.string("parent", r.tool.parent);
  if (r.tool.parent.empty())
    ctx.fail(t.get("parent")->mark, t.path("parent"), "expected a link name, got \"\"");
  r.tool.xyz = t.vec3("xyz", r.tool.xyz);
  r.tool.rpy = t.vec3("rpy", r.tool.rpy);
  return r;
}

ObstacleConfig read_obstacle(const YamlNode& node, const std::string& path,
                             const ReadContext& ctx) {
  using Kind = ObstacleConfig::Kind;
  static constexpr std::string_view kShapes[] = {"box", "cylinder", "sphere", "octomap"};
  const MapReader m(&node, path, ctx, {"name", "box", "cylinder", "sphere", "octomap", "pose"},
                    node.mark);
  ObstacleConfig o;
  const YamlNode& name = m.require("name", "an obstacle name");
  o.name = read_string(name, m.path("name"), ctx);
  if (o.name.empty()) ctx.fail(name.mark, m.path("name"), "expected a name, got \"\"");

  const YamlEntry* shape = nullptr;
  for (std::string_view s : kShapes) {
    const YamlEntry* e = m.entry(s);
    if (!e) continue;
    if (shape)
      ctx.fail(e->key_mark, m.path(s),
               "expected exactly one of box, cylinder, sphere, octomap, got " + shape->key +
                   " and " + e->key);
    shape = e;
  }
  if (!shape)
    ctx.fail(m.mark(), path, "expected exactly one of box, cylinder, sphere, octomap, got none");

  const std::string sp = m.path(shape->key);
  if (shape->key == "box") {
    o.kind = Kind::Box;
    o.size = read_vec3(shape->value, sp, ctx, Bound::Positive, "[m]");
  } else if (shape->key == "cylinder") {
    o.kind = Kind::Cylinder;
    const MapReader c = m.map("cylinder", {"radius", "length"});
    o.radius = read_number(c.require("radius", "a radius [m]"), c.path("radius"), ctx,
                           Bound::Positive, "[m]");
    o.length = read_number(c.require("length", "a length [m]"), c.path("length"), ctx,
                           Bound::Positive, "[m]");
  } else if (shape->key == "sphere") {
    o.kind = Kind::Sphere;
    o.radius = read_number(shape->value, sp, ctx, Bound::Positive, "[m]");
  } else {
    o.kind = Kind::Octomap;
    o.octomap = m.file("octomap", "");
  }
  o.pose = m.pose("pose", o.pose);
  return o;
}

WorldConfig read_world(const MapReader& root) {
  const MapReader m = root.map("world", {"ground", "obstacles"});
  const ReadContext& ctx = m.ctx();
  WorldConfig w;
  w.ground = m.boolean("ground", w.ground);
  const YamlNode* list = m.get("obstacles");
  if (!list || list->kind == YamlNode::Kind::Null) return w;
  const std::string path = m.path("obstacles");
  if (list->kind != YamlNode::Kind::Sequence)
    ctx.fail(list->mark, path, "expected a list of obstacles, got " + describe(*list));
  ctx.record(path, list->mark);
  std::map<std::string, SourceMark> seen;  // name -> where first given
  for (std::size_t i = 0; i < list->items.size(); ++i) {
    const std::string item = index_path(path, i);
    w.obstacles.push_back(read_obstacle(list->items[i], item, ctx));
    const std::string& name = w.obstacles.back().name;
    const SourceMark at = ctx.lookup(join_path(item, "name"));
    if (auto [it, fresh] = seen.emplace(name, at); !fresh)
      ctx.fail(at, join_path(item, "name"),
               "expected a unique obstacle name, got \"" + name + "\" again (first at line " +
                   std::to_string(it->second.line) + ")");
  }
  return w;
}

MapConfig read_map(const MapReader& root) {
  const MapReader m =
      root.map("map", {"voxel_size", "bounds", "robot_base_as_obstacle", "max_voxels"});
  const ReadContext& ctx = m.ctx();
  MapConfig c;
  c.voxel_size = m.number("voxel_size", c.voxel_size, Bound::Positive, "[m]");
  const MapReader b = m.map("bounds", {"min", "max"});
  c.bounds.min = b.vec3("min", c.bounds.min);
  c.bounds.max = b.vec3("max", c.bounds.max);
  for (std::size_t i = 0; i < 3; ++i) {
    if (c.bounds.max[i] > c.bounds.min[i]) continue;
    const std::string p = index_path(b.path("max"), i);
    ctx.fail(ctx.lookup(p), p,
             "expected more than map.bounds.min[" + std::to_string(i) + "] = " +
                 format_double(c.bounds.min[i]) + ", got " + format_double(c.bounds.max[i]));
  }
  c.robot_base_as_obstacle = m.boolean("robot_base_as_obstacle", c.robot_base_as_obstacle);
  if (const YamlNode* v = m.get("max_voxels")) {
    const double x = read_number(*v, m.path("max_voxels"), ctx, Bound::Positive);
    if (x != std::floor(x) || x > 9e15)
      ctx.fail(v->mark, m.path("max_voxels"), "expected a whole number, got " + v->scalar);
    c.max_voxels = static_cast<std::int64_t>(x);
  }
  // The grid the world module builds covers the bounds with whole voxels.
  double count = 1;
  std::string dims;
  for (std::size_t i = 0; i < 3; ++i) {
    const double n = std::ceil((c.bounds.max[i] - c.bounds.min[i]) / c.voxel_size - 1e-9);
    count *= n;
    dims += (i ? " x " : "") + format_double(n);
  }
  if (count > static_cast<double>(c.max_voxels))
    ctx.fail(ctx.lookup(m.path("voxel_size")), m.path("voxel_size"),
             "expected at most map.max_voxels = " + std::to_string(c.max_voxels) +
                 " voxels, got " + dims + " = " + format_double(count));
  return c;
}

TaskConfig read_task(const YamlNode* node, const std::string& path, const ReadContext& ctx,
                     const SourceMark& fallback) {
  const MapReader m(node, path, ctx, {"goal", "via", "approach", "tolerance", "timeout"},
                    fallback);
  TaskConfig t;
  t.goal = m.pose("goal", t.goal, /*required=*/true);
  if (const YamlNode* via = m.get("via"); via && via->kind != YamlNode::Kind::Null) {
    if (via->kind != YamlNode::Kind::Sequence)
      ctx.fail(via->mark, m.path("via"), "expected a list of [x, y, z], got " + describe(*via));
    ctx.record(m.path("via"), via->mark);
    for (std::size_t i = 0; i < via->items.size(); ++i)
      t.via.push_back(read_vec3(via->items[i], index_path(m.path("via"), i), ctx));
  }
  const MapReader a = m.map("approach", {"direction", "distance"});
  t.approach.direction = a.vec3("direction", t.approach.direction);
  Vec3& d = t.approach.direction;
  const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(norm > 1e-12))
    ctx.fail(ctx.lookup(a.path("direction")), a.path("direction"),
             "expected a non-zero vector, got [0, 0, 0]");
  // Leave an already-unit vector alone, so that re-loading the effective
  // scenario gives the same bits.
  if (std::abs(norm - 1.0) > 1e-12)
    for (double& x : d) x /= norm;
  t.approach.distance = a.number("distance", t.approach.distance, Bound::NonNegative, "[m]");
  const MapReader tol = m.map("tolerance", {"position", "orientation"});
  t.tolerance.position = tol.number("position", t.tolerance.position, Bound::Positive, "[m]");
  t.tolerance.orientation =
      tol.number("orientation", t.tolerance.orientation, Bound::Positive, "[rad]");
  t.timeout = m.number("timeout", t.timeout, Bound::Positive, "[s]");
  return t;
}

std::vector<TaskConfig> read_tasks(const MapReader& root) {
  const ReadContext& ctx = root.ctx();
  const YamlEntry* one = root.entry("task");
  const YamlEntry* many = root.entry("tasks");
  if (one && many) {
    const YamlEntry* second = one->key_mark.line > many->key_mark.line ? one : many;
    ctx.fail(second->key_mark, second->key, "expected either task or tasks, got both");
  }
  if (!one && !many)
    ctx.fail(root.mark(), "task", "expected a task {goal, ...} (required), got nothing");
  if (one) return {read_task(&one->value, "task", ctx, one->key_mark)};
  const YamlNode& list = many->value;
  if (list.kind != YamlNode::Kind::Sequence || list.items.empty())
    ctx.fail(list.mark, "tasks", "expected a non-empty list of tasks, got " + describe(list));
  ctx.record("tasks", list.mark);
  std::vector<TaskConfig> tasks;
  for (std::size_t i = 0; i < list.items.size(); ++i)
    tasks.push_back(read_task(&list.items[i], index_path("tasks", i), ctx, list.mark));
  return tasks;
}

SimConfig read_sim(const MapReader& root) {
  const MapReader m =
      root.map("sim", {"dt", "gravity", "abort_on_limit_violation", "stop_on_contact"});
  SimConfig s;
  s.dt = m.number("dt", s.dt, Bound::Positive, "[s]");
  s.gravity = m.vec3("gravity", s.gravity);
  s.abort_on_limit_violation = m.boolean("abort_on_limit_violation", s.abort_on_limit_violation);
  s.stop_on_contact = m.boolean("stop_on_contact", s.stop_on_contact);
  return s;
}

ParamValue read_param(const YamlNode& node, const std::string& path, const ReadContext& ctx) {
  ParamValue v;
  const std::string expects = "expected a number, true/false, a string or a list of numbers, got ";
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
      } else if (!node.quoted && (node.scalar == "true" || node.scalar == "True" ||
                                  node.scalar == "TRUE" || node.scalar == "false" ||
                                  node.scalar == "False" || node.scalar == "FALSE")) {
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
      v.text = "[";
      for (std::size_t i = 0; i < v.numbers.size(); ++i)
        v.text += (i ? ", " : "") + format_double(v.numbers[i]);
      v.text += "]";
      break;
    default:
      ctx.fail(node.mark, path, expects + describe(node));
  }
  ctx.record(path, node.mark);
  return v;
}

PluginConfig read_plugin(const MapReader& pipeline, Stage stage) {
  const MapReader m = pipeline.map(to_string(stage), {"plugin", "params"});
  const ReadContext& ctx = m.ctx();
  PluginConfig p{m.string("plugin", default_plugin(stage)), {}};
  const SourceMark at = ctx.lookup(m.path("plugin"));
  if (p.plugin.empty()) ctx.fail(at, m.path("plugin"), "expected a plugin name, got \"\"");
  if (p.plugin.find('/') != std::string::npos ||
      (p.plugin.size() >= 3 && p.plugin.ends_with(".so")))
    ctx.fail(at, m.path("plugin"),
             "expected a plugin name (found on the plugin path), got a path \"" + p.plugin +
                 "\"");
  const YamlNode* params = m.get("params");
  if (!params || params->kind == YamlNode::Kind::Null) return p;
  const std::string path = m.path("params");
  if (params->kind != YamlNode::Kind::Map)
    ctx.fail(params->mark, path, "expected a mapping of parameters, got " + describe(*params));
  ctx.record(path, params->mark);
  for (const YamlEntry& e : params->entries) {
    const std::string kp = join_path(path, e.key);
    p.params.push_back({e.key, read_param(e.value, kp, ctx), kp, e.key_mark, e.value.mark});
  }
  return p;
}

PipelineConfig read_pipeline(const MapReader& root) {
  const MapReader m = root.map("pipeline", {"planner", "trajectory", "guidance", "controller"});
  PipelineConfig p;
  for (Stage s : kStages) p[s] = read_plugin(m, s);
  return p;
}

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
      const std::size_t i = seg.size() > 9 ? at->items.size() : std::stoul(seg);  // no stoul overflow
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
    deep_merge(root, v->value);
    s.variant = variant;
  }
  for (const std::string& arg : sets) apply_set(root, arg, ctx);
  // Variants are only read from the file's top level, before any override.
  if (const YamlEntry* again = root.find("variants"))
    ctx.fail(again->key_mark, "variants",
             "expected variants only at the top level of the file, got them inside an override");

  const MapReader m(&root, "", ctx,
                    {"name", "description", "robot", "world", "map", "task", "tasks", "sim",
                     "pipeline", "variants"},
                    root.mark);
  s.name = read_name(m.require("name", "a scenario name"), "name", ctx);
  s.description = m.string("description", "");
  s.robot = read_robot(m);
  s.world = read_world(m);
  s.map = read_map(m);
  s.tasks = read_tasks(m);
  s.sim = read_sim(m);
  s.pipeline = read_pipeline(m);
  check_scenario_limits(s);  // engine/scenario/scenario_limits.h: what a run may cost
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
