#pragma once
// The boundary between the engine and its plugins: the four stage interfaces
// of the pipeline (planner -> trajectory -> guidance -> controller), the data
// they exchange, the parameter schema, and the one C entry point a plugin
// exports.
//
// THE SDK. A plugin may include exactly these engine headers (and its own):
//   vsnet/plugin/plugin_api.h      this header: stages, data, parameters, entry point
//   vsnet/plugin/plugin_kind.h     PluginKind (the four stages), VSNET_API
//   vsnet/model/robot_model.h      RobotModel (kinematics, Jacobians, limits), Frame, Poses
//   vsnet/geometry/shapes.h        Shape (what robot_model.h's links are made of)
//   vsnet/geometry/rotation.h      rotation_vector_error and friends (header only)
//   vsnet/model/limit_shaping.h    joint_box, braking_speed, ramp_speed: the limit shaping
//   vsnet/world/distance_field.h   DistanceField, VoxelGrid: read-only views of the workspace EDT
//   vsnet/world/large_buffer.h     the field's storage (included by distance_field.h)
//   vsnet/qp/dense_qp.h            DenseQp, QpSolver: the dense active-set QP solver
//   vsnet/planning/panda_ik.h      PandaIk: the Panda's analytic IK, q7 swept (goal configurations)
//   vsnet/planning/rrt_connect.h   RrtConnect: joint-space RRT-Connect + shortcutting on a WorldQuery
// The list is kSdkHeaders below; tests/unit/test_plugin_sdk_boundary.cpp fails
// when a plugin under plugins/ includes any other engine header, and the
// layout of every type these headers pass across the boundary is in
// plugin_layout_hash(). libvsnet_engine.so exports only these and what is
// marked VSNET_API (the plugin registry, for tools), hidden visibility
// everywhere else: a plugin using anything more fails to link.
//
// THE STAGE FORM (Ruckig's shape). Every stage is called as
//   Status plan|build|update(const XInput& in, XOutput& out)
// where XInput holds const references the engine guarantees (sizes,
// finiteness, non-null: checked once, before the call, see check_input()),
// XOutput is a plain struct the stage fills, and every non-Ok status comes
// with out.reason, one line for the user. Throwing is for bugs: the engine
// catches, and the run ends as an internal fault.
//
// All quantities are SI: m, rad, s; world frame unless said otherwise.

#include <array>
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

#include "vsnet/model/limit_shaping.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/planning/panda_ik.h"
#include "vsnet/planning/rrt_connect.h"
#include "vsnet/qp/dense_qp.h"
#include "vsnet/world/distance_field.h"

// VSNET_API (plugin_kind.h) marks what the engine library exports; it is
// built with hidden visibility, so everything else stays inside it.
#include "vsnet/plugin/plugin_kind.h"

