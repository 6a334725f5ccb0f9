#pragma once
// The Python module's Simulation: the engine's Simulation (the same class
// `vsnet run` drives) plus what a script needs around it: Python stages, a
// trace kept in memory, world edits and replanning.

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "py_stages.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/simulation.h"
#include "vsnet/scenario/scenario.h"

namespace vsnet::python {

/// A snapshot of the run after the last tick (Python: `vsnet.State`).
struct SimState {
  double t = 0.0;  // [s] since the start of the run (across replans)
  int task_index = 0;
  Eigen::VectorXd q, dq, command;  // [rad], [rad/s], [rad/s] (the last command)
  Eigen::Matrix4d tool = Eigen::Matrix4d::Identity();  // world
  Eigen::Vector3d tool_linear_velocity = Eigen::Vector3d::Zero();   // [m/s]
  Eigen::Vector3d tool_angular_velocity = Eigen::Vector3d::Zero();  // [rad/s]
  Reference reference;  // of the last tick
  Clearance clearance;  // of the last tick
  std::vector<Contact> contacts;  // of the last tick
};

/// The engine Simulation and the stage objects it calls, which must outlive it.
struct Engine {
  std::unique_ptr<PyGuidance> guidance;
  std::unique_ptr<PyController> controller;
  std::unique_ptr<Simulation> sim;  // last member: destroyed first
};

struct SimOptions {
  std::string out_dir;       // "" = write nothing
  bool write_trace = true;   // trace.csv in out_dir
  bool record = true;        // keep the trace in memory for trace()
};

class ScriptSimulation {
 public:
  /// `controller`, `guidance`: Python stages or None (the scenario's plugins).
  ScriptSimulation(const Scenario& scenario, std::shared_ptr<const PluginRegistry> registry,
                   py::object controller, py::object guidance, SimOptions options);
  ~ScriptSimulation();

  bool plan();
  bool step(long long n);  // true once done
  void run_to_end();
  /// Rebuilds the engine on the edited world from the current configuration,
  /// at rest, with the remaining tasks, and plans (the engine's replan_start,
  /// runner/replan.h). False when planning failed; ReplanError (ValueError)
  /// when every task is reached or the start pose is in collision.
  bool replan();

  bool done() const;
  std::string status() const;  // "running" until done
  std::string result_json() const;
  /// The engines before each replan(): result.json text, whether that run
  /// had ended, and when (run time [s]) it was replaced.
  struct Segment {
    std::string result_json;
    bool done = false;
    double replanned_at = 0.0;
  };
  const std::vector<Segment>& segments() const { return segments_; }
  double time() const;  // [s] across replans
  SimState state() const;
  Reference reference() const;
  Eigen::MatrixXd waypoints() const;  // N x 3 [m]
  CurveView curve() const;
  FieldView field() const;
  bool has_field() const;
  std::shared_ptr<const Simulation> engine() const;  // keeps the current engine alive
  const Scenario& scenario() const { return scenario_; }  // the world as edited

  /// The in-memory trace: the engine's trace rows, in trace.csv's columns
  /// (the moving obstacles' poses included: those of the scenario the
  /// simulation was made with; after a replan each where the new engine has
  /// it, NaN once it is removed).
  std::vector<std::string> trace_columns() const;
  py::array_t<double> trace() const;

  // world edits, applied at the next replan()
  const std::vector<ObstacleConfig>& obstacles() const { return scenario_.world.obstacles; }
  /// Checks names, sizes and poses (std::invalid_argument naming the entry).
  void set_obstacles(std::vector<ObstacleConfig> obstacles);
  bool world_changed() const { return world_changed_; }

 private:
  std::shared_ptr<Engine> build(const Scenario& scenario, const std::string& out_dir);
  void record_row();
  void place_trace_obstacles();  // trace_sources_ for the current engine
  void check_idle() const;  // raises when another thread (or a stage) is inside step()

  Scenario scenario_;
  std::shared_ptr<const PluginRegistry> registry_;
  py::object controller_, guidance_;
  SimOptions options_;
  std::shared_ptr<Engine> engine_;
  std::vector<Segment> segments_;
  std::size_t task_base_ = 0;  // tasks reached before the current engine
  double time_offset_ = 0.0;  // [s] simulated time of the engines before the current one
  int columns_ = 0;
  std::vector<std::string> trace_obstacles_;  // the first engine's moving obstacles: the pose columns
  // per trace obstacle in the current engine: its index in the trace row's
  // obstacles (it moves), -1 with its fixed pose (it stands), -2 (removed: NaN)
  std::vector<int> trace_sources_;
  std::vector<Eigen::Isometry3d> trace_fixed_;
  std::vector<double> trace_;  // rows of columns_ values
  bool world_changed_ = false;
  mutable std::atomic<bool> busy_{false};
  friend class BusyGuard;
};

}  // namespace vsnet::python
