#include "vsnet/runner/simulation.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "vsnet/geometry/rotation.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/json_writer.h"
#include "vsnet/runner/map_setup.h"
#include "vsnet/runner/setup.h"
#include "vsnet/runner/trace_writer.h"
#include "vsnet/runner/world_setup.h"
#include "vsnet/sim/proximity.h"
#include "vsnet/sim/sim_world.h"

namespace vsnet {
namespace {

using Clock = std::chrono::steady_clock;

double micros(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

// Angle of the rotation taking the tool's orientation to the goal's.
double orientation_error(const Eigen::Isometry3d& tool, const Eigen::Isometry3d& goal) {
  return rotation_vector_error(Eigen::Quaterniond(goal.linear()), Eigen::Quaterniond(tool.linear())).norm();
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

// Within tolerance for this long counts as reached.
constexpr double kHoldTime = 0.1;  // [s]

}  // namespace

struct Simulation::Impl {
  Impl(const Scenario& s, const PluginRegistry& registry, const RunOptions& o, const StageOverrides& overrides)
      : scenario(s),
        options(o),
        model(load_robot(s)),
        stages(setup_stages(s, registry)),
        obstacles(build_obstacles(s)),
        dt(s.sim.dt),
        base(to_isometry(s.robot.base)),
        tool_frame{model.link_index(s.robot.tool.parent), to_isometry({s.robot.tool.xyz, s.robot.tool.rpy})},
        sim(model, base, obstacles, sim_options(s)),
        contact_monitor(sim),
        clearance_monitor(model, base, obstacles),
        limit_monitor(model.limits(), s.sim.dt),
        proximity(model, base, obstacles, s.world.ground) {
    result.scenario = s.name;
    result.variant = s.variant;
    for (int i = 0; i < 4; ++i) result.plugins[i] = {stages[i].info->name, stages[i].info->version};
    try {
      planner = registry.create<Planner>(stages[0].info->name, stages[0].params);
      trajectory = registry.create<Trajectory>(stages[1].info->name, stages[1].params);
      // an overridden stage's plugin is still checked (setup_stages) but not built
      if (overrides.guidance == nullptr)
        guidance = registry.create<Guidance>(stages[2].info->name, stages[2].params);
      if (overrides.controller == nullptr)
        controller = registry.create<Controller>(stages[3].info->name, stages[3].params);
    } catch (const PluginError& e) {
      // the parameters passed the schema, so a refusing constructor is the
      // plugin's fault: an internal error (exit 3), not bad input
      throw std::runtime_error(std::string("plugin fault: ") + e.what());
    }
    guidance_stage = overrides.guidance != nullptr ? overrides.guidance : guidance.get();
    controller_stage = overrides.controller != nullptr ? overrides.controller : controller.get();
    // a caller's controller (Python) gets the pairs too: it may use them
    const double cutoff = controller_stage->proximity_cutoff();
    wants_proximity = cutoff > 0.0;
    if (wants_proximity) proximity.set_cutoff(cutoff);
    if (overrides.guidance != nullptr) result.plugins[2] = overrides.guidance_stamp;
    if (overrides.controller != nullptr) result.plugins[3] = overrides.controller_stamp;
    // the planner's and the guidance's view of the world (thesis 4.1)
    const auto edt_start = Clock::now();
    field_storage = build_distance_field(s, obstacles);
    result.timing.edt_ms = 1e-3 * micros(edt_start, Clock::now());
    field = &field_storage;

    const int n = model.dof();
    Eigen::VectorXd q0(n);
    for (int i = 0; i < n; ++i) q0[i] = s.robot.initial_q[i];
    sim.reset(q0);
    state.q = q0;
    state.dq = Eigen::VectorXd::Zero(n);
    state.dq_cmd_prev = Eigen::VectorXd::Zero(n);
    state.dq_cmd_prevprev = Eigen::VectorXd::Zero(n);
    command = Eigen::VectorXd::Zero(n);
    update_kinematics();
    clearance_now = clearance_monitor.update(root_poses).distance;
    hold_ticks = static_cast<int>(std::lround(kHoldTime / dt));
    long long expected_ticks = 0;
    for (const auto& task : s.tasks) expected_ticks += static_cast<long long>(task.timeout / dt) + 1;
    controller_samples.reserve(static_cast<std::size_t>(expected_ticks));
    step_samples.reserve(static_cast<std::size_t>(expected_ticks));

    if (!options.out_dir.empty()) {
      out_dir = options.out_dir;
      std::filesystem::create_directories(out_dir);
      write_text(out_dir / "effective_scenario.yaml", to_yaml(with_plugin_defaults(s, stages)));
      if (options.write_trace) trace.open((out_dir / "trace.csv").string(), n);
    }
    loop_start = Clock::now();
  }

  static SimOptions sim_options(const Scenario& s) {
    SimOptions o;
    o.dt = s.sim.dt;
    o.gravity = to_vector(s.sim.gravity);
    o.ground = s.world.ground;
    return o;
  }

  void update_kinematics() {
    model.forward_kinematics(state.q, root_poses);
    model.jacobian(root_poses, tool_frame.link, tool_frame.offset.translation(), J);
    state.tool = base * model.frame_pose(root_poses, tool_frame);
    // the Jacobian is in the robot's root frame; rotate it into the world
    J.topRows<3>() = base.linear() * J.topRows<3>();
    J.bottomRows<3>() = base.linear() * J.bottomRows<3>();
    const Eigen::Matrix<double, 6, 1> twist = J * state.dq;
    state.tool_linear_velocity = twist.head<3>();
    state.tool_angular_velocity = twist.tail<3>();
    world_poses.resize(root_poses.size());
    for (std::size_t i = 0; i < root_poses.size(); ++i) world_poses[i] = base * root_poses[i];
  }

  void end(RunStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    finished = true;
    finalize();
  }

  // Fills what is derived from the whole run and writes result.json once.
  void finalize() {
    result.timing.sim_s = t;
    result.timing.wall_s = std::chrono::duration<double>(Clock::now() - loop_start).count() - 1e-6 * plan_wall_us;
    result.timing.real_time_factor = result.timing.wall_s > 0 ? t / result.timing.wall_s : 0.0;
    std::vector<double> c = controller_samples, st = step_samples;
    result.timing.controller_us = percentiles(c);
    result.timing.step_us = percentiles(st);
    result.cross_track_rms_m = ticks > 0 ? std::sqrt(cross_track_sq_sum / static_cast<double>(ticks)) : 0.0;
    for (int k = 0; k < 4; ++k) result.limit_violations[k] = limit_monitor.counts()[k];
    if (!finished) return;
    if (result.status == RunStatus::Reached && limit_monitor.total() > 0) result.status = RunStatus::LimitViolation;
    trace.close();
    if (!out_dir.empty() && !written) {
      write_text(out_dir / "result.json", to_json(result));
      written = true;
    }
  }

  bool plan_task() {
    const TaskConfig& task = scenario.tasks[task_index];
    PlannerInput input;
    input.field = field;
    input.start_tool = state.tool;
    input.task.goal = to_isometry(task.goal);
    for (const auto& v : task.via) input.task.via.push_back(to_vector(v));
    input.task.approach_direction = to_vector(task.approach.direction);
    input.task.approach_distance = task.approach.distance;
    input.task.position_tolerance = task.tolerance.position;
    input.task.orientation_tolerance = task.tolerance.orientation;
    input.bounds = Eigen::AlignedBox3d(to_vector(scenario.map.bounds.min), to_vector(scenario.map.bounds.max));
    goal = input.task.goal;
    path = Path();
    const std::string planner_name = stages[0].info->name, trajectory_name = stages[1].info->name;
    const auto plan_start = Clock::now();
    try {
      const PlanStatus status = planner->plan(input, path);
      if (status != PlanStatus::Ok) {
        end(RunStatus::PlanningFailed, "planner " + planner_name + ": " + to_string(status) +
                                           (path.reason.empty() ? "" : ": " + path.reason));
        return false;
      }
      if (path.waypoints.size() < 2) {
        end(RunStatus::PlanningFailed, "planner " + planner_name + ": fewer than 2 waypoints");
        return false;
      }
      for (const auto& w : path.waypoints)
        if (!w.allFinite()) throw std::runtime_error("returned a non-finite waypoint");
    } catch (const std::exception& e) {
      end(RunStatus::PlanningFailed, "fault: planner " + planner_name + ": " + e.what());
      return false;
    }
    const auto traj_start = Clock::now();
    try {
      const PlanStatus status = trajectory->build(path);
      if (status != PlanStatus::Ok) {
        end(RunStatus::PlanningFailed, "trajectory " + trajectory_name + ": " + to_string(status));
        return false;
      }
      curve = &trajectory->curve();
    } catch (const std::exception& e) {
      end(RunStatus::PlanningFailed, "fault: trajectory " + trajectory_name + ": " + e.what());
      return false;
    }
    const auto traj_end = Clock::now();
    result.timing.plan_ms += 1e-3 * micros(plan_start, traj_start);
    result.timing.trajectory_ms += 1e-3 * micros(traj_start, traj_end);
    plan_wall_us += micros(plan_start, traj_end);
    result.path_waypoints += static_cast<int>(path.waypoints.size());
    for (std::size_t i = 1; i < path.waypoints.size(); ++i)
      result.path_length_m += (path.waypoints[i] - path.waypoints[i - 1]).norm();
    if (!out_dir.empty()) write_path_files();
    guidance_stage->reset();
    controller_stage->reset();
    task_end = t + task.timeout;
    held = 0;
    planned = true;
    return true;
  }

  // path.csv (the planner's waypoints) and curve.csv (the trajectory sampled
  // every 5 mm of arc length), appended per task, for plots and inspection.
  void write_path_files() {
    const bool first = task_index == 0;
    const auto mode = first ? std::ios::trunc : std::ios::app;
    std::ofstream waypoints(out_dir / "path.csv", mode), samples(out_dir / "curve.csv", mode);
    if (first) {
      waypoints << "task,index,x,y,z\n";
      samples << "task,s,x,y,z\n";
    }
    for (std::size_t i = 0; i < path.waypoints.size(); ++i) {
      const auto& w = path.waypoints[i];
      waypoints << task_index << ',' << i << ',' << format_double(w.x()) << ',' << format_double(w.y()) << ','
                << format_double(w.z()) << '\n';
    }
    const double length = curve->length();
    const int n = std::max(2, static_cast<int>(std::ceil(length / 0.005)) + 1);
    for (int i = 0; i < n; ++i) {
      const double arc = length * i / (n - 1);
      const Eigen::Vector3d p = curve->position(arc);
      samples << task_index << ',' << format_double(arc) << ',' << format_double(p.x()) << ','
              << format_double(p.y()) << ',' << format_double(p.z()) << '\n';
    }
  }

  // One control tick; the run may end in it.
  void tick() {
    const TaskConfig& task = scenario.tasks[task_index];
    if (t >= task_end - 0.5 * dt) {
      end(RunStatus::Timeout, "task " + std::to_string(task_index + 1) + " not reached within " +
                                  format_double(task.timeout) + " s");
      return;
    }
    const auto tick_start = Clock::now();
    state.t = t;
    std::string fault;
    const std::string &guidance_name = result.plugins[2].name, &controller_name = result.plugins[3].name;
    try {
      reference = guidance_stage->update(*curve, state, Eigen::Quaterniond(goal.linear()), field);
      if (!reference.v_ref.allFinite() || !reference.w_ref.allFinite())
        fault = "guidance " + guidance_name + " returned a non-finite reference";
    } catch (const std::exception& e) {
      fault = "guidance " + guidance_name + ": " + e.what();
    }
    const auto controller_start = Clock::now();
    ControlStatus control_status = ControlStatus::Ok;
    if (fault.empty()) {
      ControllerInput in;
      in.state = &state;
      in.reference = &reference;
      in.J = &J;
      in.limits = &model.limits();
      in.dt = dt;
      if (wants_proximity && proximity.active()) {
        proximity.update(root_poses, proximity_pairs);
        in.proximity = &proximity_pairs;
      }
      try {
        control_status = controller_stage->update(in, command);
        if (command.size() != model.dof() || !command.allFinite())
          fault = "controller " + controller_name + " returned a non-finite or wrong-sized command";
      } catch (const std::exception& e) {
        fault = "controller " + controller_name + ": " + e.what();
      }
    }
    const auto controller_end = Clock::now();
    if (!fault.empty()) {
      end(RunStatus::ControllerFailed, "fault: " + fault);
      return;
    }
    if (control_status == ControlStatus::Failed) {
      end(RunStatus::ControllerFailed, "controller " + controller_name + " reported failure");
      return;
    }
    const double controller_us = micros(controller_start, controller_end);

    // one trace row is one instant: the state the stages saw at t, their
    // reference and command (the step's outcome is the next row)
    {
      row.t = t;
      row.q = state.q;
      row.dq = state.dq;
      row.cmd_dq = command;
      row.tool = state.tool;
      row.s_star = reference.s_star;
      row.cross_track_m = reference.cross_track.norm();
      row.v_ref = reference.v_ref;
      row.w_ref = reference.w_ref;
      row.min_clearance_m = clearance_now;
      row.controller_us = controller_us;
      if (trace.is_open()) trace.write(row);
    }

    // the Panda's reflex judges the command before it is executed
    const int new_violations = limit_monitor.update(t, state.q, command);
    sim.step(command);
    ++ticks;
    t = static_cast<double>(ticks) * dt;  // not a running sum: no drift over long runs
    state.dq_cmd_prevprev = state.dq_cmd_prev;
    state.dq_cmd_prev = command;
    state.q = sim.q();
    state.dq = sim.dq();
    update_kinematics();

    const Clearance& cl = clearance_monitor.update(root_poses);
    tick_contacts = contact_monitor.update(t);
    add_clearance_contacts(t, clearance_monitor, tick_contacts);
    for (const auto& c : tick_contacts) {
      bool known = false;
      for (auto& rec : result.contacts) {
        if (rec.link == c.link && rec.obstacle == c.obstacle) {
          rec.depth_m = std::max(rec.depth_m, c.depth);
          known = true;
        }
      }
      if (!known && result.contacts.size() < 1000) result.contacts.push_back({t, c.link, c.obstacle, c.depth});
    }
    if (cl.distance < result.min_clearance_m) {
      result.min_clearance_m = cl.distance;
      result.min_clearance_link = cl.link;
      result.min_clearance_obstacle = cl.obstacle;
    }
    for (int i = 0; i < model.dof(); ++i) {
      const auto& lim = model.limits()[i];
      result.joint_limit_margin_min_rad =
          std::min({result.joint_limit_margin_min_rad, state.q[i] - lim.lower, lim.upper - state.q[i]});
    }
    const double cross_track = reference.cross_track.norm();
    result.cross_track_max_m = std::max(result.cross_track_max_m, cross_track);
    cross_track_sq_sum += cross_track * cross_track;
    const double pos_err = (state.tool.translation() - goal.translation()).norm();
    const double rot_err = orientation_error(state.tool, goal);
    result.final_position_error_m = pos_err;
    result.final_orientation_error_rad = rot_err;

    clearance_now = cl.distance;
    controller_samples.push_back(controller_us);
    step_samples.push_back(micros(tick_start, Clock::now()));

    if (!tick_contacts.empty() && scenario.sim.stop_on_contact) {
      end(RunStatus::Collision, "contact " + tick_contacts.front().link + " / " + tick_contacts.front().obstacle);
      return;
    }
    if (new_violations > 0 && scenario.sim.abort_on_limit_violation) {
      end(RunStatus::LimitViolation, limit_monitor.first_violation_text());
      return;
    }
    // reached: within tolerance, held for kHoldTime
    if (pos_err <= task.tolerance.position && rot_err <= task.tolerance.orientation) {
      if (held == 0) reached_at = t;
      if (++held >= hold_ticks) {
        planned = false;
        if (++task_index == scenario.tasks.size()) {
          result.time_to_goal_s = reached_at;
          end(result.contacts.empty() ? RunStatus::Reached : RunStatus::Collision,
              result.contacts.empty() ? "" : "reached, with contacts");
        }
      }
    } else {
      held = 0;
    }
  }

  // ---- set-up, in construction order
  const Scenario scenario;
  const RunOptions options;
  const RobotModel model;
  const std::array<StageSetup, 4> stages;
  const std::vector<Obstacle> obstacles;
  const double dt;
  const Eigen::Isometry3d base;
  const Frame tool_frame;
  SimWorld sim;
  ContactMonitor contact_monitor;
  ClearanceMonitor clearance_monitor;
  LimitMonitor limit_monitor;
  ProximityQuery proximity;
  std::vector<ProximityPair> proximity_pairs;
  std::vector<Contact> tick_contacts;  // Bullet's and the exact clearance's, this tick
  bool wants_proximity = false;
  DistanceField field_storage;
  const DistanceField* field = nullptr;
  PluginInstance<Planner> planner;
  PluginInstance<Trajectory> trajectory;
  PluginInstance<Guidance> guidance;
  PluginInstance<Controller> controller;
  // the stages the loop calls: the plugins above, or the caller's overrides
  Guidance* guidance_stage = nullptr;
  Controller* controller_stage = nullptr;

  // ---- outputs
  std::filesystem::path out_dir;
  TraceWriter trace;
  TraceRow row;
  RunResult result;
  bool finished = false, written = false;

  // ---- state of the run
  RobotState state;
  Reference reference;
  Eigen::VectorXd command;
  Poses root_poses, world_poses;
  Jacobian J;
  Path path;
  const Curve* curve = nullptr;
  Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();
  std::size_t task_index = 0;
  bool planned = false;
  double t = 0.0, task_end = 0.0, reached_at = std::nan("");
  long long ticks = 0;
  int held = 0, hold_ticks = 100;
  double cross_track_sq_sum = 0.0, plan_wall_us = 0.0;
  double clearance_now = 0.0;  // [m] of the current configuration
  std::vector<double> controller_samples, step_samples;
  Clock::time_point loop_start;
};

Simulation::Simulation(const Scenario& scenario, const PluginRegistry& registry, const RunOptions& options,
                       const StageOverrides& overrides)
    : impl_(std::make_unique<Impl>(scenario, registry, options, overrides)) {}

Simulation::~Simulation() = default;

bool Simulation::plan() {
  if (impl_->finished) return false;
  return impl_->plan_task();
}

void Simulation::step(long long n) {
  Impl& s = *impl_;
  for (long long i = 0; i < n && !s.finished; ++i) {
    if (!s.planned && !s.plan_task()) return;
    s.tick();
  }
}

void Simulation::run_to_end() {
  while (!impl_->finished) step(1000);
}

bool Simulation::done() const { return impl_->finished; }

const RunResult& Simulation::result() const {
  impl_->finalize();
  return impl_->result;
}

const Scenario& Simulation::scenario() const { return impl_->scenario; }
const RobotModel& Simulation::model() const { return impl_->model; }
const std::vector<Obstacle>& Simulation::obstacles() const { return impl_->obstacles; }
const DistanceField* Simulation::field() const { return impl_->field; }
double Simulation::time() const { return impl_->t; }
std::size_t Simulation::task_index() const { return impl_->task_index; }
const RobotState& Simulation::state() const { return impl_->state; }
const Reference& Simulation::reference() const { return impl_->reference; }
const Eigen::VectorXd& Simulation::command() const { return impl_->command; }
const Path& Simulation::path() const { return impl_->path; }
const Curve* Simulation::curve() const { return impl_->curve; }
const Poses& Simulation::link_poses() const { return impl_->world_poses; }
long long Simulation::ticks() const { return impl_->ticks; }
const TraceRow& Simulation::last_row() const { return impl_->row; }
const Clearance& Simulation::clearance() const { return impl_->clearance_monitor.minimum(); }
const std::vector<Contact>& Simulation::contacts() const { return impl_->tick_contacts; }

}  // namespace vsnet
