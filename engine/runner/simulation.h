#pragma once
// One run of a scenario as a steppable object: the runner (`vsnet run`), the
// GUI and scripts all drive this same class, so they give the same results.
//
//   Simulation sim(scenario, registry, {.out_dir = "out"});
//   while (!sim.done()) sim.step(100);
//   const RunResult& r = sim.result();

#include <memory>
#include <vector>

#include "vsnet/plugin/plugin_api.h"
#include "vsnet/runner/result.h"
#include "vsnet/runner/runner.h"
#include "vsnet/runner/trace_writer.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/sim/monitors.h"
#include "vsnet/world/obstacle.h"

namespace vsnet {

class PluginRegistry;
class DistanceField;

/// Stage objects owned by the caller (the Python module's trampolines) that
/// replace the scenario's plugins for those stages. They must outlive the
/// Simulation. The engine treats them like plugins: it still applies the
/// limit monitor and the reflex to every command, and a throwing or
/// non-finite stage ends the run as a fault (RunResult::fault).
struct StageOverrides {
  Guidance* guidance = nullptr;      // null: the scenario's guidance plugin
  Controller* controller = nullptr;  // null: the scenario's controller plugin
  // what result.json's plugins.guidance / plugins.controller then say,
  // e.g. {"python:MyController", "0"}
  PluginStamp guidance_stamp, controller_stamp;
};

class Simulation {
 public:
  /// Sets up the robot, the plugins, the world and the monitors; writes
  /// effective_scenario.yaml when options.out_dir is set. Input faults throw
  /// ScenarioError here, before anything is written.
  Simulation(const Scenario& scenario, const PluginRegistry& registry, const RunOptions& options = {},
             const StageOverrides& overrides = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Plans the current task now (the first step() does it otherwise). False
  /// when planning failed; the run is then done.
  bool plan();
  /// Advances up to n control ticks; returns early when the run ends.
  void step(long long n = 1);
  /// Steps to the end.
  void run_to_end();
  /// True once the run has ended (reached, timeout, collision, ...): the
  /// result is final and, with an out_dir, result.json is written.
  bool done() const;
  /// The result so far (final once done()).
  /// Cheap: the timing percentiles are recomputed only after new ticks, so a
  /// GUI may call it every frame without a cache of its own.
  const RunResult& result() const;

  // ---- views of the current state, for GUIs, scripts and tests
  const Scenario& scenario() const;
  const RobotModel& model() const;
  const std::vector<Obstacle>& obstacles() const;
  /// Null unless a stage of the pipeline declared needs_distance_field (or a
  /// caller's guidance is in use): the field is built only then.
  const DistanceField* field() const;
  /// The whole-arm collision queries the planner gets, and the world view
  /// every stage gets (WorldView, plugin_api.h).
  const WorldQuery& world_query() const;
  const WorldView& world() const;
  double time() const;                 // [s]
  std::size_t task_index() const;
  const RobotState& state() const;
  const Reference& reference() const;  // of the last tick
  const Eigen::VectorXd& command() const;  // [rad/s] of the last tick
  const Path& path() const;            // of the current task; empty before planning
  const Curve* curve() const;          // null before planning
  /// The trajectory's joint-space reference, when it gives one (null today).
  const JointReference* joint_reference() const;
  /// Every link's pose in the world frame (kinematics of the measured q).
  const Poses& link_poses() const;
  const Clearance& clearance() const;            // of the last tick
  /// Control ticks so far, and the trace row of the last one (what trace.csv
  /// holds for it, written or not): the state the stages saw at its start,
  /// their reference and command. Scripts and the GUI record from here.
  long long ticks() const;
  const TraceRow& last_row() const;
  const std::vector<Contact>& contacts() const;  // of the last tick

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsnet
