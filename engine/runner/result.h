#pragma once
// What one run measured: the fields of result.json (ARCHITECTURE.md Part 1).

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace vsnet {

enum class RunStatus { Reached, Timeout, Collision, LimitViolation, PlanningFailed, ControllerFailed };
const char* to_string(RunStatus status);

struct ContactRecord {
  double t = 0.0;          // [s] when the pair came into contact
  std::string link;        // robot link
  std::string obstacle;    // obstacle name, "ground", or another link (self-collision)
  double depth_m = 0.0;    // [m] deepest penetration while the contact lasted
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
  } timing;
  std::array<PluginStamp, 4> plugins;  // planner, trajectory, guidance, controller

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
