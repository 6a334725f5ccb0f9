#pragma once
// A scenario file as typed structs: one plain struct per YAML block, its
// members with their defaults and a visit() naming each key once; the
// comments in visit() (units, frames, meaning) are the schema.

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vsnet/plugin/plugin_kind.h"
#include "vsnet/scenario/archive.h"

namespace vsnet {

class RobotModel;

/// Where a value was written: a 1-based line and column in the scenario file,
/// or the `--set` argument it came from.
struct SourceMark {
  int line = 0;         // 1-based; 0 = nowhere in particular (the file as a whole)
  int column = 0;       // 1-based
  std::string set_arg;  // "key.path=value" when the value came from --set
  std::string variant;  // the variant whose overrides hold the value ("" = the base or --set);
                        // messages then name the key as variants.<variant>.key.path

  SourceMark() = default;
  SourceMark(int at_line, int at_column, std::string from_set = "", std::string in_variant = "")
      : line(at_line), column(at_column), set_arg(std::move(from_set)),
        variant(std::move(in_variant)) {}
};

/// A bad scenario. what() is exactly
/// `FILE:LINE:COL: key.path: expected ..., got ...`, or
/// `--set key.path=value: key.path: expected ..., got ...`; a value written
/// in a variant's overrides is named `variants.NAME.key.path`.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Vec3 = std::array<double, 3>;

// Every config struct below: the members with their defaults, then visit(),
// which names each YAML key once, in file order, with its schema comment
// (archive.h says what an archive offers). Reader, writer and the allowed
// keys all come from visit(): a new field is one member and one line there.

/// A rigid transform as URDF writes it.
struct Pose {
  Vec3 xyz{0, 0, 0};
  Vec3 rpy{0, 0, 0};

  template <class Archive>
  void visit(Archive& a) {
    // [m]
    a("xyz", xyz, field::with_block("3 numbers [m]"));
    // [rad] roll-pitch-yaw about fixed x, y, z
    a("rpy", rpy, field::with_block("3 numbers [rad]"));
  }
};

/// The controlled point; the default is the Panda's panda_hand_tcp.
struct ToolConfig {
  std::string parent = "panda_link8";
  Vec3 xyz{0, 0, 0.1034};
  Vec3 rpy{0, 0, -0.7854};

  template <class Archive>
  void visit(Archive& a) {
    // the link the tool is fixed to
    a("parent", parent, field::non_empty("a link name"));
    // [m] in the parent link frame
    a("xyz", xyz);
    // [rad] roll-pitch-yaw in the parent link frame
    a("rpy", rpy);
  }
};

/// The folder of the assets bundled with vsnet (robots/, scenarios/), found
/// relative to the engine library: `<libdir>/../share/vsnet/assets` once
/// installed, the same layout in the build tree. Absolute.
std::string bundled_asset_dir();
/// A file path may name a bundled asset as `bundled:robots/panda.urdf`, so
/// that a scenario (and every effective_scenario.yaml) reads the same from
/// any folder, in the build tree and in an installed copy alike.
inline constexpr std::string_view kBundledPrefix = "bundled:";
/// The bundled Panda URDF (absolute), the default of robot.urdf.
std::string bundled_urdf_path();
/// `path` as a scenario file writes it: `bundled:REL` for a file under
/// bundled_asset_dir(), otherwise unchanged (absolute).
std::string portable_path(const std::string& path);
/// The `<stem>_limits.yaml` beside `urdf` when it exists (the robot model
/// loads it with the URDF), else "".
std::string default_limits_path(const std::string& urdf);

struct RobotConfig {
  std::string urdf = bundled_urdf_path();
  std::string limits;
  Pose base;
  std::vector<double> initial_q;
  ToolConfig tool;

  template <class Archive>
  void visit(Archive& a) {
    // the URDF, read as an absolute path
    a("urdf", urdf, field::text(Text::File));
    // an acceleration / jerk YAML, read as an absolute path; not given:
    // `<stem>_limits.yaml` beside the URDF when there is one, else none ("")
    a("limits", limits, field::text(Text::OptionalFile));
    // the robot base in the world frame
    a("base", base);
    // [rad] one per joint
    a("initial_q", initial_q, field::required("a list of joint positions [rad]") |
                                 field::non_empty("a list of joint positions [rad]"));
    a("tool", tool);
  }
};

/// One pose of a moving obstacle (world frame) at time t.
struct Keyframe {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  double t = 0.0;
  Vec3 xyz{0, 0, 0};
  Vec3 rpy{kUnset, kUnset, kUnset};  // unset (NaN) until loaded: the previous orientation
  bool operator==(const Keyframe&) const = default;

