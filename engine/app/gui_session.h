#pragma once
// What the GUI edits and runs, without any window: the scenario being edited,
// the plugin registry and the one Simulation that runs it. Every button of the
// panel and every line of a `--commands` file becomes a command line that
// run_command (gui_commands.h) turns into one of these calls, between frames,
// so the panel can be driven (and tested) without any widget.
//
// "One runner": an edit never patches a running simulation. It changes the
// Scenario (validated by the same YAML loader as `vsnet run`, by writing it
// with to_yaml and reading it back with --set style overrides) and a replan
// constructs a new Simulation from it (runner/replan.h, as Python does).
// save() writes the scenario of the current run, so `vsnet run` of the saved
// file reproduces that run.
//
// Lifetime: the mutating calls below may replace the Simulation. The GUI's
// drawing code gets only a `const GuiSession&` and queues commands, which the
// app runs after the frame is drawn: nothing drawn can hold a view of a
// Simulation across a call that replaces it.

#include <chrono>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/simulation.h"
#include "vsnet/scenario/scenario.h"

namespace vsnet {

/// Time series for the live plots, one sample every `stride` ticks so that a
/// long run stays within `capacity` samples (the stride doubles when full).
/// A replan keeps it (the times run on); a reset or an open clears it.
struct PlotHistory {
  std::vector<float> t;            // [s] since the reset, across replans
  std::vector<float> cross_track;  // [m]
  std::vector<float> speed;        // [m/s] |tool linear velocity|
  std::vector<float> v_ref;        // [m/s] |v_ref|
  std::vector<float> tick_us;      // [us] wall time of one tick as the GUI measured it
  std::vector<float> controller_p50, controller_p99;  // [us] the runner's controller timing so far
  std::vector<std::vector<float>> q;                  // [rad] per joint
  std::vector<Eigen::Vector3f> tool;                  // [m] tool trace, world
  std::vector<float> replans;                         // [s] when each replan started
  // the least clearance of every tick so far (every tick, not only the sampled ones)
  double min_clearance_m = std::numeric_limits<double>::infinity();
  std::string min_clearance_link, min_clearance_obstacle;
  double cross_track_max_m = 0.0;  // of every tick so far
  long long stride = 1;
  long long ticks_seen = 0;
  std::size_t capacity = 4000;

  void clear(int dof);
  /// After a tick of `sim`, whose t = 0 is `time_offset` [s] into the history.
  void record(const Simulation& sim, double time_offset, double tick_us);

 private:
  float last_p50_ = 0.0f, last_p99_ = 0.0f;
};

/// One status message, kept whole for the log panel.
struct LogEntry {
  double t = 0.0;  // [s] history time when it was said
  std::string text;
  bool error = false;
};

class GuiSession {
 public:
  explicit GuiSession(std::vector<std::string> plugin_search_path);

  // ---- file
  /// Loads `path` with `variant` ("" = base) and starts a fresh run. False
  /// (and error()) when the file is bad; the previous scenario stays.
  bool open(const std::string& path, const std::string& variant = "");
  /// The same file with another variant (edits are dropped: a variant is a
  /// different starting scenario).
  bool select_variant(const std::string& variant);
  /// Writes the scenario of the current run as YAML.
  bool save(const std::string& path);
  /// The recent-files list shown by the panel (most recent first, absolute).
  void set_recent(std::vector<std::string> recent);

  // ---- edits (take effect at the next replan / reset)
  /// `key.path=value` as `vsnet run --set` takes it, on the edited scenario.
  bool set(const std::string& key, const std::string& yaml_value);
  /// Switches a stage to another plugin; its parameters go back to defaults.
  bool set_plugin(Stage stage, const std::string& plugin);
  /// Moves the goal of the current task ("goal") or the obstacle `name`.
  bool move(const std::string& what, const Eigen::Vector3d& xyz);
  /// Undoes / redoes the last edit of the edited scenario. False when none.
  bool undo();
  bool redo();

  // ---- running
  /// A new Simulation of the edited scenario continuing from the current
  /// joint positions (clamped into the limits, at rest) with the tasks not
  /// yet reached (once all are, the last one again: its goal was just moved),
  /// planned at once; refused (false, the old run stays) when that start is
  /// in collision in the edited world.
  bool replan();
  /// A new Simulation of the edited scenario from its initial_q.
  bool reset();
  /// Up to n ticks, recording the plots. Returns the ticks actually run.
  long long step(long long n);
  /// Steps until the run ends (bounded by the tasks' timeouts).
  void run_to_end();

  // ---- messages
  /// Adds a message to the log (and the status line).
  void note(const std::string& text, bool error = false);

  // ---- views (valid until the next non-const call)
  const Simulation* sim() const { return sim_.get(); }
  const Scenario& edited() const { return edited_; }
  /// The scenario the current run was built from (what save() writes).
  const Scenario& running() const { return running_; }
  const PluginRegistry& registry() const { return registry_; }
  const std::string& path() const { return path_; }
  const std::vector<std::string>& variant_names() const { return variant_names_; }
  const std::vector<std::string>& recent() const { return recent_; }
  const PlotHistory& history() const { return history_; }
  /// Index into edited().tasks of the current run's task 0 (> 0 after a
  /// replan that followed a reached task).
  std::size_t first_task() const { return first_task_; }
  /// Index into edited().tasks of the task being run (clamped to the last).
  std::size_t current_task() const;
  /// [s] since the last reset or open, across replans.
  double time() const;
  /// Edits made since the file was opened or saved.
  bool unsaved() const { return unsaved_; }
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  /// The last error (empty when the last call succeeded).
  const std::string& error() const { return error_; }
  /// The last message (last action or error), whole.
  const std::string& message() const { return message_; }
  const std::vector<LogEntry>& log() const { return log_; }
  /// Bumped whenever the Simulation is replaced (the renderer rebuilds caches).
  int generation() const { return generation_; }
  /// Bumped whenever anything shown may have changed (the GUI redraws).
  long long revision() const { return revision_; }

 private:
  bool fail(const std::string& what);
  bool say(const std::string& what);
  bool start(const Scenario& scenario, bool keep_history);
  bool commit(const Scenario& edited, const std::vector<std::string>& sets);
  void remember(const std::string& path);
  bool step_history(std::vector<Scenario>& from, std::vector<Scenario>& onto, const char* verb, const char* done);

  PluginRegistry registry_;
  std::string path_;
  std::vector<std::string> variant_names_;
  std::vector<std::string> recent_;
  Scenario edited_, running_;
  std::vector<Scenario> undo_, redo_;
  std::unique_ptr<Simulation> sim_;
  PlotHistory history_;
  std::size_t first_task_ = 0;
  double time_offset_ = 0.0;  // [s] of the runs before the current one, since the reset
  bool unsaved_ = false;
  std::string error_, message_;
  std::vector<LogEntry> log_;
  int generation_ = 0;
  long long revision_ = 0;
};

}  // namespace vsnet