namespace vsnet {

/// Bumped whenever anything in this header changes incompatibly; the loader
/// refuses plugins built against another version.
inline constexpr int kPluginApiVersion = 5;  // 2: ControllerInput::proximity; 3: Controller::proximity_cutoff;
                                             // 4: Path::reason; 5: one form per stage, WorldView, joint-space data
// Source-compatible additions (a new member with a default, every plugin
// builds unchanged) keep the version; their new layout changes
// plugin_layout_hash(), so a plugin built before them is refused with
// "rebuild the plugin". Since 5: ProximityPair::obstacle_velocity.

/// The engine headers a plugin may include (see the top of this header).
inline constexpr const char* kSdkHeaders[] = {
    "vsnet/plugin/plugin_api.h",   "vsnet/plugin/plugin_kind.h",   "vsnet/model/robot_model.h",
    "vsnet/geometry/shapes.h",     "vsnet/geometry/rotation.h",    "vsnet/model/limit_shaping.h",
    "vsnet/world/distance_field.h", "vsnet/world/large_buffer.h",  "vsnet/qp/dense_qp.h",
    "vsnet/planning/panda_ik.h",   "vsnet/planning/rrt_connect.h"};

// ---------------------------------------------------------------------------
// Parameters

enum class ParamType { Number, Integer, Bool, String, Vector };  // Vector = list of numbers
/// "number", "integer", "bool", "string", "vector".
VSNET_API const char* to_string(ParamType type);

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

/// Parameters more than one plugin declares, declared once here so that
/// their meaning, unit and range agree everywhere. Use them in a plugin's
/// schema array: `constexpr ParamSpec kParams[] = {params::kMargin, ...};`.
namespace params {
/// Controllers: the fraction of the velocity, acceleration and jerk limits used.
inline constexpr ParamSpec kMargin = {
    .name = "margin", .type = ParamType::Number, .default_value = "0.95", .unit = "", .min = 0.01,
    .max = 1.0, .doc = "fraction of the velocity, acceleration and jerk limits used"};
/// Controllers: [rad] the distance kept from each joint position limit; the
/// default differs by controller (the thesis's QP keeps none).
constexpr ParamSpec position_margin(const char* default_value) {
  return {.name = "position_margin", .type = ParamType::Number, .default_value = default_value,
          .unit = "rad", .min = 0.0, .doc = "distance kept from each joint position limit"};
}
/// Trajectories: [m] the warm-started closest-point search stays this far
/// either side of the hint.
inline constexpr ParamSpec kWindow = {
    .name = "window", .type = ParamType::Number, .default_value = "0.1", .unit = "m", .min = 0.0,
    .doc = "the warm-started closest-point search stays this far either side of the hint"};
/// Trajectories: [m] how much closer a point outside the window must be to jump there.
inline constexpr ParamSpec kRelockDistance = {
    .name = "relock_distance", .type = ParamType::Number, .default_value = "0.05", .unit = "m",
    .min = 0.0, .doc = "jump to a point outside the window only when it is closer by this much"};
/// Guidance: [m] within this distance of the path's end the speed falls linearly to zero.
inline constexpr ParamSpec kApproachRadius = {
    .name = "approach_radius", .type = ParamType::Number, .default_value = "0.05", .unit = "m", .min = 1e-4,
    .doc = "within this distance of the end the speed falls linearly to zero"};
/// Guidance: [rad/s] the cap on the angular speed of w_ref.
inline constexpr ParamSpec kWMax = {
    .name = "w_max", .type = ParamType::Number, .default_value = "1", .unit = "rad/s", .min = 0.0,
    .doc = "cap on the angular speed"};
}  // namespace params

/// One parameter value as the scenario reader typed it (never re-parsed from
/// text): a quoted "0.5" is a String and is refused where a number is declared.
struct ParamInput {
  enum class Type { Number, Bool, String, NumberList };
  Type type = Type::String;
  double number = 0.0;          // Number (also what an Integer parameter takes, if integral)
  bool boolean = false;         // Bool
  std::string string;           // String
  std::vector<double> numbers;  // NumberList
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
  friend Params make_params(const PluginInfo&, const std::vector<std::pair<std::string, ParamInput>>&);
  const Value& get(std::string_view name, ParamType type) const;

