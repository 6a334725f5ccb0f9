#pragma once
// The boundary between the engine and its plugins: the four stage interfaces
// of the pipeline (planner -> trajectory -> guidance -> controller), the data
// they exchange, the parameter schema, and the one C entry point a plugin
// exports. Everything a plugin needs is in this header; plugins include
// nothing else of the engine except model/robot_model.h (Jacobian, limits).
//
// All quantities are SI: m, rad, s; world frame unless said otherwise.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vsnet/model/robot_model.h"

// Symbols the engine exports to plugins, which are compiled with hidden
// visibility: keep the typeinfo of thrown types shared across the boundary.
#define VSNET_API __attribute__((visibility("default")))

namespace vsnet {

/// Bumped whenever anything in this header changes incompatibly; the loader
/// refuses plugins built against another version.
inline constexpr int kPluginApiVersion = 4;  // 2: ControllerInput::proximity; 3: Controller::proximity_cutoff; 4: Path::reason

enum class PluginKind { Planner, Trajectory, Guidance, Controller };
inline constexpr PluginKind kAllPluginKinds[] = {PluginKind::Planner, PluginKind::Trajectory,
                                                 PluginKind::Guidance, PluginKind::Controller};

/// "planner", "trajectory", "guidance", "controller".
const char* to_string(PluginKind kind);
/// Inverse of to_string; false when `text` names no kind.
bool parse_plugin_kind(std::string_view text, PluginKind& kind);

// ---------------------------------------------------------------------------
// Parameters

enum class ParamType { Number, Integer, Bool, String, Vector };  // Vector = list of numbers
/// "number", "integer", "bool", "string", "vector".
const char* to_string(ParamType type);

/// One declared parameter. Plain data so that a plugin can declare its schema
/// as a constant array; use designated initializers, the rest defaults.
struct ParamSpec {
  const char* name = "";
  ParamType type = ParamType::Number;
  const char* default_value = "";  // YAML text: "0.15", "true", "[0, 0, 1]", "exponential"
  const char* unit = "";           // "m", "m/s", "rad", "1/s", "" for none
  double min = -std::numeric_limits<double>::infinity();  // inclusive; Number/Integer, and
  double max = std::numeric_limits<double>::infinity();   // each element of a Vector
  const char* choices = nullptr;  // String only: "a|b|c", or nullptr for free text
  const char* doc = "";           // one line
  std::size_t size = 0;           // Vector only: required length, 0 = any
};

/// A bad parameter: `key()` is the parameter name, `message()` says what was
/// expected and what was found; what() is "key: message".
class VSNET_API ParamError : public std::runtime_error {
 public:
  ParamError(std::string key, std::string message);
  ~ParamError() override;
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::string key_;
  std::string message_;
};

struct PluginInfo;

/// Parameters after validation, as given to a plugin's create(): typed, every
/// declared parameter present (defaults filled in). Only make_params() fills
/// one; a default-constructed Params means "all defaults" to the registry.
class VSNET_API Params {
 public:
  struct Value {
    std::string name;
    ParamType type = ParamType::Number;
    std::string text;  // canonical YAML text, for effective_scenario.yaml and listings
    double number = 0.0;
    int integer = 0;
    bool boolean = false;
    std::string string;
    std::vector<double> vector;
  };

  // Each throws ParamError when the name is not declared or has another type.
  double number(std::string_view name) const;
  int integer(std::string_view name) const;
  bool boolean(std::string_view name) const;
  const std::string& string(std::string_view name) const;
  const std::vector<double>& vector(std::string_view name) const;
  /// Canonical YAML text of a value ("0.05", "[0, 0, 1]", "true", "linear").
  const std::string& text(std::string_view name) const;
  bool has(std::string_view name) const;

  /// In schema order.
  const std::vector<Value>& values() const { return values_; }
  /// Which plugin's schema these were validated against ("" when default-constructed).
  PluginKind kind() const { return kind_; }
  const std::string& plugin() const { return plugin_; }
  bool empty() const { return plugin_.empty(); }

 private:
  friend Params make_params(const PluginInfo&,
                            const std::vector<std::pair<std::string, std::string>>&);
  const Value& get(std::string_view name, ParamType type) const;