  template <class Archive>
  void visit(Archive& a) {
    // [s] > 0, strictly increasing along the list
    a("t", t, field::required("a time [s]") | field::positive("[s]"));
    // [m] world frame
    a("xyz", xyz, field::required("3 numbers [m]"));
    // [rad] roll-pitch-yaw; left out: the previous keyframe's (the first: the pose's)
    a("rpy", rpy);
  }
};

/// A keyframed motion: the pose at t is linear in xyz and slerped in
/// orientation between neighbouring keyframes, the obstacle's `pose` before
/// the first (it is the pose at t = 0), the last keyframe's after it.
struct Motion {
  std::vector<Keyframe> keyframes;
  bool operator==(const Motion&) const = default;

  template <class Archive>
  void visit(Archive& a) {
    // in time order; at least one
    a("keyframes", keyframes, field::list("a list of keyframes {t, xyz, rpy}"));
  }
};

struct ObstacleConfig {
  enum class Kind { Box, Cylinder, Sphere, Capsule, Octomap };
  std::string name;
  Kind kind = Kind::Box;
  Vec3 size{0, 0, 0};
  double radius = 0.0;
  double length = 0.0;
  std::string octomap;
  Pose pose;
  Motion motion;  // no keyframes: static

  bool moves() const { return !motion.keyframes.empty(); }

  template <class Archive>
  void visit(Archive& a) {
    // unique within the world
    a("name", name, field::required("an obstacle name") | field::non_empty("a name"));
    // the shape: exactly one of these keys
    a.choice(kind, {{"box", Kind::Box}, {"cylinder", Kind::Cylinder},
                    {"sphere", Kind::Sphere}, {"capsule", Kind::Capsule},
                    {"octomap", Kind::Octomap}});
    switch (kind) {
      case Kind::Box:
        // [m] full extents
        a("box", size, field::positive("[m]"));
        break;
      case Kind::Cylinder:
        a.block("cylinder", [this](auto& c) {
          // [m]
          c("radius", radius, field::required("a radius [m]") | field::positive("[m]"));
          // [m] full length along the cylinder's local z
          c("length", length, field::required("a length [m]") | field::positive("[m]"));
        });
        break;
      case Kind::Sphere:
        // [m]
        a("sphere", radius, field::positive("[m]"));
        break;
      case Kind::Capsule:
        a.block("capsule", [this](auto& c) {
          // [m]
          c("radius", radius, field::required("a radius [m]") | field::positive("[m]"));
          // [m] between the two sphere centres, along the capsule's local z
          c("length", length, field::required("a length [m]") | field::non_negative("[m]"));
        });
        break;
      case Kind::Octomap:
        // an OctoMap .bt (its occupied voxels), read as an absolute path
        a("octomap", octomap, field::text(Text::File));
        break;
    }
    // in the world frame (for a moving obstacle: at t = 0)
    a("pose", pose);
    // keyframed poses over time; any primitive may move, an octomap may not
    a("motion", motion, field::omitted_if_default());
  }
};

struct WorldConfig {
  bool ground = true;
  std::vector<ObstacleConfig> obstacles;

  template <class Archive>
  void visit(Archive& a) {
    // the plane z = 0
    a("ground", ground);
    a("obstacles", obstacles, field::list("a list of obstacles") | field::unique("obstacle name"));
  }
};

struct MapConfig {
  struct Bounds {
    Vec3 min{-1.0, -1.0, 0.0};
    Vec3 max{1.0, 1.0, 1.3};

    template <class Archive>
    void visit(Archive& a) {
      // [m] world frame
      a("min", min);
      // [m] world frame, > min on every axis
      a("max", max);
    }
  };
  double voxel_size = 0.02;
  Bounds bounds;
  bool robot_base_as_obstacle = true;
  std::int64_t max_voxels = 50'000'000;

  template <class Archive>
  void visit(Archive& a) {
    // [m] the edge of one voxel
    a("voxel_size", voxel_size, field::positive("[m]"));
    a("bounds", bounds);
    // mark the base's footprint occupied
    a("robot_base_as_obstacle", robot_base_as_obstacle);
    // a bigger map is an error (memory, EDT time)
    a("max_voxels", max_voxels, field::positive());
  }
};

struct TaskConfig {
  struct Approach {
    Vec3 direction{0, 0, -1};
    double distance = 0.10;

    template <class Archive>
    void visit(Archive& a) {
      // unit (normalised on load), world frame
      a("direction", direction, field::unit_vector());
      // [m] the approach point lies this far before the goal
      a("distance", distance, field::non_negative("[m]"));
    }
  };
  struct Tolerance {
    double position = 0.001;
    double orientation = 0.02;

