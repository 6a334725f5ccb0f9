#pragma once
// What one run measured: the fields of result.json (ARCHITECTURE.md Part 1).

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace vsnet {

enum class RunStatus { Reached, Timeout, Collision, LimitViolation, PlanningFailed, ControllerFailed };
const char* to_string(RunStatus status);

/// Whether the robot moved while a contact lasted (reported only in scenes
/// with moving obstacles: a person walking into a stopped robot is another
/// event than the robot hitting a person).
enum class RobotMotion { Unreported, Stopped, Moving };
const char* to_string(RobotMotion motion);

struct ContactRecord {
  double t = 0.0;          // [s] when the pair came into contact
  std::string link;        // robot link
  std::string obstacle;    // obstacle name, "ground", or another link (self-collision)
  double depth_m = 0.0;    // [m] deepest penetration while the contact lasted
  /// Moving if some measured |dq_i| > kRobotMovingThreshold at the start of
  /// the step in which the contact began (after it, a push moves any robot).
  RobotMotion robot = RobotMotion::Unreported;
};

/// [rad/s] A robot counts as moving while some measured |dq_i| exceeds this:
/// 0.01 rad/s moves a point 1 m from the axis by 1 cm/s, ten times below the
/// ISO 10218-1 reduced-speed figure's scale of concern and far above the
/// motors' tracking noise at rest (~1e-5 rad/s with the MLCP solver).
inline constexpr double kRobotMovingThreshold = 0.01;

/// One moving obstacle's closest approach to the robot (the truth, every tick).
struct SeparationRecord {
  std::string obstacle;
  double min_separation_m = std::numeric_limits<double>::infinity();
  double t = 0.0;     // [s] when
  std::string link;   // the nearest robot link then
};

/// A tick where the separation fell below the protective separation distance.
struct SsmViolationRecord {
  double t = 0.0;            // [s] the first tick of the episode
  std::string obstacle;      // the body part
  std::string link;          // the nearest robot link
  double separation_m = 0.0; // [m] the smallest separation of the episode
  double protective_m = 0.0; // [m] S_p then
  double duration_s = 0.0;   // [s] how long the separation stayed below S_p
};

/// One replan the net started by itself (ReplanConfig): when, in which
/// task, why, and whether it gave a new plan (else the old one ran on).
struct ReplanRecord {
  double t = 0.0;          // [s]
  int task = 0;            // 1-based, as in the messages
  std::string reason;      // "blocked: ..." or "held: ..."
  bool replanned = false;  // a new plan replaced the old
  std::string message;     // why not, when it did not
};

/// What result.json says about moving obstacles (only when the scene has them).
struct DynamicWorldResult {
  bool present = false;
  double perception_rate_hz = 0.0, perception_latency_s = 0.0;
  std::vector<SeparationRecord> separations;  // per moving obstacle, scenario order
  std::vector<SsmViolationRecord> ssm_violations;  // each episode once (at most 1000)
  long long ssm_violation_ticks = 0;
  double min_ssm_margin_m = std::numeric_limits<double>::infinity();  // min of S - S_p
  double slowed_s = 0.0, stopped_s = 0.0;  // [s] time under speed scaling < 1, and at 0
  long long world_updates = 0;  // camera frames that changed the net's view
  std::vector<ReplanRecord> replans;  // each attempt, in order (at most max_replans)
};

/// What held a run that did not succeed (result.json "why"; diagnosis.h
/// decides it). Numbers are NaN where the run has none (null in JSON).
struct WhyRecord {
  bool present = false;  // only for a run that did not succeed
  int task = 0;          // 1-based: the task the run ended in
  double position_error_m = std::numeric_limits<double>::quiet_NaN();
  double position_tolerance_m = std::numeric_limits<double>::quiet_NaN();
  double orientation_error_rad = std::numeric_limits<double>::quiet_NaN();
  double orientation_tolerance_rad = std::numeric_limits<double>::quiet_NaN();
  bool position_within = false, orientation_within = false;
  double tool_speed_m_s = std::numeric_limits<double>::quiet_NaN();          // at the end
  double tool_angular_speed_rad_s = std::numeric_limits<double>::quiet_NaN();
  bool stalled = false;  // both speeds below diagnosis.h's thresholds
  struct Damper {        // the nearest pair the controller's dampers got on the last tick
    bool present = false;
    std::string link, obstacle;
    double distance_m = 0.0, cutoff_m = 0.0;
  } damper;
  struct JointLimit {  // the joint nearest a position limit at the end
    int joint = 0;     // 1-based; 0: unknown
    std::string side;  // "lower" or "upper"
    double margin_rad = std::numeric_limits<double>::quiet_NaN();
    bool at_limit = false;  // margin below diagnosis.h's kAtLimitRad
  } joint_limit;
  struct Limit {  // the limit monitor's first violation
    bool present = false;
    double t = 0.0;
    int joint = 0;     // 1-based
    std::string kind;  // position, velocity, acceleration, jerk
    double value = 0.0, limit = 0.0;
  } limit_violation;
  struct FirstContact {
    bool present = false;
    ContactRecord contact;
  } contact;
  std::string controller_status, controller_reason;  // the last tick's ("ok", "degraded", "failed")
  std::string summary;  // the short clause (diagnosis.h's why_clause)
};

struct Percentiles {
  double median = 0.0, p99 = 0.0, max = 0.0;
};

struct PluginStamp {
  std::string name, version;
};

struct RunResult {
  std::string scenario, variant = "base";
  RunStatus status = RunStatus::Timeout;
  std::string message;  // why a run failed to plan or control; empty otherwise
  /// A stage threw or broke its contract (exit 3), as opposed to a run that
  /// failed honestly (exit 1). Decided with the status, in one place
  /// (Simulation's end()); the message then starts with "fault: ".
  bool fault = false;
  std::vector<ContactRecord> contacts;
  double min_clearance_m = std::numeric_limits<double>::infinity();
  std::string min_clearance_link, min_clearance_obstacle;
  double time_to_goal_s = std::numeric_limits<double>::quiet_NaN();  // null unless reached
  double final_position_error_m = std::numeric_limits<double>::quiet_NaN();
  double final_orientation_error_rad = std::numeric_limits<double>::quiet_NaN();
  double cross_track_max_m = 0.0, cross_track_rms_m = 0.0;
  std::array<long long, 4> limit_violations{0, 0, 0, 0};  // position, velocity, acceleration, jerk
  double joint_limit_margin_min_rad = std::numeric_limits<double>::infinity();
  int path_waypoints = 0;
  double path_length_m = 0.0;
  struct Timing {
    double edt_ms = 0.0, plan_ms = 0.0, trajectory_ms = 0.0;
    Percentiles controller_us, step_us;
    double wall_s = 0.0, sim_s = 0.0, real_time_factor = 0.0;
    /// [ms] CPU time of the thread that formats and writes trace.csv (off
    /// the tick: step_us holds only the copy of a row's numbers); 0 without a trace
    double trace_writer_cpu_ms = 0.0;
    /// [ms] the thread CPU time of what edt_ms measures (an extension of
    /// the contract's timing, appended after its keys): one thread builds
    /// the map, so this is edt_ms without the waits for a CPU
    double edt_cpu_ms = 0.0;
  } timing;
  std::array<PluginStamp, 4> plugins;  // planner, trajectory, guidance, controller
  DynamicWorldResult dynamic;
  WhyRecord why;  // set when the run ends without success

  bool collision_free() const { return contacts.empty(); }
  bool success() const;
  /// Process exit code per the contract: 0 success, 1 failed run, 3 internal fault (`fault`).
  int exit_code() const;
  /// One line for the terminal.
  std::string summary() const;
};

std::string to_json(const RunResult& result);

/// Median, 99th percentile and maximum of a sample (reordered in place).
Percentiles percentiles(std::vector<double>& samples);

}  // namespace vsnet
