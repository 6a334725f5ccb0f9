#pragma once
// What the GUI edits and runs, without any window: the scenario being edited,
// the plugin registry and the one Simulation that runs it. Every button of the
// panel and every line of a `--commands` file ends up in one of these calls,
// so the panel can be driven (and tested) headless of any widget.
//
// "One runner": an edit never patches a running simulation. It changes the
// Scenario (validated by the same YAML loader as `vsnet run`, by writing it
// with to_yaml and reading it back with --set style overrides) and a replan
// constructs a new Simulation from it. save() writes the scenario of the
// current run, so `vsnet run` of the saved file reproduces that run.

#include <chrono>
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
struct PlotHistory {
  std::vector<float> t;            // [s]
  std::vector<float> cross_track;  // [m]
  std::vector<float> speed;        // [m/s] |tool linear velocity|
  std::vector<float> v_ref;        // [m/s] |v_ref|
  std::vector<float> tick_us;      // [us] wall time of one tick as the GUI measured it
  std::vector<float> controller_p50, controller_p99;  // [us] the runner's controller timing so far
  std::vector<std::vector<float>> q;                  // [rad] per joint
  std::vector<Eigen::Vector3f> tool;                  // [m] tool trace, world
  long long stride = 1;
  long long ticks_seen = 0;
  std::size_t capacity = 4000;

  void clear(int dof);
  void record(const Simulation& sim, double tick_us);

 private:
  float last_p50_ = 0.0f, last_p99_ = 0.0f;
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
  /// The recent-files list shown by the panel (most recent first).
  void set_recent(std::vector<std::string> recent);

  // ---- edits (take effect at the next replan / reset)
  /// `key.path=value` as `vsnet run --set` takes it, on the edited scenario.
  bool set(const std::string& key, const std::string& yaml_value);
  /// Switches a stage to another plugin; its parameters go back to defaults.
  bool set_plugin(Stage stage, const std::string& plugin);
  /// Replaces the edited scenario (the panel's numeric fields edit a copy),
  /// with `sets` ("key.path=value", as --set) applied; checked as vsnet run would.
  bool commit(const Scenario& edited, const std::vector<std::string>& sets = {});
  /// Moves the goal of task `task` or the obstacle `name` ("goal" for task 0).
  bool move(const std::string& what, const Eigen::Vector3d& xyz);

  // ---- running
  /// A new Simulation of the edited scenario starting from the current
  /// joint positions (at rest), planned at once.
  bool replan();
  /// A new Simulation of the edited scenario from its initial_q.
  bool reset();
  /// Up to n ticks, recording the plots. Returns the ticks actually run.
  long long step(long long n);
  /// Steps until the run ends (bounded by the tasks' timeouts).
  void run_to_end();

  // ---- views
  const Simulation* sim() const { return sim_.get(); }
  const Scenario& edited() const { return edited_; }
  /// The scenario the current run was built from (what save() writes).
  const Scenario& running() const { return running_; }
  const PluginRegistry& registry() const { return registry_; }
  const std::string& path() const { return path_; }
  const std::vector<std::string>& variant_names() const { return variant_names_; }
  const std::vector<std::string>& recent() const { return recent_; }
  const PlotHistory& history() const { return history_; }
  /// The last error (empty when the last call succeeded).
  const std::string& error() const { return error_; }
  /// A one-line message for the status bar (last action or error).
  const std::string& message() const { return message_; }
  /// Bumped whenever the Simulation is replaced (the renderer rebuilds caches).
  int generation() const { return generation_; }

 private:
  bool fail(const std::string& what);
  bool start(const Scenario& scenario);
  void remember(const std::string& path);

  PluginRegistry registry_;
  std::string path_;
  std::vector<std::string> variant_names_;
  std::vector<std::string> recent_;
  Scenario edited_, running_;
  std::unique_ptr<Simulation> sim_;
  PlotHistory history_;
  std::string error_, message_;
  int generation_ = 0;
};

/// Runs one line of a command file on the session. The lines:
///   open PATH [VARIANT] | variant NAME | set KEY VALUE | plugin STAGE NAME |
///   move goal|OBSTACLE X Y Z | replan | reset | step N | run |
///   save FILE.yaml | result FILE.json
/// (screenshot, frames, speed, play and pause need the window: gui.cpp).
/// Returns false with session.error() on a bad line.
bool run_session_command(GuiSession& session, const std::vector<std::string>& words,
                         std::string& error);

/// Splits a command line into words; `#` starts a comment.
std::vector<std::string> split_command(const std::string& line);

}  // namespace vsnet