    template <class Archive>
    void visit(Archive& a) {
      // [m]
      a("position", position, field::positive("[m]"));
      // [rad]
      a("orientation", orientation, field::positive("[rad]"));
    }
  };
  enum class GoalKind { Pose, Joints };
  GoalKind goal_kind = GoalKind::Pose;
  Pose goal;                   // GoalKind::Pose
  std::vector<double> goal_q;  // [rad] GoalKind::Joints, one per joint, within the limits
  std::vector<Vec3> via;
  Approach approach;
  /// The file (a variant, a --set) wrote `approach` itself; not a key. The
  /// thesis's A* uses the default approach either way; rrt_connect only a
  /// written one. effective_scenario.yaml writes the block only then (or
  /// when it differs from the default), so a rerun of it plans the same.
  bool approach_given = false;
  Tolerance tolerance;
  double timeout = 30.0;

  template <class Archive>
  void visit(Archive& a) {
    // the goal: exactly one of a tool pose in the world frame (`goal`) or a
    // joint configuration [rad] (`goal_q`, checked against the robot)
    a.choice(goal_kind, {{"goal", GoalKind::Pose}, {"goal_q", GoalKind::Joints}});
    if (goal_kind == GoalKind::Pose) a("goal", goal, field::required("a pose {xyz, rpy}"));
    else a("goal_q", goal_q, field::required("a list of joint positions [rad]"));
    // [m] intermediate goals, in order
    a("via", via, field::list("a list of [x, y, z]"));
    if constexpr (requires { Archive::kWrites; }) {
      // the writer: a written approach, or one edited in memory (GUI)
      const Approach schema_default;
      if (approach_given || approach.distance != schema_default.distance ||
          approach.direction != schema_default.direction)
        a("approach", approach);
    } else {
      a("approach", approach);
    }
    a("tolerance", tolerance);
    // [s] of simulated time
    a("timeout", timeout, field::positive("[s]"));
  }
};

struct SimConfig {
  double dt = 0.001;
  Vec3 gravity{0, 0, -9.81};
  bool abort_on_limit_violation = true;
  bool stop_on_contact = true;

  template <class Archive>
  void visit(Archive& a) {
    // [s] the control and physics step
    a("dt", dt, field::positive("[s]"));
    // [m/s^2]
    a("gravity", gravity);
    // emulate the Panda's reflex
    a("abort_on_limit_violation", abort_on_limit_violation);
    // end the run at the first robot-obstacle contact
    a("stop_on_contact", stop_on_contact);
  }
};

/// When the net (planner map, distance field, the stages' obstacle poses,
/// the dampers' proximity pairs) sees the moving obstacles: a camera takes a
/// frame every 1 / rate_hz seconds, available latency_s after it was taken.
/// The monitors always judge against the true poses.
struct PerceptionConfig {
  double rate_hz = 30.0;
  double latency_s = 0.033;
  bool operator==(const PerceptionConfig&) const = default;

  template <class Archive>
  void visit(Archive& a) {
    // [Hz] frames per second (a depth camera: 30)
    a("rate_hz", rate_hz, field::positive("[Hz]"));
    // [s] from a frame's exposure to the net's use of it
    a("latency_s", latency_s, field::non_negative("[s]"));
  }
};

/// When the net replans by itself during a run (scenes with moving
/// obstacles only: a static world never blocks a plan it was planned in).
/// At every camera frame that moved something, the remaining plan is
/// checked against the moving obstacles where the net now sees them: the
/// tool path (a tool-space plan) or the joint path (a joint-space plan,
/// whole arm) coming within `margin` of one, and closer than the robot is
/// now, is blocked. An arm that has not moved its tool by 1 cm for
/// `hold_time` while its goal is not reached and speed and separation
/// monitoring is not slowing it (a damper holding it) is held. Either way
/// the current task is planned again from the current state (runner/replan.h);
/// a plan that fails leaves the old one running, to be tried again.
struct ReplanConfig {
  bool when_blocked = true;
  double margin = 0.02;
  double hold_time = 1.5;
  std::int64_t max_replans = 10;
  double min_interval = 0.5;
  bool operator==(const ReplanConfig&) const = default;

