#include "py_simulation.h"

#include <algorithm>
#include <cstddef>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>

#include "vsnet/model/robot_model.h"
#include "vsnet/runner/replan.h"
#include "vsnet/runner/setup.h"
#include "vsnet/runner/trace_writer.h"

namespace vsnet::python {

// Refuses re-entry: a second thread stepping the same simulation, or a
// Python stage calling back into the simulation that is calling it. Never
// blocks, so it cannot deadlock against the GIL.
class BusyGuard {
 public:
  explicit BusyGuard(const ScriptSimulation& sim) : busy_(sim.busy_) {
    if (busy_.exchange(true))
      throw std::runtime_error(
          "the simulation is busy in step(): another thread is stepping it, or a stage is calling back into it");
  }
  ~BusyGuard() { busy_ = false; }
  BusyGuard(const BusyGuard&) = delete;
  BusyGuard& operator=(const BusyGuard&) = delete;

 private:
  std::atomic<bool>& busy_;
};

namespace {

// Ticks between checks for Ctrl-C (which needs the GIL).
constexpr long long kSignalCheckTicks = 200;

}  // namespace

ScriptSimulation::ScriptSimulation(const Scenario& scenario, std::shared_ptr<const PluginRegistry> registry,
                                   py::object controller, py::object guidance, SimOptions options)
    : scenario_(scenario),
      registry_(std::move(registry)),
      controller_(std::move(controller)),
      guidance_(std::move(guidance)),
      options_(std::move(options)) {
  engine_ = build(scenario_, options_.out_dir);
  for (const ObstacleConfig& o : scenario_.world.obstacles)
    if (o.moves()) trace_obstacles_.push_back(o.name);  // trace.csv's order (DynamicRun::moving_names)
  columns_ = static_cast<int>(trace_columns().size());
  place_trace_obstacles();
}

ScriptSimulation::~ScriptSimulation() = default;

std::shared_ptr<Engine> ScriptSimulation::build(const Scenario& scenario, const std::string& out_dir) {
  auto engine = std::make_shared<Engine>();
  StageOverrides overrides;
  if (!controller_.is_none()) {
    engine->controller = std::make_unique<PyController>(controller_);
    overrides.controller = engine->controller.get();
    overrides.controller_stamp = stamp_of(controller_);
  }
  if (!guidance_.is_none()) {
    engine->guidance = std::make_unique<PyGuidance>(guidance_);
    overrides.guidance = engine->guidance.get();
    overrides.guidance_stamp = stamp_of(guidance_);
  }
  RunOptions run_options;
  run_options.out_dir = out_dir;
  run_options.write_trace = options_.write_trace;
  {
    // set-up (URDF, Bullet, the EDT) runs no Python: let other threads run
    py::gil_scoped_release release;
    engine->sim = std::make_unique<Simulation>(scenario, *registry_, run_options, overrides);
  }
  if (engine->guidance) engine->guidance->attach(std::shared_ptr<const Simulation>(engine, engine->sim.get()));
  return engine;
}

void ScriptSimulation::check_idle() const {
  if (busy_) BusyGuard guard(*this);  // throws the busy message
}

bool ScriptSimulation::plan() {
  BusyGuard guard(*this);
  py::gil_scoped_release release;
  return engine_->sim->plan();
}

bool ScriptSimulation::step(long long n) {
  if (n < 0) throw py::value_error("step(n): n must be >= 0, got " + std::to_string(n));
  BusyGuard guard(*this);
  Simulation& sim = *engine_->sim;
  long long left = n;
  while (left > 0 && !sim.done()) {
    const long long chunk = std::min(left, kSignalCheckTicks);
    {
      py::gil_scoped_release release;
      for (long long i = 0; i < chunk && !sim.done(); ++i) {
        const long long before = sim.ticks();
        sim.step(1);
        // a tick that ran wrote a trace row (a fault or a timeout ends the run without one)
        if (options_.record && sim.ticks() > before) record_row();
      }
    }
    left -= chunk;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C
  }
  return sim.done();
}

void ScriptSimulation::run_to_end() {
  while (!step(1'000'000)) {
  }
}

bool ScriptSimulation::replan() {
  BusyGuard guard(*this);
  const Simulation& old = *engine_->sim;
  // the engine's one replan: from the current q clamped into the limits, at
  // rest, the tasks not yet reached (ReplanError is a ValueError in Python)
  const ReplanStart next = replan_start(old, task_base_, scenario_);
  const std::string out_dir =
      options_.out_dir.empty() ? "" : options_.out_dir + "/replan_" + std::to_string(segments_.size() + 1);
  // a refused replan leaves no replan_N folder behind (the next one reuses N)
  const bool fresh_dir = !out_dir.empty() && !std::filesystem::exists(out_dir);
  std::shared_ptr<Engine> engine;
  try {
    engine = build(next.scenario, out_dir);
    check_replan_start(*engine->sim);
  } catch (...) {
    engine.reset();  // closes its trace.csv first
    std::error_code ignored;
    if (fresh_dir) std::filesystem::remove_all(out_dir, ignored);
    throw;
  }
  segments_.push_back({to_json(old.result()), old.done(), time_offset_ + old.time()});
  time_offset_ += old.time();
  task_base_ = next.first_task;
  engine_ = std::move(engine);
  place_trace_obstacles();
  world_changed_ = false;
  py::gil_scoped_release release;
  return engine_->sim->plan();
}

bool ScriptSimulation::done() const { return engine_->sim->done(); }

std::string ScriptSimulation::status() const {
  check_idle();
  return done() ? to_string(engine_->sim->result().status) : "running";
}

std::string ScriptSimulation::result_json() const {
  check_idle();
  return to_json(engine_->sim->result());
}

double ScriptSimulation::time() const { return time_offset_ + engine_->sim->time(); }

SimState ScriptSimulation::state() const {
  check_idle();
  const Simulation& sim = *engine_->sim;
  SimState s;
  s.t = time();
  s.task_index = static_cast<int>(task_base_ + sim.task_index());
  const RobotState& robot = sim.state();
  s.q = robot.q;
  s.dq = robot.dq;
  s.command = sim.command();
  s.tool = robot.tool.matrix();
  s.tool_linear_velocity = robot.tool_linear_velocity;
  s.tool_angular_velocity = robot.tool_angular_velocity;
  s.reference = sim.reference();
  s.clearance = sim.clearance();
  s.contacts = sim.contacts();
  return s;
}

Reference ScriptSimulation::reference() const {
  check_idle();
  return engine_->sim->reference();
}

Eigen::MatrixXd ScriptSimulation::waypoints() const {
  check_idle();
  const auto& w = engine_->sim->path().waypoints;
  Eigen::MatrixXd out(static_cast<Eigen::Index>(w.size()), 3);
  for (std::size_t i = 0; i < w.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = w[i].transpose();
  return out;
}

std::shared_ptr<const Simulation> ScriptSimulation::engine() const {
  return std::shared_ptr<const Simulation>(engine_, engine_->sim.get());
}

CurveView ScriptSimulation::curve() const { return CurveView{engine(), {}}; }
FieldView ScriptSimulation::field() const { return FieldView{engine(), {}}; }
bool ScriptSimulation::has_field() const { return engine_->sim->field() != nullptr; }

std::vector<std::string> ScriptSimulation::trace_columns() const {
  std::vector<std::string> columns = TraceWriter::header(engine_->sim->model().dof());
  for (std::string& c : TraceWriter::obstacle_columns(trace_obstacles_)) columns.push_back(std::move(c));
  return columns;
}

void ScriptSimulation::place_trace_obstacles() {
  const std::vector<ObstacleConfig>& now = engine_->sim->scenario().world.obstacles;
  trace_sources_.assign(trace_obstacles_.size(), -2);
  trace_fixed_.assign(trace_obstacles_.size(), Eigen::Isometry3d::Identity());
  for (std::size_t k = 0; k < trace_obstacles_.size(); ++k) {
    int moving = 0;  // the row holds the moving obstacles in scenario order
    for (const ObstacleConfig& o : now) {
      if (o.name == trace_obstacles_[k]) {
        trace_sources_[k] = o.moves() ? moving : -1;
        trace_fixed_[k] = to_isometry(o.pose);
        break;
      }
      moving += o.moves() ? 1 : 0;
    }
  }
}

void ScriptSimulation::record_row() {
  // the engine's own trace row in TraceWriter's layout, so the in-memory trace equals trace.csv
  const TraceRow& row = engine_->sim->last_row();
  const std::size_t at = trace_.size();
  trace_.resize(at + static_cast<std::size_t>(columns_));
  double* out = put_trace_numbers(row, trace_.data() + at);
  trace_[at] += time_offset_;  // time_offset_ + row.t
  for (std::size_t k = 0; k < trace_sources_.size(); ++k) {
    const int source = trace_sources_[k];
    if (source == -2) {
      out = std::fill_n(out, 7, std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    out = put_trace_pose(source >= 0 ? row.obstacles[static_cast<std::size_t>(source)] : trace_fixed_[k], out);
  }
}

py::array_t<double> ScriptSimulation::trace() const {
  check_idle();
  const auto rows = static_cast<py::ssize_t>(trace_.size() / static_cast<std::size_t>(columns_));
  py::array_t<double> out({rows, static_cast<py::ssize_t>(columns_)});
  std::copy(trace_.begin(), trace_.end(), out.mutable_data());
  return out;
}

void ScriptSimulation::set_obstacles(std::vector<ObstacleConfig> obstacles) {
  check_idle();
  std::set<std::string> names;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const ObstacleConfig& o = obstacles[i];
    const std::string key = "world.obstacles[" + std::to_string(i) + "]";
    auto fail = [&](const std::string& what) { throw std::invalid_argument(key + ": " + what); };
    if (o.name.empty()) fail("name: expected a name, got \"\"");
    if (!names.insert(o.name).second) fail("name: expected a unique obstacle name, got \"" + o.name + "\" again");
    auto positive = [](double v) { return std::isfinite(v) && v > 0; };
    switch (o.kind) {
      case ObstacleConfig::Kind::Box:
        if (!std::all_of(o.size.begin(), o.size.end(), positive))
          fail("box: expected 3 positive sizes [m] (full extents)");
        break;
      case ObstacleConfig::Kind::Sphere:
        if (!positive(o.radius)) fail("sphere: expected a positive radius [m]");
        break;
      case ObstacleConfig::Kind::Cylinder:
        if (!positive(o.radius) || !positive(o.length)) fail("cylinder: expected a positive radius and length [m]");
        break;
      case ObstacleConfig::Kind::Capsule:
        if (!positive(o.radius) || !(std::isfinite(o.length) && o.length >= 0))
          fail("capsule: expected a positive radius and a length >= 0 [m]");
        break;
      case ObstacleConfig::Kind::Octomap:
        if (o.octomap.empty()) fail("octomap: expected a file");
        if (o.moves()) fail("motion: expected no motion on an octomap obstacle (only primitives move)");
        break;
    }
    // the scenario file's rules for keyframes: t > 0, strictly increasing, finite poses
    for (std::size_t k = 0; k < o.motion.keyframes.size(); ++k) {
      const Keyframe& key = o.motion.keyframes[k];
      const std::string at = "motion.keyframes[" + std::to_string(k) + "]";
      if (!(std::isfinite(key.t) && key.t > 0)) fail(at + ".t: expected a positive time [s]");
      if (k > 0 && !(key.t > o.motion.keyframes[k - 1].t)) fail(at + ".t: expected strictly increasing times");
      for (double v : key.xyz)
        if (!std::isfinite(v)) fail(at + ".xyz: expected 3 finite numbers [m]");
      for (double v : key.rpy)
        if (!std::isfinite(v)) fail(at + ".rpy: expected 3 finite numbers [rad]");
    }
    for (double v : o.pose.xyz)
      if (!std::isfinite(v)) fail("pose.xyz: expected 3 finite numbers [m]");
    for (double v : o.pose.rpy)
      if (!std::isfinite(v)) fail("pose.rpy: expected 3 finite numbers [rad]");
  }
  scenario_.world.obstacles = std::move(obstacles);
  world_changed_ = true;
}

}  // namespace vsnet::python