  PluginKind kind_ = PluginKind::Planner;
  std::string plugin_;
  std::vector<Value> values_;
};

/// Validates raw (key, YAML text) pairs against a plugin's schema and fills in
/// defaults. Throws ParamError naming the key: unknown keys (listing the
/// declared ones), keys given twice, wrong types, out-of-range numbers, values
/// outside the choices, vectors of the wrong length, non-finite numbers.
VSNET_API Params make_params(const PluginInfo& info,
                             const std::vector<std::pair<std::string, std::string>>& raw = {});

// ---------------------------------------------------------------------------
// Data exchanged between the stages

/// The workspace distance field (squared EDT of the occupancy grid). Comes
/// with a later issue; plugins receive `const DistanceField*`, possibly null.
class DistanceField;

struct TaskSpec {
  Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();  // tool pose, world
  std::vector<Eigen::Vector3d> via;                        // [m] intermediate goals, in order
  Eigen::Vector3d approach_direction = -Eigen::Vector3d::UnitZ();  // unit; the tool moves along it into the goal
  double approach_distance = 0.0;      // [m] point A = goal - distance * direction
  double position_tolerance = 0.001;   // [m]
  double orientation_tolerance = 0.02; // [rad]
};

struct PlannerInput {
  const DistanceField* field = nullptr;  // null when none is built
  Eigen::Isometry3d start_tool = Eigen::Isometry3d::Identity();  // world
  TaskSpec task;
  Eigen::AlignedBox3d bounds;  // [m] the mapped workspace; empty when unknown
};

struct Path {
  std::vector<Eigen::Vector3d> waypoints;  // [m] world, first = tool start, last = goal
  Eigen::Quaterniond goal_orientation = Eigen::Quaterniond::Identity();
  /// Why plan() or build() did not return Ok, for the user ("goal (0.5, 0, 0.3)
  /// is in an occupied voxel"); result.json's message carries it.
  std::string reason;
};

enum class PlanStatus { Ok, NoPath, InvalidInput };
const char* to_string(PlanStatus status);

/// A curve parametrised by arc length s in [0, length()]; queries outside
/// that range clamp to it.
class Curve {
 public:
  virtual ~Curve() = default;
  virtual double length() const = 0;                                 // [m]
  virtual Eigen::Vector3d position(double s) const = 0;              // [m]
  virtual Eigen::Vector3d tangent(double s) const = 0;               // dC/ds, unit-ish
  virtual Eigen::Vector3d second_derivative(double s) const = 0;     // d2C/ds2 [1/m]
  /// Arc length of the point of the curve closest to p, searching near
  /// hint_s first (the previous answer) so that a path passing close to
  /// itself keeps its branch. A NaN hint asks for the global closest point.
  virtual double closest(const Eigen::Vector3d& p, double hint_s) const = 0;
};

struct RobotState {
  double t = 0.0;         // [s] simulated time
  Eigen::VectorXd q;      // [rad] measured
  Eigen::VectorXd dq;     // [rad/s] measured
  Eigen::VectorXd dq_cmd_prev;      // [rad/s] the last command (zeros before the first)
  Eigen::VectorXd dq_cmd_prevprev;  // [rad/s] the one before it
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();  // world
  Eigen::Vector3d tool_linear_velocity = Eigen::Vector3d::Zero();   // [m/s] world
  Eigen::Vector3d tool_angular_velocity = Eigen::Vector3d::Zero();  // [rad/s] world
};

struct Reference {
  Eigen::Vector3d v_ref = Eigen::Vector3d::Zero();  // [m/s] world
  Eigen::Vector3d w_ref = Eigen::Vector3d::Zero();  // [rad/s] world
  double s_star = 0.0;    // [m] arc length of the closest curve point
  double progress = 0.0;  // s_star / length in [0, 1]
  Eigen::Vector3d cross_track = Eigen::Vector3d::Zero();  // [m] from the tool to C(s_star)
};

/// A robot link close to an obstacle, for whole-arm avoidance: the engine
/// reports, every tick, each (link, obstacle) pair closer than its proximity
/// cutoff with the closest points and the Jacobian of the link's point.
struct ProximityPair {
  int link = -1;       // URDF link index (RobotModel::links())
  int obstacle = -1;   // obstacle index in the scenario's world.obstacles order
  double distance = 0.0;                                    // [m] signed, < 0 penetrating
  Eigen::Vector3d point_robot = Eigen::Vector3d::Zero();     // [m] world, on the link's surface
  Eigen::Vector3d point_obstacle = Eigen::Vector3d::Zero();  // [m] world, on the obstacle's surface
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();         // unit, from the obstacle towards the link
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_point;          // 3 x n, world: d(point_robot)/dq, point fixed on the link
};

struct ControllerInput {
  const RobotState* state = nullptr;
  const Reference* reference = nullptr;
  const Jacobian* J = nullptr;  // 6 x n tool Jacobian, world frame, rows linear then angular
  const std::vector<JointLimits>* limits = nullptr;  // n entries
  double dt = 0.001;  // [s] control period
  /// Link-obstacle pairs within the controller's proximity_cutoff(), nearest
  /// first; null when it asks for none.
  const std::vector<ProximityPair>* proximity = nullptr;
};

enum class ControlStatus { Ok, Degraded /* a safety clamp changed the command, e.g. braking */, Failed };
const char* to_string(ControlStatus status);

// ---------------------------------------------------------------------------
// The stages: each plugin instance implements exactly one. The hot-path calls
// return statuses; throwing is for bugs (the runner catches and fails the run).

class Planner {
 public:
  virtual ~Planner() = default;
  virtual PlanStatus plan(const PlannerInput& input, Path& out) = 0;
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual PlanStatus build(const Path& path) = 0;
  /// Owned by the instance; valid until the next build() or destruction.
  virtual const Curve& curve() const = 0;
};

class Guidance {
 public:
  virtual ~Guidance() = default;
  /// Forget the state of the previous run (e.g. the warm-start s*).
  virtual void reset() = 0;
  virtual Reference update(const Curve& curve, const RobotState& state,
                           const Eigen::Quaterniond& goal_orientation,
                           const DistanceField* field) = 0;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual void reset() = 0;
  /// dq_cmd [rad/s] is resized by the caller to n.
  virtual ControlStatus update(const ControllerInput& input, Eigen::VectorXd& dq_cmd) = 0;
  /// [m] The engine fills ControllerInput::proximity with the link-obstacle
  /// pairs nearer than this (at most ProximityQuery's 0.5 m), and counts that
  /// time in controller_us; 0, the default, computes none. Asked once per run,
  /// after construction, so it may depend on the parameters.
  virtual double proximity_cutoff() const { return 0.0; }
};

template <class Stage> struct StageKind;
template <> struct StageKind<Planner> { static constexpr PluginKind value = PluginKind::Planner; };
template <> struct StageKind<Trajectory> { static constexpr PluginKind value = PluginKind::Trajectory; };
template <> struct StageKind<Guidance> { static constexpr PluginKind value = PluginKind::Guidance; };
template <> struct StageKind<Controller> { static constexpr PluginKind value = PluginKind::Controller; };

// ---------------------------------------------------------------------------
// The entry point

/// A fingerprint of the layout of everything passed by reference across the
/// boundary. Catches plugins built with other Eigen alignment or another
/// standard library ABI, which the API version cannot see.
constexpr std::uint64_t plugin_layout_hash() {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t v) { h = (h ^ v) * 1099511628211ull; };
  mix(sizeof(ParamSpec)); mix(alignof(ParamSpec));
  mix(sizeof(Params)); mix(sizeof(std::string)); mix(sizeof(std::vector<double>));
  mix(sizeof(TaskSpec)); mix(alignof(TaskSpec));
  mix(sizeof(PlannerInput)); mix(alignof(PlannerInput));
  mix(sizeof(Path)); mix(alignof(Path));
  mix(sizeof(RobotState)); mix(alignof(RobotState));
  mix(sizeof(Reference)); mix(alignof(Reference));
  mix(sizeof(ControllerInput)); mix(sizeof(JointLimits)); mix(sizeof(ProximityPair));
  mix(sizeof(Eigen::VectorXd)); mix(sizeof(Jacobian));
  return h;
}

