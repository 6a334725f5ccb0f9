#include "vsnet/runner/runner.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/json_writer.h"
#include "vsnet/runner/trace_writer.h"
#include "vsnet/runner/world_setup.h"
#include "vsnet/sim/monitors.h"
#include "vsnet/sim/sim_world.h"

namespace vsnet {
namespace {

using Clock = std::chrono::steady_clock;

double micros(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

PluginKind to_kind(Stage stage) {
  switch (stage) {
    case Stage::Planner: return PluginKind::Planner;
    case Stage::Trajectory: return PluginKind::Trajectory;
    case Stage::Guidance: return PluginKind::Guidance;
    case Stage::Controller: return PluginKind::Controller;
  }
  return PluginKind::Planner;
}

std::string param_text(const ParamValue& v) {
  switch (v.type) {
    case ParamValue::Type::Number: return format_double(v.number);
    case ParamValue::Type::Bool: return v.boolean ? "true" : "false";
    case ParamValue::Type::NumberList: {
      std::string s = "[";
      for (std::size_t i = 0; i < v.numbers.size(); ++i)
        s += (i ? ", " : "") + format_double(v.numbers[i]);
      return s + "]";
    }
    case ParamValue::Type::String: return v.text;
  }
  return v.text;
}

// The plugin and its validated parameters for one stage; scenario errors
// point at the stage's `plugin` key or at the offending parameter.
struct StageSetup {
  const PluginInfo* info = nullptr;
  Params params;
};

StageSetup setup_stage(const Scenario& scenario, const PluginRegistry& registry, Stage stage) {
  const PluginConfig& config = scenario.pipeline[stage];
  const std::string base = std::string("pipeline.") + to_string(stage);
  StageSetup setup;
  try {
    setup.info = &registry.find(to_kind(stage), config.plugin);
  } catch (const std::exception& e) {
    throw error_at(scenario, scenario.mark(base + ".plugin"), base + ".plugin", e.what());
  }
  std::vector<std::pair<std::string, std::string>> raw;
  for (const auto& entry : config.params) raw.emplace_back(entry.key, param_text(entry.value));
  try {
    setup.params = make_params(*setup.info, raw);
  } catch (const ParamError& e) {
    const ParamEntry* entry = config.find(e.key());
    bool declared = false;
    for (std::size_t i = 0; i < setup.info->param_count; ++i)
      declared = declared || e.key() == setup.info->params[i].name;
    const SourceMark mark = entry ? (declared ? entry->mark : entry->key_mark)
                                  : scenario.mark(base + ".params");
    throw error_at(scenario, mark, base + ".params." + e.key(), e.message());
  }
  return setup;
}

RobotModel load_robot(const Scenario& scenario) {
  RobotModel model;
  try {
    model = RobotModel::load_urdf(scenario.robot.urdf);
    if (!scenario.robot.limits.empty()) model.load_limits_yaml(scenario.robot.limits);
  } catch (const ModelError& e) {
    throw error_at(scenario, scenario.mark("robot.urdf"), "robot.urdf", e.what());
  }
  check_against_robot(scenario, model);
  return model;
}

Eigen::Isometry3d to_isometry(const Pose& p) {
  return make_pose(Eigen::Vector3d(p.xyz[0], p.xyz[1], p.xyz[2]),
                   Eigen::Vector3d(p.rpy[0], p.rpy[1], p.rpy[2]));
}

Eigen::Vector3d to_vector(const Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

// Rotation vector taking the tool's orientation to the goal's, world frame.
double orientation_error(const Eigen::Isometry3d& tool, const Eigen::Isometry3d& goal) {
  return Eigen::AngleAxisd(goal.linear() * tool.linear().transpose()).angle();
}

bool all_finite(const Eigen::VectorXd& v) { return v.allFinite(); }

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

}  // namespace

void validate_setup(const Scenario& scenario, const PluginRegistry& registry) {
  load_robot(scenario);
  for (Stage stage : kStages) setup_stage(scenario, registry, stage);
}

RunResult run_scenario(const Scenario& scenario, const PluginRegistry& registry,
                       const RunOptions& options) {
  // ---- set-up: every input fault is found here, before anything is written
  const RobotModel model = load_robot(scenario);
  std::array<StageSetup, 4> stages;
  for (Stage stage : kStages) stages[static_cast<int>(stage)] = setup_stage(scenario, registry, stage);
  const std::vector<Obstacle> obstacles = build_obstacles(scenario);

  RunResult result;
  result.scenario = scenario.name;
  result.variant = scenario.variant;
  for (int i = 0; i < 4; ++i) result.plugins[i] = {stages[i].info->name, stages[i].info->version};

  const std::filesystem::path out_dir = options.out_dir;
  if (!options.out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    write_text(out_dir / "effective_scenario.yaml", to_yaml(scenario));
  }
  TraceWriter trace;
  if (!options.out_dir.empty() && options.write_trace) trace.open((out_dir / "trace.csv").string(), model.dof());
  auto finish = [&](RunResult& r) -> RunResult& {
    trace.close();
    if (!options.out_dir.empty()) write_text(out_dir / "result.json", to_json(r));
    return r;
  };

  // ---- plugin instances
  auto planner = registry.create<Planner>(stages[0].info->name, stages[0].params);
  auto trajectory = registry.create<Trajectory>(stages[1].info->name, stages[1].params);
  auto guidance = registry.create<Guidance>(stages[2].info->name, stages[2].params);
  auto controller = registry.create<Controller>(stages[3].info->name, stages[3].params);

  // ---- the world
  const double dt = scenario.sim.dt;
  const Eigen::Isometry3d base = to_isometry(scenario.robot.base);
  const Frame tool_frame{model.link_index(scenario.robot.tool.parent),
                         to_isometry({scenario.robot.tool.xyz, scenario.robot.tool.rpy})};
  SimOptions sim_options;
  sim_options.dt = dt;
  sim_options.gravity = to_vector(scenario.sim.gravity);
  sim_options.ground = scenario.world.ground;
  SimWorld sim(model, base, obstacles, sim_options);
  const int n = model.dof();
  Eigen::VectorXd q0(n);
  for (int i = 0; i < n; ++i) q0[i] = scenario.robot.initial_q[i];
  sim.reset(q0);
  ContactMonitor contact_monitor(sim);
  ClearanceMonitor clearance_monitor(model, base, obstacles);
  LimitMonitor limit_monitor(model.limits(), dt);

  RobotState state;
  state.q = q0;
  state.dq = Eigen::VectorXd::Zero(n);
  state.dq_cmd_prev = Eigen::VectorXd::Zero(n);
  state.dq_cmd_prevprev = Eigen::VectorXd::Zero(n);
  Poses poses;
  Jacobian J;
  Eigen::VectorXd dq_cmd = Eigen::VectorXd::Zero(n);
  auto update_kinematics = [&] {
    model.forward_kinematics(state.q, poses);
    model.jacobian(poses, tool_frame.link, tool_frame.offset.translation(), J);
    state.tool = base * model.frame_pose(poses, tool_frame);
    // the Jacobian is in the robot's root frame; the world differs by the base rotation
    J.topRows<3>() = base.linear() * J.topRows<3>();
    J.bottomRows<3>() = base.linear() * J.bottomRows<3>();
    const Eigen::Matrix<double, 6, 1> twist = J * state.dq;
    state.tool_linear_velocity = twist.head<3>();
    state.tool_angular_velocity = twist.tail<3>();
  };
  update_kinematics();

  std::vector<double> controller_samples, step_samples;
  controller_samples.reserve(static_cast<std::size_t>(scenario.tasks.size() * 30000));
  step_samples.reserve(controller_samples.capacity());
  double cross_track_sq_sum = 0.0;
  long long ticks = 0;
  double t = 0.0;
  const auto loop_start = Clock::now();
  double plan_wall_us = 0.0;
  auto stop_clock = [&] {
    result.timing.sim_s = t;
    result.timing.wall_s = std::chrono::duration<double>(Clock::now() - loop_start).count() - 1e-6 * plan_wall_us;
    result.timing.real_time_factor = result.timing.wall_s > 0 ? t / result.timing.wall_s : 0.0;
    result.timing.controller_us = percentiles(controller_samples);
    result.timing.step_us = percentiles(step_samples);
    result.cross_track_rms_m = ticks > 0 ? std::sqrt(cross_track_sq_sum / static_cast<double>(ticks)) : 0.0;
  };

  const int hold_ticks = static_cast<int>(std::lround(0.1 / dt));
  for (std::size_t task_index = 0; task_index < scenario.tasks.size(); ++task_index) {
    const TaskConfig& task = scenario.tasks[task_index];
    // ---- plan and build the curve from where the tool is now
    PlannerInput input;
    input.start_tool = state.tool;
    input.task.goal = to_isometry(task.goal);
    for (const auto& v : task.via) input.task.via.push_back(to_vector(v));
    input.task.approach_direction = to_vector(task.approach.direction);
    input.task.approach_distance = task.approach.distance;
    input.task.position_tolerance = task.tolerance.position;
    input.task.orientation_tolerance = task.tolerance.orientation;
    input.bounds = Eigen::AlignedBox3d(to_vector(scenario.map.bounds.min), to_vector(scenario.map.bounds.max));
    Path path;
    const auto plan_start = Clock::now();
    try {
      const PlanStatus status = planner->plan(input, path);
      if (status != PlanStatus::Ok || path.waypoints.size() < 2) {
        result.status = RunStatus::PlanningFailed;
        result.message = std::string("planner ") + stages[0].info->name + ": " + to_string(status) +
                         (path.waypoints.size() < 2 && status == PlanStatus::Ok ? " (fewer than 2 waypoints)" : "");
        stop_clock();
        return finish(result);
      }
      for (const auto& w : path.waypoints) {
        if (!w.allFinite()) throw std::runtime_error("a waypoint is not finite");
      }
    } catch (const std::exception& e) {
      result.status = RunStatus::PlanningFailed;
      result.message = std::string("fault: planner ") + stages[0].info->name + " threw: " + e.what();
      stop_clock();
      return finish(result);
    }
    const auto traj_start = Clock::now();
    try {
      const PlanStatus status = trajectory->build(path);
      if (status != PlanStatus::Ok) {
        result.status = RunStatus::PlanningFailed;
        result.message = std::string("trajectory ") + stages[1].info->name + ": " + to_string(status);
        stop_clock();
        return finish(result);
      }
    } catch (const std::exception& e) {
      result.status = RunStatus::PlanningFailed;
      result.message = std::string("fault: trajectory ") + stages[1].info->name + " threw: " + e.what();
      stop_clock();
      return finish(result);
    }
    const auto traj_end = Clock::now();
    result.timing.plan_ms += 1e-3 * micros(plan_start, traj_start);
    result.timing.trajectory_ms += 1e-3 * micros(traj_start, traj_end);
    plan_wall_us += micros(plan_start, traj_end);
    result.path_waypoints += static_cast<int>(path.waypoints.size());
    for (std::size_t i = 1; i < path.waypoints.size(); ++i)
      result.path_length_m += (path.waypoints[i] - path.waypoints[i - 1]).norm();
    const Curve& curve = trajectory->curve();
    guidance->reset();
    controller->reset();

    const Eigen::Isometry3d goal = input.task.goal;
    const double task_end = t + task.timeout;
    int held = 0;
    double reached_at = std::nan("");
    bool task_done = false;
    while (!task_done) {
      if (t >= task_end - 0.5 * dt) {
        result.status = RunStatus::Timeout;
        result.message = "task " + std::to_string(task_index + 1) + " not reached within " +
                         format_double(task.timeout) + " s";
        break;
      }
      const auto tick_start = Clock::now();
      state.t = t;
      Reference reference;
      const auto ctrl_start = Clock::now();
      ControlStatus control_status = ControlStatus::Ok;
      std::string fault;
      try {
        reference = guidance->update(curve, state, Eigen::Quaterniond(goal.linear()), nullptr);
        if (!reference.v_ref.allFinite() || !reference.w_ref.allFinite())
          fault = std::string("guidance ") + stages[2].info->name + " returned a non-finite reference";
      } catch (const std::exception& e) {
        fault = std::string("guidance ") + stages[2].info->name + " threw: " + e.what();
      }
      const auto guidance_end = Clock::now();
      if (fault.empty()) {
        ControllerInput in;
        in.state = &state;
        in.reference = &reference;
        in.J = &J;
        in.limits = &model.limits();
        in.dt = dt;
        try {
          control_status = controller->update(in, dq_cmd);
          if (dq_cmd.size() != n || !all_finite(dq_cmd))
            fault = std::string("controller ") + stages[3].info->name + " returned a non-finite or wrong-sized command";
        } catch (const std::exception& e) {
          fault = std::string("controller ") + stages[3].info->name + " threw: " + e.what();
        }
      }
      const auto ctrl_end = Clock::now();
      if (!fault.empty()) {
        result.status = RunStatus::ControllerFailed;
        result.message = "fault: " + fault;
        break;
      }
      if (control_status == ControlStatus::Failed) {
        result.status = RunStatus::ControllerFailed;
        result.message = std::string("controller ") + stages[3].info->name + " reported failure";
        break;
      }
      const double controller_us = micros(guidance_end, ctrl_end);
      (void)ctrl_start;

      // the Panda's reflex checks the command before it is executed
      const int new_violations = limit_monitor.update(t, state.q, dq_cmd);
      sim.step(dq_cmd);
      ++ticks;
      t = static_cast<double>(ticks) * dt;  // not a running sum: no drift over long runs
      state.dq_cmd_prevprev = state.dq_cmd_prev;
      state.dq_cmd_prev = dq_cmd;
      state.q = sim.q();
      state.dq = sim.dq();
      update_kinematics();

      // contacts and clearance of the new configuration
      const auto& contacts = contact_monitor.update(t);
      for (const auto& c : contacts) {
        bool known = false;
        for (auto& rec : result.contacts) {
          if (rec.link == c.link && rec.obstacle == c.obstacle) {
            rec.depth_m = std::max(rec.depth_m, c.depth);
            known = true;
          }
        }
        if (!known && result.contacts.size() < 1000) result.contacts.push_back({t, c.link, c.obstacle, c.depth});
      }
      const Clearance clearance = clearance_monitor.update(poses);
      if (clearance.distance < result.min_clearance_m) {
        result.min_clearance_m = clearance.distance;
        result.min_clearance_link = clearance.link;
        result.min_clearance_obstacle = clearance.obstacle;
      }
      for (int i = 0; i < n; ++i) {
        const auto& lim = model.limits()[i];
        result.joint_limit_margin_min_rad =
            std::min({result.joint_limit_margin_min_rad, state.q[i] - lim.lower, lim.upper - state.q[i]});
      }
      const double cross_track = reference.cross_track.norm();
      result.cross_track_max_m = std::max(result.cross_track_max_m, cross_track);
      cross_track_sq_sum += cross_track * cross_track;

      if (trace.is_open()) {
        TraceRow row;
        row.t = t;
        row.q = state.q;
        row.dq = state.dq;
        row.cmd_dq = dq_cmd;
        row.tool = state.tool;
        row.s_star = reference.s_star;
        row.cross_track_m = cross_track;
        row.v_ref = reference.v_ref;
        row.w_ref = reference.w_ref;
        row.min_clearance_m = clearance.distance;
        row.controller_us = controller_us;
        trace.write(row);
      }
      controller_samples.push_back(controller_us);
      step_samples.push_back(micros(tick_start, Clock::now()));

      if (!contacts.empty() && scenario.sim.stop_on_contact) {
        result.status = RunStatus::Collision;
        result.message = "contact " + contacts.front().link + " / " + contacts.front().obstacle;
        break;
      }
      if (new_violations > 0 && scenario.sim.abort_on_limit_violation) {
        result.status = RunStatus::LimitViolation;
        result.message = limit_monitor.first_violation_text();
        break;
      }
      // reached: within tolerance, held for 0.1 s
      const double pos_err = (state.tool.translation() - goal.translation()).norm();
      const double rot_err = orientation_error(state.tool, goal);
      if (pos_err <= task.tolerance.position && rot_err <= task.tolerance.orientation) {
        if (held == 0) reached_at = t;
        if (++held >= hold_ticks) task_done = true;
      } else {
        held = 0;
      }
    }
    result.final_position_error_m = (state.tool.translation() - goal.translation()).norm();
    result.final_orientation_error_rad = orientation_error(state.tool, goal);
    if (!task_done) break;
    if (task_index + 1 == scenario.tasks.size()) {
      result.status = result.contacts.empty() ? RunStatus::Reached : RunStatus::Collision;
      result.time_to_goal_s = reached_at;
    }
  }
  long long violations = 0;
  for (int k = 0; k < 4; ++k) {
    result.limit_violations[k] = limit_monitor.counts()[k];
    violations += result.limit_violations[k];
  }
  if (violations > 0 && result.status == RunStatus::Reached) result.status = RunStatus::LimitViolation;
  stop_clock();
  return finish(result);
}

}  // namespace vsnet
