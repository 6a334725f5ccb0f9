#include "vsnet/runner/simulation.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include "vsnet/common/thread_cpu_time.h"
#include "vsnet/geometry/rotation.h"
#include "vsnet/model/limit_shaping.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/diagnosis.h"
#include "vsnet/runner/dynamic_run.h"
#include "vsnet/runner/json_writer.h"
#include "vsnet/runner/map_setup.h"
#include "vsnet/runner/replan.h"
#include "vsnet/runner/setup.h"
#include "vsnet/runner/trace_writer.h"
#include "vsnet/runner/world_setup.h"
#include "vsnet/planning/arm_world_query.h"
#include "vsnet/planning/reference_check.h"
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
  out.close();  // flushes: a full disk shows here
  if (!out) throw std::runtime_error(path.string() + ": cannot write (" + std::strerror(errno) + ")");
}

// Within tolerance for this long counts as reached.
constexpr double kHoldTime = 0.1;  // [s]

// Whether any stage the run uses declared it needs the distance field; a
// caller's guidance (Python) cannot declare, and may read it: it gets one.
bool pipeline_needs_field(const std::array<StageSetup, 4>& stages, const StageOverrides& overrides) {
  const bool used[4] = {true, true, overrides.guidance == nullptr, overrides.controller == nullptr};
  bool needs = overrides.guidance != nullptr;
  for (int i = 0; i < 4; ++i) needs = needs || (used[i] && stages[i].info->needs_distance_field);
  return needs;
}