/// What a plugin's entry point returns: a static constant in the plugin.
struct PluginInfo {
  int api_version = kPluginApiVersion;     // the version the plugin was built against
  std::size_t info_size = 0;               // sizeof(PluginInfo) as the plugin saw it
  std::uint64_t layout_hash = 0;           // plugin_layout_hash() as the plugin saw it
  PluginKind kind = PluginKind::Planner;
  const char* name = "";                   // [a-z0-9_]+, unique per kind
  const char* version = "";                // the plugin's own version, "1.0.0"
  const char* description = "";            // one line
  const ParamSpec* params = nullptr;
  std::size_t param_count = 0;
  bool needs_distance_field = false;       // refuse to run without one
  /// Returns a new Stage* (the plugin's kind) cast to void*, or nullptr with a
  /// message written into `error` (NUL-terminated, at most error_capacity
  /// bytes). Must not throw.
  void* (*create)(const Params* params, char* error, std::size_t error_capacity) = nullptr;
  /// Deletes what create returned (the library that allocated it frees it).
  void (*destroy)(void* instance) = nullptr;
};

namespace plugin_detail {

inline void write_error(char* error, std::size_t capacity, const char* message) {
  if (error == nullptr || capacity == 0) return;
  std::strncpy(error, message, capacity - 1);
  error[capacity - 1] = '\0';
}

template <class Impl>
using StageOf = std::conditional_t<
    std::is_base_of_v<Planner, Impl>, Planner,
    std::conditional_t<std::is_base_of_v<Trajectory, Impl>, Trajectory,
                       std::conditional_t<std::is_base_of_v<Guidance, Impl>, Guidance, Controller>>>;

// Construct Impl(const Params&) and hand it over as its stage base, so the
// engine's static_cast back from void* lands on the right subobject.
template <class Impl>
void* create(const Params* params, char* error, std::size_t capacity) noexcept {
  try {
    return static_cast<void*>(static_cast<StageOf<Impl>*>(new Impl(*params)));
  } catch (const std::exception& e) {
    write_error(error, capacity, e.what());
  } catch (...) {
    write_error(error, capacity, "unknown exception");
  }
  return nullptr;
}

template <class Impl>
void destroy(void* instance) noexcept {
  try {
    delete static_cast<StageOf<Impl>*>(instance);
  } catch (...) {
    // a throwing destructor is a plugin bug; never let it cross the boundary
  }
}

}  // namespace plugin_detail

