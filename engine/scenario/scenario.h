#pragma once
// A scenario file as typed structs: one plain struct per YAML block, each
// field with its default and unit. The comments here are the schema.

#include <array>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "vsnet/plugin/plugin_kind.h"

namespace vsnet {

class RobotModel;

/// Where a value was written: a 1-based line and column in the scenario file,
/// or the `--set` argument it came from.
struct SourceMark {
  int line = 0;         // 1-based; 0 = nowhere in particular (the file as a whole)
  int column = 0;       // 1-based
  std::string set_arg;  // "key.path=value" when the value came from --set
};

/// A bad scenario. what() is exactly
/// `FILE:LINE:COL: key.path: expected ..., got ...`, or
/// `--set key.path=value: key.path: expected ..., got ...`.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Vec3 = std::array<double, 3>;

/// A rigid transform as URDF writes it.
struct Pose {
  Vec3 xyz{0, 0, 0};  // [m]
  Vec3 rpy{0, 0, 0};  // [rad] roll-pitch-yaw about fixed x, y, z
};

/// The controlled point; the default is the Panda's panda_hand_tcp.
struct ToolConfig {
  std::string parent = "panda_link8";  // link the tool is fixed to
  Vec3 xyz{0, 0, 0.1034};              // [m] in the parent link frame
  Vec3 rpy{0, 0, -0.7854};             // [rad]
};

/// The bundled Panda URDF (absolute), the default of robot.urdf.
std::string bundled_urdf_path();

struct RobotConfig {
  std::string urdf = bundled_urdf_path();  // absolute path of the URDF
  std::string limits;                      // absolute path of an acceleration / jerk YAML;
                                           // empty = `<stem>_limits.yaml` beside the URDF
  Pose base;                               // robot base in the world frame
  std::vector<double> initial_q;           // [rad] required, one per joint
  ToolConfig tool;
};

struct ObstacleConfig {
  enum class Kind { Box, Cylinder, Sphere, Octomap };
  std::string name;      // unique within the world
  Kind kind = Kind::Box;
  Vec3 size{0, 0, 0};    // [m] box: full extents
  double radius = 0.0;   // [m] sphere, cylinder
  double length = 0.0;   // [m] cylinder: full length along its local z
  std::string octomap;   // absolute path of an OctoMap .bt (occupied voxels)
  Pose pose;             // in the world frame
};

struct WorldConfig {
  bool ground = true;  // the plane z = 0
  std::vector<ObstacleConfig> obstacles;
};

struct MapConfig {
  struct Bounds {
    Vec3 min{-1.0, -1.0, 0.0};  // [m] world frame
    Vec3 max{1.0, 1.0, 1.3};    // [m] > min on every axis
  };
  double voxel_size = 0.02;              // [m] edge of one voxel
  Bounds bounds;
  bool robot_base_as_obstacle = true;    // mark the base's footprint occupied
  std::int64_t max_voxels = 50'000'000;  // a bigger map is an error (memory, EDT time)
};

struct TaskConfig {
  struct Approach {
    Vec3 direction{0, 0, -1};  // unit (normalised on load), world frame
    double distance = 0.10;    // [m] the approach point lies this far before the goal
  };
  struct Tolerance {
    double position = 0.001;    // [m]
    double orientation = 0.02;  // [rad]
  };
  Pose goal;              // required: the tool pose in the world frame
  std::vector<Vec3> via;  // [m] intermediate goals, in order
  Approach approach;
  Tolerance tolerance;
  double timeout = 30.0;  // [s] of simulated time
};

struct SimConfig {
  double dt = 0.001;                     // [s] control and physics step
  Vec3 gravity{0, 0, -9.81};             // [m/s^2]
  bool abort_on_limit_violation = true;  // emulate the Panda's reflex
  bool stop_on_contact = true;           // end the run at the first robot-obstacle contact
};

/// The pipeline's stages are the plugin kinds; to_string gives the pipeline keys.
using Stage = PluginKind;
inline constexpr std::array<Stage, 4> kStages{Stage::Planner, Stage::Trajectory,
                                              Stage::Guidance, Stage::Controller};
/// The plugin a stage uses when the scenario names none (the one table of them).
const char* default_plugin(Stage stage);

/// One plugin parameter as written; the runner checks it against the
/// plugin's declared schema and reports errors with error_at().
struct ParamValue {
  enum class Type { Number, Bool, String, NumberList };
  Type type = Type::String;
  double number = 0.0;          // Number
  bool boolean = false;         // Bool
  std::vector<double> numbers;  // NumberList
  std::string text;             // the value as YAML text (a String's contents)
};

struct ParamEntry {
  std::string key;
  ParamValue value;
  std::string path;     // "pipeline.controller.params.mu", for messages
  SourceMark key_mark;  // where the key is (for an unknown parameter)
  SourceMark mark;      // where the value is (for a wrong type or range)
};

struct PluginConfig {
  std::string plugin;              // a plugin name, never a path
  std::vector<ParamEntry> params;  // in file order
  /// The entry named `key`, or nullptr.
  const ParamEntry* find(std::string_view key) const;
};

struct PipelineConfig {
  PluginConfig planner{default_plugin(Stage::Planner), {}};
  PluginConfig trajectory{default_plugin(Stage::Trajectory), {}};
  PluginConfig guidance{default_plugin(Stage::Guidance), {}};
  PluginConfig controller{default_plugin(Stage::Controller), {}};
  PluginConfig& operator[](Stage stage);
  const PluginConfig& operator[](Stage stage) const;
};

struct Scenario {
  std::string name;  // required, [a-z0-9_-]+
  std::string description;
  RobotConfig robot;
  WorldConfig world;
  MapConfig map;
  std::vector<TaskConfig> tasks;  // `task:` (one) or `tasks:` (done in order); never empty
  SimConfig sim;
  PipelineConfig pipeline;
  std::vector<std::string> variant_names;  // the file's variants, in order ("base" not listed)
  std::string variant = "base";            // the variant applied
  std::string source_path;                 // the file as given to load_scenario()
  /// Key path ("robot.initial_q[2]") -> where it was written; a defaulted
  /// value maps to its enclosing block.
  std::map<std::string, SourceMark> marks;

  /// The mark of `key_path`, else of its nearest recorded parent, else {}.
  SourceMark mark(std::string_view key_path) const;
};

/// Loads a scenario file: parse, apply `variant` ("" or "base": none), apply
/// each `--set key.path=value` (value parsed as YAML) in order, then validate.
/// Relative paths resolve against the file's folder. Throws ScenarioError.
Scenario load_scenario(const std::string& path, const std::string& variant = "",
                       const std::vector<std::string>& sets = {});
/// As load_scenario(), from YAML text; `source_path` names it in messages and
/// anchors relative paths.
Scenario parse_scenario(const std::string& yaml, const std::string& source_path,
                        const std::string& variant = "",
                        const std::vector<std::string>& sets = {});

/// The effective scenario: every default filled in, absolute paths, no
/// variants. Loading it gives the same Scenario; doubles round-trip exactly.
std::string to_yaml(const Scenario& scenario);

/// An error in the standard format, for checks made after loading (plugin
/// parameters against their schema). `what` is "expected ..., got ...".
ScenarioError error_at(const Scenario& scenario, const SourceMark& mark,
                       std::string_view key_path, std::string_view what);

/// The checks that need the robot: initial_q's length and joint limits, and
/// the tool's parent link. Throws ScenarioError.
void check_against_robot(const Scenario& scenario, const RobotModel& robot);

}  // namespace vsnet