  template <class Archive>
  void visit(Archive& a) {
    // replan when the remaining plan is blocked or the arm held
    a("when_blocked", when_blocked);
    // [m] the remaining plan must stay this far from the moving obstacles
    a("margin", margin, field::non_negative("[m]"));
    // [s] an arm held this long replans (0: never for being held)
    a("hold_time", hold_time, field::non_negative("[s]"));
    // replans (attempts) per run at most
    a("max_replans", max_replans, field::non_negative());
    // [s] between two replans at least
    a("min_interval", min_interval, field::non_negative("[s]"));
  }
};

/// Speed and separation monitoring (ISO/TS 15066:2016, 5.5.4) against every
/// moving obstacle (each counts as a body part of a person): the monitor
/// always runs in scenes with moving obstacles; `speed_scaling` also slows
/// the robot's reference so that the separation stays above S_p.
struct SsmConfig {
  bool speed_scaling = false;
  double person_speed = 1.6;
  double intrusion = 0.0;
  double sensor_uncertainty = 0.01;
  double robot_uncertainty = 0.001;
  double robot_speed = 0.3;
  double margin = 0.03;
  bool operator==(const SsmConfig&) const = default;

  template <class Archive>
  void visit(Archive& a) {
    // slow and stop the robot as a person approaches (engine-side, any pipeline)
    a("speed_scaling", speed_scaling);
    // [m/s] v_h: ISO 13855's walking approach speed
    a("person_speed", person_speed, field::non_negative("[m/s]"));
    // [m] C: how far a body part reaches past the sensed boundary (ISO 13855)
    a("intrusion", intrusion, field::non_negative("[m]"));
    // [m] Z_d: the person's position uncertainty (the sensor)
    a("sensor_uncertainty", sensor_uncertainty, field::non_negative("[m]"));
    // [m] Z_r: the robot's position uncertainty
    a("robot_uncertainty", robot_uncertainty, field::non_negative("[m]"));
    // [m/s] the fastest robot point at full speed; scaling plans with it
    a("robot_speed", robot_speed, field::positive("[m/s]"));
    // [m] scaling keeps this much above S_p (the robot slows with a lag)
    a("margin", margin, field::non_negative("[m]"));
  }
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
  std::string plugin;
  std::vector<ParamEntry> params;
  /// The entry named `key`, or nullptr.
  const ParamEntry* find(std::string_view key) const;

  template <class Archive>
  void visit(Archive& a) {
    // a plugin name, never a path
    a("plugin", plugin, field::non_empty("a plugin name") | field::text(Text::PluginName));
    // in file order; checked against the plugin's declared parameters by the runner
    a("params", params);
  }
};

struct PipelineConfig {
  PluginConfig planner{default_plugin(Stage::Planner), {}};
  PluginConfig trajectory{default_plugin(Stage::Trajectory), {}};
  PluginConfig guidance{default_plugin(Stage::Guidance), {}};
  PluginConfig controller{default_plugin(Stage::Controller), {}};
  PluginConfig& operator[](Stage stage);
  const PluginConfig& operator[](Stage stage) const;

  template <class Archive>
  void visit(Archive& a) {
    for (Stage stage : kStages) a(to_string(stage), (*this)[stage]);
  }
};

struct Scenario {
  std::string name;
  std::string description;
  RobotConfig robot;
  WorldConfig world;
  PerceptionConfig perception;
  SsmConfig ssm;
  ReplanConfig replan;
  MapConfig map;
  std::vector<TaskConfig> tasks;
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

  /// The file's keys (the members above `variant_names`).
  template <class Archive>
  void visit(Archive& a) {
    // [a-z0-9_-]+: output folders are named after it
    a("name", name, field::required("a scenario name") | field::text(Text::Name));
    a("description", description);
    a("robot", robot);
    a("world", world);
    // written to effective_scenario.yaml only when it differs from the defaults
    a("perception", perception, field::omitted_if_default());
    // written only when it differs from the defaults
    a("ssm", ssm, field::omitted_if_default());
    // written only when it differs from the defaults
    a("replan", replan, field::omitted_if_default());
    a("map", map);
    // `task:` (one) or `tasks:` (done in order); never empty
    a.one_or_list("task", "tasks", tasks, field::required("a task {goal, ...}"));
    a("sim", sim);
    a("pipeline", pipeline);
    // name -> overrides, applied (and removed) before the rest is read
    a.reserved("variants");
  }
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

/// The effective scenario: every default filled in, no variants; files as
/// portable_path() writes them (bundled assets as `bundled:...`, others
/// absolute), so that it reads the same from any folder. Loading it gives
/// the same Scenario; doubles round-trip exactly.
std::string to_yaml(const Scenario& scenario);

/// An error in the standard format, for checks made after loading (plugin
/// parameters against their schema). `what` is "expected ..., got ...".
ScenarioError error_at(const Scenario& scenario, const SourceMark& mark,
                       std::string_view key_path, std::string_view what);

/// The checks that need the robot: initial_q's length and joint limits, and
/// the tool's parent link. Throws ScenarioError.
void check_against_robot(const Scenario& scenario, const RobotModel& robot);

}  // namespace vsnet