  PluginKind kind_ = PluginKind::Planner;
  std::string plugin_;
  std::vector<Value> values_;
};

/// Validates typed (key, value) pairs against a plugin's schema and fills in
/// defaults. Throws ParamError naming the key: unknown keys (listing the
/// declared ones), keys given twice, wrong types, out-of-range numbers, values
/// outside the choices, vectors of the wrong length, non-finite numbers.
VSNET_API Params make_params(const PluginInfo& info,
                             const std::vector<std::pair<std::string, ParamInput>>& values);
/// The same from YAML text ("0.5", "[0, 0, 1]", "\"text\""), for tools and
/// tests: each text is parsed once into a ParamInput, plain scalars only
/// being numbers or booleans.
VSNET_API Params make_params(const PluginInfo& info,
                             const std::vector<std::pair<std::string, std::string>>& raw = {});
/// One YAML text as make_params reads it; throws ParamError(key, ...) when it is not YAML.
VSNET_API ParamInput parse_param_text(const std::string& key, const std::string& text);

// ---------------------------------------------------------------------------
// The world the stages see

/// Whole-arm collision queries against the scenario's obstacles, for
/// planners that search in joint space. The engine implements it exactly on
/// its whole-arm checker (planning/arm_world_query.h: the capsule-obstacle
/// distances of the clearance monitor, vectorised), where config_free and
/// motion_free also keep the moving links above the ground (when the
/// scenario has one) and apart from each other (the simulator's
/// self-collision pairs); not thread-safe: one query at a time per instance.
class WorldQuery {
 public:
  virtual ~WorldQuery() = default;
  /// [m] min signed distance of the robot's collision capsules to every
  /// obstacle (the ground excluded, as in the clearance monitor) at q [rad];
  /// +inf with no obstacles.
  virtual double clearance(const Eigen::VectorXd& q) const = 0;
  /// clearance(q) >= margin [m], and the same margin from the ground and
  /// between self-collision pairs (the engine's implementation).
  virtual bool config_free(const Eigen::VectorXd& q, double margin) const = 0;
  /// Every q on the straight joint segment qa -> qb has clearance >= margin
  /// [m]. SOUND, not sampled at a fixed resolution: from a configuration with
  /// clearance c, a motion in which no capsule point moves more than
  /// c - margin is free, and point motion is bounded by sum_i |dq_i| r_i, r_i
  /// the largest distance from joint i's axis to the capsules downstream of
  /// it. False when that cannot be certified (also at a contact).
  virtual bool motion_free(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb, double margin) const = 0;
  /// The nearest (link, obstacle) pair at q, "panda_link5 / shelf_top", for
  /// failure reasons ("panda_hand / ground", "panda_link7 / panda_link3"
  /// where config_free's ground or self pairs are nearer); "" with nothing near.
  virtual std::string closest_pair(const Eigen::VectorXd& q) const = 0;
};

/// A world without obstacles: everything is free. For tests and tools.
class EmptyWorldQuery final : public WorldQuery {
 public:
  double clearance(const Eigen::VectorXd&) const override { return std::numeric_limits<double>::infinity(); }
  bool config_free(const Eigen::VectorXd&, double) const override { return true; }
  bool motion_free(const Eigen::VectorXd&, const Eigen::VectorXd&, double) const override { return true; }
  std::string closest_pair(const Eigen::VectorXd&) const override { return ""; }
};

/// Where an obstacle is at the instant of a WorldView.
struct ObstaclePose {
  std::string name;  // as in the scenario's world.obstacles
  /// world <- the obstacle's frame as it was loaded: identity for static
  /// obstacles, whose shapes are given in the world frame; for a moving one
  /// the displacement from its t = 0 pose (shapes at t = pose * shapes at 0).
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// What every stage sees of the world at one instant. Today's worlds are
/// static (version 0 for the whole run); with moving obstacles the engine
/// gives the poses as the net sees them at t (the scenario's `perception`:
/// the newest camera frame, taken at most 1/rate_hz + latency_s earlier)
/// and bumps `version` whenever anything here
/// changed (poses, field, query), so a stage can refresh what it derived
/// from an earlier view only when the version differs.
struct WorldView {
  const WorldQuery& query;                     // whole-arm collision queries
  const std::vector<ObstaclePose>& obstacles;  // in the scenario's world.obstacles order
  /// Null unless some stage declared needs_distance_field; never null for a
  /// stage that did (the engine builds the field only then).
  const DistanceField* field = nullptr;
  double t = 0.0;              // [s] the instant of this view
  std::uint64_t version = 0;   // equal versions: equal worlds
};

// ---------------------------------------------------------------------------
// Data exchanged between the stages

struct TaskSpec {
  Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();  // tool pose, world
  /// [rad] a joint-space goal (the scenario's task.goal_q), dof() entries, or
  /// empty; when set, `goal` is its tool pose (forward kinematics).
  Eigen::VectorXd goal_q;
  std::vector<Eigen::Vector3d> via;                        // [m] intermediate goals, in order
  Eigen::Vector3d approach_direction = -Eigen::Vector3d::UnitZ();  // unit; the tool moves along it into the goal
  double approach_distance = 0.0;      // [m] point A = goal - distance * direction
  /// The scenario wrote task.approach itself (not its default): planners that
  /// invent no approach (rrt_connect) use one only then; the thesis's A* keeps
  /// the default approach of 0.1 m downwards.
  bool approach_given = false;
  double position_tolerance = 0.001;   // [m]
  double orientation_tolerance = 0.02; // [rad]
};

/// The robot as the engine runs it: its model (root frame), where its root
/// stands and which frame is the tool.
struct RobotView {
  const RobotModel& model;       // kinematics and limits, in the robot's root frame
  const Eigen::Isometry3d& base; // world <- robot root
  const Frame& tool;             // the tool frame on its link
};

/// Guaranteed: start_q has model.dof() finite entries (the measured q: inside
/// the position limits unless the run goes on after a limit violation);
/// start_tool is its forward kinematics; the task's numbers are finite.
struct PlannerInput {
  const Eigen::Isometry3d& start_tool;  // world
  const Eigen::VectorXd& start_q;       // [rad] the measured configuration the task starts from
  const RobotView& robot;
  const TaskSpec& task;
  const Eigen::AlignedBox3d& bounds;    // [m] the mapped workspace; empty when unknown
  const WorldView& world;
};

/// The planner's output.
struct Path {
  /// [m] world tool positions, first = tool start, last = goal. At least two,
  /// unless joint_waypoints carries the path instead.
  std::vector<Eigen::Vector3d> waypoints;
  /// [rad] optional joint-space waypoints, first = start_q, each dof()
  /// entries; a planner searching in joint space fills these (and may leave
  /// `waypoints` empty). Empty for today's planners.
  std::vector<Eigen::VectorXd> joint_waypoints;
  Eigen::Quaterniond goal_orientation = Eigen::Quaterniond::Identity();
  /// Why plan() did not return Ok, for the user ("goal (0.5, 0, 0.3) is in
  /// an occupied voxel"); result.json's message carries it.
  std::string reason;
};

enum class PlanStatus { Ok, NoPath, InvalidInput };
VSNET_API const char* to_string(PlanStatus status);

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

/// A joint-space reference q(s) of a trajectory, besides its tool curve: s is
/// either time since the task's start [s] or the tool curve's arc length [m].
class JointReference {
 public:
  enum class Parameter { Time, ArcLength };
  virtual ~JointReference() = default;
  virtual Parameter parameter() const = 0;
  /// s runs over [0, end()]; queries outside clamp to it.
  virtual double end() const = 0;
  /// q(s) [rad], dq/ds [rad per unit of s], d2q/ds2 [rad per unit of s^2];
  /// each resized to dof().
  virtual void evaluate(double s, Eigen::VectorXd& q, Eigen::VectorXd& dq_ds,
                        Eigen::VectorXd& d2q_ds2) const = 0;
};

/// Guaranteed: path has >= 2 finite tool waypoints, or >= 2 joint waypoints
/// of dof() finite entries; every joint waypoint has dof() finite entries.
struct TrajectoryInput {
  const Path& path;
  const RobotView& robot;
  const WorldView& world;
};

struct TrajectoryOutput {
  /// The tool curve; set on Ok. Owned by the trajectory instance, valid until
  /// its next build() or destruction.
  const Curve* curve = nullptr;
  /// Optional joint-space reference, same ownership; null for today's trajectories.
  const JointReference* joint_reference = nullptr;
  std::string reason;  // why build() did not return Ok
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

/// The guidance's output: the motion it asks of the controller.
struct Reference {
  Eigen::Vector3d v_ref = Eigen::Vector3d::Zero();  // [m/s] world
  Eigen::Vector3d w_ref = Eigen::Vector3d::Zero();  // [rad/s] world
  double s_star = 0.0;    // [m] arc length of the closest curve point
  double progress = 0.0;  // s_star / length in [0, 1]
  Eigen::Vector3d cross_track = Eigen::Vector3d::Zero();  // [m] from the tool to C(s_star)
  /// Optional joint reference besides the tool twist: q_ref [rad] and dq_ref
  /// [rad/s], dof() entries each, or both empty (today's guidances).
  Eigen::VectorXd q_ref, dq_ref;
};

/// Guaranteed: state's vectors have robot.model.dof() finite entries, the
/// tool pose is finite; joint_reference is the trajectory's (or null).
struct GuidanceInput {
  const Curve& curve;
  const JointReference* joint_reference;  // null when the trajectory gives none
  const RobotState& state;
  const Eigen::Quaterniond& goal_orientation;  // world
  const RobotView& robot;  // for a guidance that gives a joint reference
  const WorldView& world;
};

struct GuidanceOutput {
  Reference reference;  // the engine resets it to Reference() before each call
  std::string reason;   // why update() did not return Ok
};

enum class GuidanceStatus { Ok, Failed };
VSNET_API const char* to_string(GuidanceStatus status);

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
  /// [m/s] world: the velocity of point_obstacle as fixed on the obstacle,
  /// as the net perceives it (the finite difference of its last two camera
  /// frames); zero for static obstacles, the ground, and an obstacle the
  /// last frame saw at rest. The distance changes at
  /// d' = normal' (J_point qdot - obstacle_velocity) (NEO's damper form).
  Eigen::Vector3d obstacle_velocity = Eigen::Vector3d::Zero();
};

/// The proximity of a controller that asks for none.
inline const std::vector<ProximityPair> kNoProximityPairs;

/// Guaranteed (check_input): n = J.cols() > 0; state.q, dq, dq_cmd_prev and
/// dq_cmd_prevprev have n entries; limits has n entries; dt > 0; every number
/// of state, reference (v_ref, w_ref, s_star, progress, cross_track) and J is
/// finite; q_ref / dq_ref are empty or n entries.
struct ControllerInput {
  const RobotState& state;
  const Reference& reference;
  const Jacobian& J;  // 6 x n tool Jacobian, world frame, rows linear then angular
  const std::vector<JointLimits>& limits;  // n entries
  double dt = 0.001;  // [s] control period
  /// Link-obstacle pairs within the controller's proximity_cutoff(), nearest
  /// first; empty when it asks for none.
  const std::vector<ProximityPair>& proximity = kNoProximityPairs;
};

struct ControllerOutput {
  Eigen::VectorXd dq_cmd;  // [rad/s] the command; the engine sizes it to n before the call
  std::string reason;      // why update() did not return Ok ("braking: joint 4 at its limit")
};

enum class ControlStatus { Ok, Degraded /* a safety clamp changed the command, e.g. braking */, Failed };
VSNET_API const char* to_string(ControlStatus status);

/// "" when the input keeps the contract written above each input struct,
/// else the first breach ("state.q has 6 entries, J has 7 columns"). The
/// engine calls these before every stage call; tests call them to build
/// valid inputs.
VSNET_API std::string check_input(const PlannerInput& in);
VSNET_API std::string check_input(const TrajectoryInput& in);
VSNET_API std::string check_input(const GuidanceInput& in);
VSNET_API std::string check_input(const ControllerInput& in);

// ---------------------------------------------------------------------------
// The stages: each plugin instance implements exactly one. The hot-path calls
// return statuses; throwing is for bugs (the runner catches and fails the run).

class Planner {
 public:
  virtual ~Planner() = default;
  /// `out` comes cleared; on a non-Ok status out.reason says why.
  virtual PlanStatus plan(const PlannerInput& input, Path& out) = 0;
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// `out` comes cleared; on Ok out.curve is set.
  virtual PlanStatus build(const TrajectoryInput& input, TrajectoryOutput& out) = 0;
};

/// The build() of a trajectory whose curve is fitted to the tool waypoints
/// alone: `curve.assign(waypoints)` (false when they define no curve) and
/// the output that points at it.
template <class FittedCurve>
PlanStatus build_from_tool_waypoints(FittedCurve& curve, const TrajectoryInput& in, TrajectoryOutput& out) {
  if (!curve.assign(in.path.waypoints)) {
    out.reason = "the tool waypoints define no curve (this trajectory reads no joint waypoints)";
    return PlanStatus::InvalidInput;
  }
  out.curve = &curve;
  return PlanStatus::Ok;
}

class Guidance {
 public:
  virtual ~Guidance() = default;
  /// Forget the state of the previous run (e.g. the warm-start s*).
  virtual void reset() = 0;
  virtual GuidanceStatus update(const GuidanceInput& input, GuidanceOutput& out) = 0;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual void reset() = 0;
  /// out.dq_cmd comes sized to n; out.reason cleared.
  virtual ControlStatus update(const ControllerInput& input, ControllerOutput& out) = 0;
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
  // parameters
  mix(sizeof(ParamSpec)); mix(alignof(ParamSpec)); mix(sizeof(ParamInput));
  mix(sizeof(Params)); mix(sizeof(Params::Value)); mix(sizeof(std::string)); mix(sizeof(std::vector<double>));
  // the stage forms
  mix(sizeof(WorldView)); mix(sizeof(ObstaclePose)); mix(alignof(ObstaclePose)); mix(sizeof(RobotView));
  mix(sizeof(TaskSpec)); mix(alignof(TaskSpec));
  mix(sizeof(PlannerInput)); mix(sizeof(Path)); mix(alignof(Path));
  mix(sizeof(TrajectoryInput)); mix(sizeof(TrajectoryOutput));
  mix(sizeof(RobotState)); mix(alignof(RobotState));
  mix(sizeof(Reference)); mix(alignof(Reference));
  mix(sizeof(GuidanceInput)); mix(sizeof(GuidanceOutput));
  mix(sizeof(ControllerInput)); mix(sizeof(ControllerOutput)); mix(sizeof(ProximityPair));
  // the rest of the SDK: the model, the field, the limit shaping, the QP solver
  mix(sizeof(RobotModel)); mix(sizeof(Link)); mix(alignof(Link)); mix(sizeof(Frame)); mix(alignof(Frame));
  mix(sizeof(Shape)); mix(alignof(Shape)); mix(sizeof(JointLimits)); mix(sizeof(Inertial));
  mix(sizeof(Poses)); mix(sizeof(Eigen::VectorXd)); mix(sizeof(Jacobian));
  mix(sizeof(VoxelGrid)); mix(sizeof(DistanceField)); mix(alignof(DistanceField));
  mix(sizeof(CommandInterval)); mix(sizeof(JointBox));
  mix(sizeof(qp::DenseQp)); mix(sizeof(qp::QpSolver));
  // the planning services: IK and RRT-Connect
  mix(sizeof(planning::IkOptions)); mix(sizeof(planning::PandaIk)); mix(alignof(planning::PandaIk));
  mix(sizeof(planning::RrtOptions)); mix(sizeof(planning::RrtResult)); mix(sizeof(planning::RrtConnect));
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
  /// The engine builds the workspace distance field only when a stage of the
  /// pipeline declares it needs one; WorldView::field is then never null.
  bool needs_distance_field = false;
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
  extern "C" __attribute__((visibility("default"))) const ::vsnet::PluginInfo*        \
  vsnet_plugin_info() {                                                               \
    return &(info);                                                                   \
  }

/// The usual plugin in one statement: the constant `kInfo` built by
/// make_plugin_info<Impl>(the other arguments) and the entry point returning
/// it. Usable inside the plugin's namespace (the entry point has C linkage
/// wherever it is declared):
///   VSNET_DEFINE_PLUGIN(Dls, "dls", "1.0.0", "damped least squares", kParams)
#define VSNET_DEFINE_PLUGIN(Impl, ...)                                                    \
  static constexpr ::vsnet::PluginInfo kInfo = ::vsnet::make_plugin_info<Impl>(__VA_ARGS__); \
  VSNET_PLUGIN(kInfo)