std::vector<ObstaclePose> obstacle_poses(const std::vector<Obstacle>& obstacles) {
  // the shapes are given in the world frame at t = 0: every pose starts at identity
  std::vector<ObstaclePose> poses;
  for (const Obstacle& o : obstacles) poses.push_back({o.name, Eigen::Isometry3d::Identity()});
  return poses;
}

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
        clearance_monitor(model, base, obstacles, s.world.ground),
        limit_monitor(model.limits(), s.sim.dt),
        arm_query(model, base, obstacles, checker_options(s)),
        dynamic(s, model, base, obstacles),
        replan_trigger(s.replan, model, base, obstacles, dynamic.world().moving()),
        poses_of_obstacles(obstacle_poses(obstacles)),
        world{world_query(), poses_of_obstacles},
        robot{model, base, tool_frame} {
    result.scenario = s.name;
    result.variant = s.variant;
    result.dynamic.present = dynamic.active();
    result.dynamic.perception_rate_hz = s.perception.rate_hz;
    result.dynamic.perception_latency_s = s.perception.latency_s;
    for (int i = 0; i < 4; ++i) result.plugins[i] = {stages[i].info->name, stages[i].info->version};
    // the dampers' own view of a moving world; in a static one they read the monitors' pairs
    // and SSM's distances at the truth come from the clearance monitor's pass
    if (dynamic.active()) {
      perceived_proximity = std::make_unique<ProximityQuery>(model, base, obstacles, s.world.ground);
      clearance_monitor.track_movable();
      perceived_proximity->track_movable();
    }
    create_stages(registry, overrides);
    if (pipeline_needs_field(stages, overrides)) build_field();
    reset_state();
    long long expected_ticks = 0;
    for (const auto& task : s.tasks) expected_ticks += static_cast<long long>(task.timeout / dt) + 1;
    controller_samples.reserve(static_cast<std::size_t>(expected_ticks));
    step_samples.reserve(static_cast<std::size_t>(expected_ticks));
    if (!options.out_dir.empty()) {
      out_dir = options.out_dir;
      std::filesystem::create_directories(out_dir);
      write_text(out_dir / "effective_scenario.yaml", to_yaml(with_plugin_defaults(s, stages)));
      if (options.write_trace) trace.open((out_dir / "trace.csv").string(), model.dof(), dynamic.moving_names());
    }
    loop_start = Clock::now();
  }

  // The planner's and the guidance's view of the world (thesis 4.1); with
  // moving obstacles a map that follows them incrementally (sense_world).
  void build_field() {
    const auto edt_start = Clock::now();
    const double edt_cpu_start = thread_cpu_seconds();
    if (dynamic.active()) {
      moving_map = build_moving_map(scenario, obstacles, dynamic.world().moving());
      world.field = &moving_map->field();
    } else {
      field_storage = build_distance_field(scenario, obstacles);
      world.field = &field_storage;
    }
    result.timing.edt_ms = 1e-3 * micros(edt_start, Clock::now());
    result.timing.edt_cpu_ms = 1e3 * (thread_cpu_seconds() - edt_cpu_start);
  }

  // The plugins of the four stages, or the caller's overrides in their place.
  void create_stages(const PluginRegistry& registry, const StageOverrides& overrides) {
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
    proximity_cutoff_m = cutoff;
    if (wants_proximity) {
      if (perceived_proximity) perceived_proximity->set_cutoff(cutoff);
      clearance_monitor.set_cutoff(cutoff);
    }
    if (overrides.guidance != nullptr) result.plugins[2] = overrides.guidance_stamp;
    if (overrides.controller != nullptr) result.plugins[3] = overrides.controller_stamp;
  }

  // The robot at rest in initial_q.
  void reset_state() {
    const int n = model.dof();
    Eigen::VectorXd q0(n);
    for (int i = 0; i < n; ++i) q0[i] = scenario.robot.initial_q[i];
    sim.reset(q0);
    state.q = q0;
    state.dq = Eigen::VectorXd::Zero(n);
    state.dq_cmd_prev = Eigen::VectorXd::Zero(n);
    state.dq_cmd_prevprev = Eigen::VectorXd::Zero(n);
    command.output.dq_cmd = Eigen::VectorXd::Zero(n);
    update_kinematics();
    clearance_now = measure_clearance().distance;
    hold_ticks = static_cast<int>(std::lround(kHoldTime / dt));
  }

  static SimOptions sim_options(const Scenario& s) {
    SimOptions o;
    o.dt = s.sim.dt;
    o.gravity = to_vector(s.sim.gravity);
    o.ground = s.world.ground;
    return o;
  }

  const WorldQuery& world_query() const { return arm_query; }

  // the planners' checker keeps the links off the ground exactly when the simulator has one
  static planning::CheckerOptions checker_options(const Scenario& s) {
    planning::CheckerOptions o;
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

  // How a run ends, as the step that ended it saw it.
  struct RunEnd {
    RunStatus status = RunStatus::Timeout;
    std::string message;
    bool fault = false;  // a stage threw or broke its contract: an internal fault (exit 3)
  };

  // The one place a run's status is decided: reaching the goal with contacts
  // is a collision, with limit violations a limit violation; a fault is
  // marked as such (RunResult::fault) and its message says so.
  void end(RunEnd how) {
    if (how.status == RunStatus::Reached && !result.contacts.empty()) {
      how = {RunStatus::Collision, "reached, with contacts"};
    }
    if (how.status == RunStatus::Reached && limit_monitor.total() > 0) how.status = RunStatus::LimitViolation;
    result.status = how.status;
    if (how.status == RunStatus::Collision || how.status == RunStatus::LimitViolation) record_final_row();
    result.fault = how.fault;
    result.message = how.fault ? "fault: " + how.message : std::move(how.message);
    if (!result.success()) result.why = diagnose(end_state());
    finished = true;
    finalize();
  }

  // What diagnose() reads: the state, the monitors and the last tick's
  // controller output and pairs, as the run ended.
  RunEndState end_state() const {
    RunEndState e;
    const std::size_t task = std::min(task_index, scenario.tasks.size() - 1);
    e.task = static_cast<int>(task) + 1;
    e.position_error_m = result.final_position_error_m;
    e.orientation_error_rad = result.final_orientation_error_rad;
    e.position_tolerance_m = scenario.tasks[task].tolerance.position;
    e.orientation_tolerance_rad = scenario.tasks[task].tolerance.orientation;
    e.tool_linear_velocity = state.tool_linear_velocity;
    e.tool_angular_velocity = state.tool_angular_velocity;
    e.q = &state.q;
    e.limits = &model.limits();
    if (controller_ran) e.pairs = &proximity_pairs;  // else no damper held anything
    e.proximity_cutoff_m = proximity_cutoff_m;
    e.model = &model;
    e.obstacles = &obstacles;
    e.controller_status = command.status;
    e.controller_reason = command.output.reason;
    if (limit_monitor.first_violation()) e.first_violation = &*limit_monitor.first_violation();
    if (!result.contacts.empty()) e.first_contact = &result.contacts.front();
    return e;
  }

  // Fills what is derived from the whole run; once finished, writes
  // result.json once. Cheap to call again: the percentiles are recomputed
  // only when ticks were added since the last call.
  void finalize() {
    result.timing.sim_s = t;
    result.timing.wall_s = std::chrono::duration<double>(Clock::now() - loop_start).count() - 1e-6 * plan_wall_us;
    result.timing.real_time_factor = result.timing.wall_s > 0 ? t / result.timing.wall_s : 0.0;
    if (finalized_ticks != ticks || finished) {
      std::vector<double> c = controller_samples, st = step_samples;
      result.timing.controller_us = percentiles(c);
      result.timing.step_us = percentiles(st);
      finalized_ticks = ticks;
    }
    result.cross_track_rms_m = ticks > 0 ? std::sqrt(cross_track_sq_sum / static_cast<double>(ticks)) : 0.0;
    for (int k = 0; k < 4; ++k) result.limit_violations[k] = limit_monitor.counts()[k];
    result.timing.trace_writer_cpu_ms = 1e3 * trace.writer_cpu_s();
    if (!finished || written) return;
    trace.finish();
    result.timing.trace_writer_cpu_ms = 1e3 * trace.writer_cpu_s();  // all of it: the thread has ended
    if (!out_dir.empty()) write_text(out_dir / "result.json", to_json(result));
    written = true;
  }

  // ---- planning: the planner's path, then the trajectory's curve

  TaskSpec task_spec(const TaskConfig& task) const {
    TaskSpec spec;
    spec.goal = to_isometry(task.goal);
    if (task.goal_kind == TaskConfig::GoalKind::Joints) {  // its tool pose, for every planner and the end check
      spec.goal_q = Eigen::Map<const Eigen::VectorXd>(task.goal_q.data(), static_cast<Eigen::Index>(task.goal_q.size()));
      spec.goal = base * model.frame_pose(model.forward_kinematics(spec.goal_q), tool_frame);
    }
    for (const auto& v : task.via) spec.via.push_back(to_vector(v));
    spec.approach_direction = to_vector(task.approach.direction);
    spec.approach_distance = task.approach.distance;
    spec.approach_given = task.approach_given;
    spec.position_tolerance = task.tolerance.position;
    spec.orientation_tolerance = task.tolerance.orientation;
    return spec;
  }

  bool run_planner() {
    std::optional<RunEnd> failed = make_path();
    if (failed) end(std::move(*failed));
    return !failed;
  }

  // The planner's path for the current task from the measured state, and
  // its goal; how the run ends when there is none (a replan keeps its old
  // plan then, unless it is a fault).
  std::optional<RunEnd> make_path() {
    const std::string& name = stages[0].info->name;
    const TaskSpec spec = task_spec(scenario.tasks[task_index]);
    const Eigen::AlignedBox3d bounds(to_vector(scenario.map.bounds.min), to_vector(scenario.map.bounds.max));
    const PlannerInput input{state.tool, state.q, robot, spec, bounds, world};
    goal = spec.goal;
    path = Path();
    if (std::string breach = check_input(input); !breach.empty())
      return RunEnd{RunStatus::PlanningFailed, "engine: planner input: " + breach, true};
    try {
      const PlanStatus status = planner->plan(input, path);
      if (status != PlanStatus::Ok)
        return RunEnd{RunStatus::PlanningFailed,
                      "planner " + name + ": " + to_string(status) + (path.reason.empty() ? "" : ": " + path.reason)};
    } catch (const std::exception& e) {
      return RunEnd{RunStatus::PlanningFailed, "planner " + name + ": " + e.what(), true};
    }
    if (std::string edge = uncertified_edge(); !edge.empty())
      return RunEnd{RunStatus::PlanningFailed, "planner " + name + ": " + edge};
    // the planner's output is the trajectory's input: its contract is checked here
    const TrajectoryInput next{path, robot, world};
    if (std::string breach = check_input(next); !breach.empty()) {
      const bool too_short = path.waypoints.size() < 2 && path.joint_waypoints.size() < 2;
      return RunEnd{RunStatus::PlanningFailed, "planner " + name + ": " + breach, !too_short};
    }
    return std::nullopt;
  }

  // The engine's own check of a joint-space plan before it runs: every
  // edge, from the measured start on, certified contact-free (margin 0) by
  // the sound motion check. "" when it holds.
  std::string uncertified_edge() {
    const std::vector<Eigen::VectorXd>& joints = path.joint_waypoints;
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (joints[i].size() != model.dof()) return "";  // check_input of the trajectory's input names it
      const Eigen::VectorXd& from = i == 0 ? state.q : joints[i - 1];
      if (i == 0 && (joints[0] - state.q).norm() > 1e-6)
        return "engine: the joint path does not start at the measured configuration";
      if (!world_query().motion_free(from, joints[i], 0.0))
        return "engine: joint path edge " + std::to_string(i) + " is not certified free (nearest " +
               world_query().closest_pair(joints[i]) + ")";
    }
    return "";
  }

  bool run_trajectory() {
    const std::string& name = stages[1].info->name;
    TrajectoryOutput out;
    try {
      const PlanStatus status = trajectory->build({path, robot, world}, out);
      if (status != PlanStatus::Ok) {
        end({RunStatus::PlanningFailed,
             "trajectory " + name + ": " + to_string(status) + (out.reason.empty() ? "" : ": " + out.reason)});
        return false;
      }
      if (out.curve == nullptr) throw std::runtime_error("returned Ok without a curve");
    } catch (const std::exception& e) {
      end({RunStatus::PlanningFailed, "trajectory " + name + ": " + e.what(), true});
      return false;
    }
    curve = out.curve;
    joint_reference = out.joint_reference;
    replan_trigger.follow(joint_reference);  // the trigger's samples of what runs now
    if (std::string why = uncertified_reference(); !why.empty()) {
      end({RunStatus::PlanningFailed, "engine: trajectory " + name + ": " + why});
      return false;
    }
    return true;
  }

  // The engine's own check of what a joint-space trajectory executes, its
  // timed joint reference q(t) (which may leave the certified edges, e.g.
  // through blended corners), contact-free (margin 0) by the sound chord
  // check of planning/reference_check.h. "" when it holds or there is none.
  std::string uncertified_reference() {
    if (joint_reference == nullptr || joint_reference->parameter() != JointReference::Parameter::Time) return "";
    return planning::uncertified_reference(arm_query.checker(), *joint_reference, model.limits());
  }

  bool plan_task() {
    const auto plan_start = Clock::now();
    if (!run_planner()) return false;
    const auto traj_start = Clock::now();
    if (!run_trajectory()) return false;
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
    task_end = t + scenario.tasks[task_index].timeout;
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
    waypoints.close();
    samples.close();
    if (!waypoints || !samples)
      throw std::runtime_error((out_dir / (waypoints ? "curve.csv" : "path.csv")).string() +
                               ": cannot write (" + std::strerror(errno) + ")");
  }

  // ---- the control tick, in its steps

  // One control tick; the run may end in any step of it.
  void tick() {
    if (task_timed_out()) return;
    const auto tick_start = Clock::now();
    double controller_us = 0.0;
    if (!run_stages(controller_us)) return;
    record_row(controller_us);
    const int new_violations = step_physics();
    update_monitors();
    controller_samples.push_back(controller_us);
    step_samples.push_back(micros(tick_start, Clock::now()));
    check_end(new_violations);
  }

  bool task_timed_out() {
    const TaskConfig& task = scenario.tasks[task_index];
    if (t < task_end - 0.5 * dt) return false;
    end({RunStatus::Timeout,
         "task " + std::to_string(task_index + 1) + " not reached within " + format_double(task.timeout) + " s"});
    return true;
  }

  // The guidance's reference, then the controller's command; false when the run ended.
  bool run_stages(double& controller_us) {
    state.t = t;
    world.t = t;
    sense_world();
    if (!replan_if_needed()) return false;
    if (!run_guidance() || !run_controller(controller_us)) return false;
    scale_command();
    return true;
  }

  // The net's view of the moving obstacles (the perception block): a new
  // camera frame moves them in the stages' WorldView, the dampers' proximity
  // query, the planner's WorldQuery and, when a stage needs one, the field.
  void sense_world() {
    if (!dynamic.active()) return;
    const double seen = dynamic.world().frame_time(t);  // [s] when the newest frame was taken
    if (!dynamic.sense(t, poses_of_obstacles)) {
      if (seen != dampers_seen) see_obstacles_at_rest(seen);
      return;
    }
    ++world.version;
    ++result.dynamic.world_updates;
    for (int index : dynamic.world().moving()) {
      const Eigen::Isometry3d& pose = poses_of_obstacles[index].pose;
      perceived_proximity->set_obstacle_pose(index, pose);
      // the dampers' obstacle velocity: the last two frames' difference (NEO)
      perceived_proximity->set_obstacle_motion(index, dampers_view[index], seen - dampers_seen);
      dampers_view[index] = pose;
      arm_query.set_obstacle_pose(index, pose);
      if (moving_map) moving_map->move(index, pose);
    }
    dampers_seen = seen;
    dampers_at_rest = false;
    if (moving_map) moving_map->refresh();  // equal to a full rebuild of the view
    replan_trigger.see(poses_of_obstacles);
  }

  // The net's own replan (ReplanTrigger, replan.h): at a new camera frame
  // when the rest of the plan is blocked where the net sees the moving
  // obstacles, or when the arm has been held. False when the run ended.
  bool replan_if_needed() {
    if (!replan_trigger.enabled() || !planned) return true;
    std::string why = replan_trigger.held(t, state.tool.translation(), position_error, speed_scale);
    // a view seen while no replan may start is checked once one may
    if (world.version != checked_version && replan_trigger.may_replan(t)) {
      checked_version = world.version;
      std::string blocked =
          replan_trigger.blocked(path, curve, guided.reference.s_star, state.tool.translation(), state.q);
      if (!blocked.empty()) why = std::move(blocked);
    }
    if (why.empty() || !replan_trigger.may_replan(t)) return true;
    return replan_now(std::move(why));
  }

  // The current task planned again from the measured state, with the
  // planner and trajectory of the run; the task's timeout runs on. Without
  // a new path the old plan goes on (and is tried again later); a fault, or
  // a trajectory that fails on a new path, ends the run.
  bool replan_now(std::string why) {
    replan_trigger.replanning(t);
    ReplanRecord record{t, static_cast<int>(task_index) + 1, std::move(why), false, ""};
    const Path kept_path = path;
    const Eigen::Isometry3d kept_goal = goal;
    const auto plan_start = Clock::now();
    std::optional<RunEnd> failed = make_path();
    const auto traj_start = Clock::now();
    const bool built = !failed && run_trajectory();
    const auto traj_end = Clock::now();
    result.timing.plan_ms += 1e-3 * micros(plan_start, traj_start);
    result.timing.trajectory_ms += 1e-3 * micros(traj_start, traj_end);
    plan_wall_us += micros(plan_start, traj_end);
    if (failed) {
      path = kept_path;
      goal = kept_goal;
      record.message = failed->message;
    } else if (!built) {
      record.message = result.message;  // run_trajectory ended the run
    }
    record.replanned = built;
    result.dynamic.replans.push_back(std::move(record));
    if (failed && failed->fault) end(std::move(*failed));
    if (finished) return false;
    if (built) {
      guidance_stage->reset();
      controller_stage->reset();
    }
    return true;
  }

  // A new frame in which nothing moved: the dampers see every obstacle at rest.
  void see_obstacles_at_rest(double seen) {
    for (int index : dynamic.world().moving()) perceived_proximity->set_obstacle_motion(index, dampers_view[index], 0.0);
    dampers_seen = seen;
    dampers_at_rest = true;
  }

  // The moving obstacles' nearest robot shapes at the net's view and the
  // present poses from a pass this tick already made, when one was made at
  // exactly that view (the dampers' query holds a frame's poses only when
  // they moved by more than 1 nm; the clearance monitor's is the truth):
  // SSM's speed scale then computes no distance of its own. Null otherwise.
  const std::vector<ProximityQuery::ObstacleNearest>* seen_nearest() const {
    auto view_is = [&](auto pose_of) {
      for (int index : dynamic.world().moving())
        if (pose_of(index).matrix() != poses_of_obstacles[index].pose.matrix()) return false;
      return true;
    };
    if (perceived_evaluated && view_is([&](int i) -> const Eigen::Isometry3d& { return dampers_view[i]; }))
      return &perceived_proximity->per_obstacle();
    if (view_is([&](int i) -> const Eigen::Isometry3d& { return dynamic.truth()[i].pose; }))
      return &clearance_monitor.per_obstacle();
    return nullptr;
  }

  // Speed and separation monitoring's speed scale (ssm.speed_scaling), applied
  // to the controller's command like a speed override: every joint's
  // velocity times the scale (so every point of the arm slows by it, along
  // the same path), at most as fast as the acceleration and jerk limits allow.
  void scale_command() {
    if (!dynamic.active()) return;
    speed_scale = dynamic.speed_scale(t, root_poses, state.dq, poses_of_obstacles, seen_nearest());
    if (speed_scale >= 1.0) return;
    Eigen::VectorXd& dq_cmd = command.output.dq_cmd;
    for (int i = 0; i < model.dof(); ++i) {
      bool conflict = false;
      const CommandInterval smooth = smooth_interval(model.limits()[i], state.dq_cmd_prev[i],
                                                     state.dq_cmd_prevprev[i], dt, 1.0, conflict);
      // the hard stop keeps the last word (limit_shaping.h): a command the
      // controller had to stop at a position limit is not undone here
      dq_cmd[i] = keep_inside_position_limits(smooth.clamp(speed_scale * dq_cmd[i]), model.limits()[i],
                                              state.q[i], dt);
    }
  }

  bool run_guidance() {
    const std::string& name = result.plugins[2].name;
    const Eigen::Quaterniond goal_orientation(goal.linear());
    const GuidanceInput in{*curve, joint_reference, state, goal_orientation, robot, world};
    if (std::string breach = check_input(in); !breach.empty()) {
      end({RunStatus::ControllerFailed, "engine: guidance input: " + breach, true});
      return false;
    }
    guided.reference = Reference();
    guided.reason.clear();
    GuidanceStatus status = GuidanceStatus::Ok;
    try {
      status = guidance_stage->update(in, guided);
    } catch (const std::exception& e) {
      end({RunStatus::ControllerFailed, "guidance " + name + ": " + e.what(), true});
      return false;
    }
    const Reference& r = guided.reference;
    if (!r.v_ref.allFinite() || !r.w_ref.allFinite()) {
      end({RunStatus::ControllerFailed, "guidance " + name + " returned a non-finite reference", true});
      return false;
    }
    if (status != GuidanceStatus::Ok) {
      end({RunStatus::ControllerFailed,
           "guidance " + name + " reported failure" + (guided.reason.empty() ? "" : ": " + guided.reason)});
      return false;
    }
    return true;
  }

  // controller_us [us]: the proximity query and the controller's call (the
  // engine's input check is not the controller's time).
  bool run_controller(double& controller_us) {
    const std::string& name = result.plugins[3].name;
    const bool with_pairs = wants_proximity && clearance_monitor.pairs_possible();
    // the check reads no pairs: they are filled after it, inside the timed part
    const ControllerInput in{state, guided.reference, J, model.limits(), dt,
                             with_pairs ? proximity_pairs : kNoProximityPairs};
    if (std::string breach = check_input(in); !breach.empty()) {
      // the reference is the guidance's output: a breach there is the guidance's fault
      end({RunStatus::ControllerFailed, "guidance " + result.plugins[2].name + ": " + breach, true});
      return false;
    }
    ControllerOutput& out = command.output;
    out.dq_cmd.resize(model.dof());
    out.reason.clear();
    const auto controller_start = Clock::now();
    perceived_evaluated = false;
    if (with_pairs && !monitors_gave_pairs()) {
      perceived_evaluated = perceived_proximity != nullptr;
      if (perceived_proximity) perceived_proximity->update(root_poses, proximity_pairs);
      else clearance_monitor.update(root_poses, proximity_pairs);  // a static world: the net sees the truth
    }
    controller_ran = true;
    try {
      command.status = controller_stage->update(in, out);
    } catch (const std::exception& e) {
      end({RunStatus::ControllerFailed, "controller " + name + ": " + e.what(), true});
      return false;
    }
    controller_us = micros(controller_start, Clock::now());
    if (out.dq_cmd.size() != model.dof() || !out.dq_cmd.allFinite()) {
      end({RunStatus::ControllerFailed, "controller " + name + " returned a non-finite or wrong-sized command", true});
      return false;
    }
    if (command.status == ControlStatus::Failed) {
      end({RunStatus::ControllerFailed,
           "controller " + name + " reported failure" + (out.reason.empty() ? "" : ": " + out.reason)});
      return false;
    }
    return true;
  }

  // One trace row is one instant: the state the stages saw at t, their
  // reference and command (the step's outcome is the next row).
  void record_row(double controller_us) {
    const Reference& reference = guided.reference;
    row.t = t;
    row.q = state.q;
    row.dq = state.dq;
    row.cmd_dq = command.output.dq_cmd;
    row.tool = state.tool;
    row.s_star = reference.s_star;
    row.cross_track_m = reference.cross_track.norm();
    row.v_ref = reference.v_ref;
    row.w_ref = reference.w_ref;
    row.min_clearance_m = clearance_now;
    row.controller_us = controller_us;
    if (dynamic.active()) dynamic.true_poses(t, row.obstacles);
    if (trace.is_open()) trace.write(row);
  }

  // A run that ends in a contact or a limit violation ends its trace with
  // the state it ended in (the step's outcome, which no next row shows), so
  // that `vsnet check` on the trace sees what the monitors saw. No stage ran
  // for it: its command and reference columns repeat the last tick's, and
  // controller_us is 0. The column set stays (ARCHITECTURE.md Part 1).
  void record_final_row() {
    if (ticks == 0 || row.t == t) return;  // nothing stepped since the last row
    row.t = t;
    row.q = state.q;
    row.dq = state.dq;
    row.tool = state.tool;
    row.min_clearance_m = clearance_now;
    row.controller_us = 0.0;
    if (dynamic.active()) dynamic.true_poses(t, row.obstacles);  // where the monitors judged them
    if (trace.is_open()) trace.write(row);
  }

  // The reflex, then Bullet's step; returns the reflex's new violations.
  int step_physics() {
    const Eigen::VectorXd& dq_cmd = command.output.dq_cmd;
    // the Panda's reflex judges the command before it is executed
    const int new_violations = limit_monitor.update(t, state.q, dq_cmd);
    // the world moves with the arm: its contacts after the step are at t + dt
    if (dynamic.active()) dynamic.move_truth(static_cast<double>(ticks + 1) * dt, sim, clearance_monitor);
    dq_before_step = state.dq;
    sim.step(dq_cmd);
    ++ticks;
    t = static_cast<double>(ticks) * dt;  // not a running sum: no drift over long runs
    state.dq_cmd_prevprev = state.dq_cmd_prev;
    state.dq_cmd_prev = dq_cmd;
    state.q = sim.q();
    state.dq = sim.dq();
    update_kinematics();
    return new_violations;
  }

  // The clearance monitor's distances at the true poses. When the net's view
  // is the truth (a static world; a moving one while what the net saw is
  // where everything is), the same evaluation gives the dampers' pairs for
  // the next tick: each link-obstacle distance is computed once a tick.
  // Where the net's view is late, the dampers' pairs are a second evaluation
  // against the perceived poses (run_controller): a different question.
  const Clearance& measure_clearance() {
    pairs_at_truth = wants_proximity && (!dynamic.active() || (net_sees_truth && dampers_at_rest));
    if (pairs_at_truth) return clearance_monitor.update(root_poses, proximity_pairs);
    return clearance_monitor.update(root_poses);
  }

  // Whether proximity_pairs, from the monitors' last evaluation, are the
  // dampers' pairs now: the arm has not moved since (they ran after the
  // step) and the net sees every moving obstacle where the truth was then.
  bool monitors_gave_pairs() {
    if (dynamic.active()) net_sees_truth = net_view_is_truth();
    return pairs_at_truth && (!dynamic.active() || (net_sees_truth && dampers_at_rest));
  }

  // Bit for bit: the dampers' query holds the poses of the last frame that
  // moved something (a frame within 1 nm of it is not pushed). The monitors'
  // pairs carry no obstacle velocity: they stand in only while the net sees
  // everything at rest.
  bool net_view_is_truth() const {
    for (int index : dynamic.world().moving())
      if (dampers_view[index].matrix() != dynamic.truth()[index].pose.matrix()) return false;
    return true;
  }

  // Contacts and clearance of the new state, and the run's running measures.
  void update_monitors() {
    const Clearance& cl = measure_clearance();
    tick_contacts = contact_monitor.update(t);
    add_clearance_contacts(t, clearance_monitor, tick_contacts);
    record_contacts();
    if (dynamic.active())
      dynamic.monitor(t, root_poses, state.dq, speed_scale, clearance_monitor.per_obstacle(), result.dynamic);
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
    const double cross_track = guided.reference.cross_track.norm();
    result.cross_track_max_m = std::max(result.cross_track_max_m, cross_track);
    cross_track_sq_sum += cross_track * cross_track;
    position_error = (state.tool.translation() - goal.translation()).norm();
    orientation_error_rad = orientation_error(state.tool, goal);
    result.final_position_error_m = position_error;
    result.final_orientation_error_rad = orientation_error_rad;
    clearance_now = cl.distance;
  }

  // Each (link, obstacle) pair once, with its deepest penetration; with
  // moving obstacles also whether the robot was moving when it began (at
  // the start of the step that made it: a push afterwards moves any robot).
  void record_contacts() {
    RobotMotion motion = RobotMotion::Unreported;
    if (dynamic.active())
      motion = dq_before_step.cwiseAbs().maxCoeff() > kRobotMovingThreshold ? RobotMotion::Moving
                                                                             : RobotMotion::Stopped;
    for (const auto& c : tick_contacts) {
      bool known = false;
      for (auto& rec : result.contacts) {
        if (rec.link == c.link && rec.obstacle == c.obstacle) {
          rec.depth_m = std::max(rec.depth_m, c.depth);
          known = true;
        }
      }
      if (!known && result.contacts.size() < 1000) result.contacts.push_back({t, c.link, c.obstacle, c.depth, motion});
    }
  }

  // Contact, limit abort, or the task reached (held within tolerance for kHoldTime).
  void check_end(int new_violations) {
    if (!tick_contacts.empty() && scenario.sim.stop_on_contact) {
      end({RunStatus::Collision, "contact " + tick_contacts.front().link + " / " + tick_contacts.front().obstacle});
      return;
    }
    if (new_violations > 0 && scenario.sim.abort_on_limit_violation) {
      end({RunStatus::LimitViolation, limit_monitor.first_violation_text()});
      return;
    }
    const TaskConfig& task = scenario.tasks[task_index];
    if (position_error > task.tolerance.position || orientation_error_rad > task.tolerance.orientation) {
      held = 0;
      return;
    }
    if (held == 0) reached_at = t;
    if (++held < hold_ticks) return;
    planned = false;
    if (++task_index == scenario.tasks.size()) {
      result.time_to_goal_s = reached_at;
      end({RunStatus::Reached, ""});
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
  std::unique_ptr<ProximityQuery> perceived_proximity;  // the dampers' query at the net's view (moving worlds)
  // The planners' whole-arm queries (the fast checker), its movable
  // obstacles placed where the net sees them.
  planning::ArmWorldQuery arm_query;
  DynamicRun dynamic;  // moving obstacles: truth, the net's view, SSM
  ReplanTrigger replan_trigger;  // the net's own replans in a moving world
  std::uint64_t checked_version = 0;  // the world version the plan was last checked in
  std::vector<ObstaclePose> poses_of_obstacles;  // the net's view (WorldView::obstacles)
  WorldView world;  // what the stages see; field set when the pipeline needs one
  const RobotView robot;
  std::vector<ProximityPair> proximity_pairs;
  // where the dampers' query (perceived_proximity) has each obstacle [world <- its t = 0 pose]
  std::vector<Eigen::Isometry3d> dampers_view = std::vector<Eigen::Isometry3d>(obstacles.size(), Eigen::Isometry3d::Identity());
  double dampers_seen = 0.0;    // [s] when the frame in dampers_view was taken
  bool dampers_at_rest = true;  // the last frame moved nothing (obstacle velocities 0)
  bool controller_ran = false;  // a controller was called (and got proximity_pairs) at least once
  bool pairs_at_truth = false;  // proximity_pairs came from the monitors' last evaluation
  bool net_sees_truth = true;   // moving world: the net's view equalled the truth at the last check
  bool perceived_evaluated = false;  // perceived_proximity ran this tick (at root_poses)
  std::vector<Contact> tick_contacts;  // Bullet's and the exact clearance's, this tick
  bool wants_proximity = false;
  double proximity_cutoff_m = 0.0;  // [m] the controller's (0: it asks for no pairs)
  DistanceField field_storage;                    // a static world's field
  std::unique_ptr<MovingObstacleMap> moving_map;  // a moving world's field (when one is needed)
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
  long long finalized_ticks = -1;  // ticks when the percentiles were last computed

  // ---- state of the run
  RobotState state;
  GuidanceOutput guided;  // the reference of the last tick
  struct Command {
    ControllerOutput output;  // dq_cmd [rad/s] of the last tick
    ControlStatus status = ControlStatus::Ok;
  } command;
  Poses root_poses, world_poses;
  Jacobian J;
  Path path;
  const Curve* curve = nullptr;
  const JointReference* joint_reference = nullptr;
  Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();
  std::size_t task_index = 0;
  bool planned = false;
  double t = 0.0, task_end = 0.0, reached_at = std::nan("");
  long long ticks = 0;
  int held = 0, hold_ticks = 100;
  double cross_track_sq_sum = 0.0, plan_wall_us = 0.0;
  double clearance_now = 0.0;  // [m] of the current configuration
  double speed_scale = 1.0;    // SSM's scale of this tick's command
  Eigen::VectorXd dq_before_step;  // [rad/s] measured at the start of this tick's step
  double position_error = 0.0, orientation_error_rad = 0.0;  // [m], [rad] of the tool to the goal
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
const DistanceField* Simulation::field() const { return impl_->world.field; }
double Simulation::time() const { return impl_->t; }
std::size_t Simulation::task_index() const { return impl_->task_index; }
const RobotState& Simulation::state() const { return impl_->state; }
const Reference& Simulation::reference() const { return impl_->guided.reference; }
const Eigen::VectorXd& Simulation::command() const { return impl_->command.output.dq_cmd; }
const Path& Simulation::path() const { return impl_->path; }
const Curve* Simulation::curve() const { return impl_->curve; }
const JointReference* Simulation::joint_reference() const { return impl_->joint_reference; }
const Poses& Simulation::link_poses() const { return impl_->world_poses; }
long long Simulation::ticks() const { return impl_->ticks; }
const TraceRow& Simulation::last_row() const { return impl_->row; }
const WorldQuery& Simulation::world_query() const { return impl_->world_query(); }
const WorldView& Simulation::world() const { return impl_->world; }
const Clearance& Simulation::clearance() const { return impl_->clearance_monitor.minimum(); }
const std::vector<Contact>& Simulation::contacts() const { return impl_->tick_contacts; }

}  // namespace vsnet