/// Builds the PluginInfo of a plugin class `Impl`, which derives from one
/// stage and has a constructor `explicit Impl(const Params&)`.
template <class Impl, std::size_t N>
constexpr PluginInfo make_plugin_info(const char* name, const char* version,
                                      const char* description, const ParamSpec (&params)[N],
                                      bool needs_distance_field = false) {
  static_assert(std::is_base_of_v<Planner, Impl> + std::is_base_of_v<Trajectory, Impl> +
                        std::is_base_of_v<Guidance, Impl> + std::is_base_of_v<Controller, Impl> ==
                    1,
                "a plugin class implements exactly one stage");
  PluginInfo info;
  info.api_version = kPluginApiVersion;
  info.info_size = sizeof(PluginInfo);
  info.layout_hash = plugin_layout_hash();
  info.kind = StageKind<plugin_detail::StageOf<Impl>>::value;
  info.name = name;
  info.version = version;
  info.description = description;
  info.params = params;
  info.param_count = N;
  info.needs_distance_field = needs_distance_field;
  info.create = &plugin_detail::create<Impl>;
  info.destroy = &plugin_detail::destroy<Impl>;
  return info;
}

/// For plugins without parameters.
template <class Impl>
constexpr PluginInfo make_plugin_info(const char* name, const char* version,
                                      const char* description,
                                      bool needs_distance_field = false) {
  constexpr ParamSpec none[1] = {};
  PluginInfo info = make_plugin_info<Impl>(name, version, description, none, needs_distance_field);
  info.params = nullptr;
  info.param_count = 0;
  return info;
}

}  // namespace vsnet

/// The name of the one symbol a plugin exports.
#define VSNET_PLUGIN_ENTRY_POINT "vsnet_plugin_info"

/// Defines the plugin's entry point returning `info` (a PluginInfo with static
/// storage), with default visibility; everything else in a plugin is hidden.
///   static constexpr vsnet::PluginInfo kInfo = vsnet::make_plugin_info<Dls>(...);
///   VSNET_PLUGIN(kInfo)
#define VSNET_PLUGIN(info)                                                            \
  extern "C" __attribute__((visibility("default"))) const vsnet::PluginInfo*          \
  vsnet_plugin_info() {                                                               \
    return &(info);                                                                   \
  }
