// The effective scenario as YAML: written by hand rather than with
// YAML::Emitter so that numbers use the shortest exact text and the layout
// stays stable (re-loading and re-writing gives the same bytes).

#include <sstream>

#include "vsnet/scenario/scenario.h"
#include "vsnet/scenario/yaml_reader.h"

namespace vsnet {
namespace {
using scenario_detail::format_double;

std::string quote(const std::string& s) {
  static const char* hex = "0123456789abcdef";
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

std::string list(const double* x, std::size_t n) {
  std::string out = "[";
  for (std::size_t i = 0; i < n; ++i) out += (i ? ", " : "") + format_double(x[i]);
  return out + "]";
}
std::string vec(const Vec3& v) { return list(v.data(), 3); }
std::string vec(const std::vector<double>& v) { return list(v.data(), v.size()); }
std::string boolean(bool b) { return b ? "true" : "false"; }
std::string pose(const Pose& p) { return "{xyz: " + vec(p.xyz) + ", rpy: " + vec(p.rpy) + "}"; }

std::string param(const ParamValue& v) {
  switch (v.type) {
    case ParamValue::Type::Number: return format_double(v.number);
    case ParamValue::Type::Bool: return boolean(v.boolean);
    case ParamValue::Type::NumberList: return vec(v.numbers);
    case ParamValue::Type::String: break;
  }
  return quote(v.text);  // quoted, so that "0.5" stays a string
}

std::string obstacle(const ObstacleConfig& o) {
  std::string shape;
  switch (o.kind) {
    case ObstacleConfig::Kind::Box: shape = "box: " + vec(o.size); break;
    case ObstacleConfig::Kind::Cylinder:
      shape = "cylinder: {radius: " + format_double(o.radius) +
              ", length: " + format_double(o.length) + "}";
      break;
    case ObstacleConfig::Kind::Sphere: shape = "sphere: " + format_double(o.radius); break;
    case ObstacleConfig::Kind::Octomap: shape = "octomap: " + quote(o.octomap); break;
  }
  return "{name: " + quote(o.name) + ", " + shape + ", pose: " + pose(o.pose) + "}";
}

}  // namespace

std::string to_yaml(const Scenario& s) {
  std::ostringstream y;
  y << "name: " << quote(s.name) << "\n";
  y << "description: " << quote(s.description) << "\n";

  const RobotConfig& r = s.robot;
  y << "robot:\n";
  y << "  urdf: " << quote(r.urdf) << "\n";
  y << "  limits: " << quote(r.limits) << "\n";
  y << "  base: " << pose(r.base) << "\n";
  y << "  initial_q: " << vec(r.initial_q) << "\n";
  y << "  tool: {parent: " << quote(r.tool.parent) << ", xyz: " << vec(r.tool.xyz)
    << ", rpy: " << vec(r.tool.rpy) << "}\n";

  y << "world:\n";
  y << "  ground: " << boolean(s.world.ground) << "\n";
  y << "  obstacles:" << (s.world.obstacles.empty() ? " []" : "") << "\n";
  for (const ObstacleConfig& o : s.world.obstacles) y << "    - " << obstacle(o) << "\n";

  const MapConfig& m = s.map;
  y << "map:\n";
  y << "  voxel_size: " << format_double(m.voxel_size) << "\n";
  y << "  bounds: {min: " << vec(m.bounds.min) << ", max: " << vec(m.bounds.max) << "}\n";
  y << "  robot_base_as_obstacle: " << boolean(m.robot_base_as_obstacle) << "\n";
  y << "  max_voxels: " << m.max_voxels << "\n";

  y << "tasks:\n";
  for (const TaskConfig& t : s.tasks) {
    y << "  - goal: " << pose(t.goal) << "\n";
    y << "    via: [";
    for (std::size_t i = 0; i < t.via.size(); ++i) y << (i ? ", " : "") << vec(t.via[i]);
    y << "]\n";
    y << "    approach: {direction: " << vec(t.approach.direction)
      << ", distance: " << format_double(t.approach.distance) << "}\n";
    y << "    tolerance: {position: " << format_double(t.tolerance.position)
      << ", orientation: " << format_double(t.tolerance.orientation) << "}\n";
    y << "    timeout: " << format_double(t.timeout) << "\n";
  }

  y << "sim:\n";
  y << "  dt: " << format_double(s.sim.dt) << "\n";
  y << "  gravity: " << vec(s.sim.gravity) << "\n";
  y << "  abort_on_limit_violation: " << boolean(s.sim.abort_on_limit_violation) << "\n";
  y << "  stop_on_contact: " << boolean(s.sim.stop_on_contact) << "\n";

  y << "pipeline:\n";
  for (Stage stage : kStages) {
    const PluginConfig& p = s.pipeline[stage];
    y << "  " << to_string(stage) << ": {plugin: " << quote(p.plugin) << ", params: {";
    for (std::size_t i = 0; i < p.params.size(); ++i)
      y << (i ? ", " : "") << quote(p.params[i].key) << ": " << param(p.params[i].value);
    y << "}}\n";
  }
  return y.str();
}

}  // namespace vsnet
