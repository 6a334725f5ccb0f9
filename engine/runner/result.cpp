#include "vsnet/runner/result.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vsnet/runner/json_writer.h"

namespace vsnet {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::Reached: return "reached";
    case RunStatus::Timeout: return "timeout";
    case RunStatus::Collision: return "collision";
    case RunStatus::LimitViolation: return "limit_violation";
    case RunStatus::PlanningFailed: return "planning_failed";
    case RunStatus::ControllerFailed: return "controller_failed";
  }
  return "?";
}

bool RunResult::success() const {
  long long violations = 0;
  for (auto v : limit_violations) violations += v;
  return status == RunStatus::Reached && collision_free() && violations == 0;
}

int RunResult::exit_code() const {
  if (success()) return 0;
  return fault ? 3 : 1;
}

std::string RunResult::summary() const {
  if (status == RunStatus::PlanningFailed && timing.sim_s == 0.0) {
    // nothing moved: no errors, clearances or timings to speak of
    return scenario + " [" + variant + "]: " + to_string(status) + " — " + message;
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s [%s]: %s%s, t=%.3f s, pos err %.2f mm, ori err %.3f rad, min clearance %.1f mm (%s/%s), "
                "contacts %zu, cross-track max %.1f mm, controller %.1f us median, RTF %.1f",
                scenario.c_str(), variant.c_str(), to_string(status), success() ? " (success)" : "",
                std::isfinite(time_to_goal_s) ? time_to_goal_s : timing.sim_s,
                1e3 * final_position_error_m, final_orientation_error_rad, 1e3 * min_clearance_m,
                min_clearance_link.c_str(),
                min_clearance_obstacle.c_str(), contacts.size(), 1e3 * cross_track_max_m,
                timing.controller_us.median, timing.real_time_factor);
  std::string s = buf;
  // the event that ended the run, then what held the robot (result.json "why")
  std::string why_text = message;
  if (why.present && !why.summary.empty()) why_text += (why_text.empty() ? "" : "; ") + why.summary;
  if (!why_text.empty()) s += " — " + why_text;
  return s;
}

Percentiles percentiles(std::vector<double>& samples) {
  Percentiles p;
  if (samples.empty()) return p;
  // three order statistics, each in linear time: the values a full sort
  // would give at those ranks, at a fraction of its cost for a live result
  auto at = [&](double f) {
    const auto i = static_cast<std::size_t>(std::floor(f * static_cast<double>(samples.size() - 1)));
    std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(i), samples.end());
    return samples[i];
  };
  p.median = at(0.5);
  p.p99 = at(0.99);
  p.max = *std::max_element(samples.begin(), samples.end());
  return p;
}

const char* to_string(RobotMotion motion) {
  switch (motion) {
    case RobotMotion::Stopped: return "stopped";
    case RobotMotion::Moving: return "moving";
    case RobotMotion::Unreported: break;
  }
  return "unreported";
}

namespace {

// "replans": the net's own (ReplanConfig): how many gave a new plan, and
// every attempt.
void write_replans(JsonWriter& w, const std::vector<ReplanRecord>& replans) {
  long long count = 0;
  for (const ReplanRecord& r : replans) count += r.replanned;
  w.key("replans").begin_object();
  w.key("count").value(count);
  w.key("attempts").begin_array();
  for (const ReplanRecord& r : replans) {
    w.begin_object();
    w.key("t").value(r.t).key("task").value(r.task).key("reason").value(r.reason);
    w.key("replanned").value(r.replanned).key("message").value(r.message);
    w.end_object();
  }
  w.end_array();
  w.end_object();
}

// "moving_obstacles": only in scenes that have them, so static scenes'
// result.json stay as they were.
void write_dynamic(JsonWriter& w, const DynamicWorldResult& d) {
  w.key("moving_obstacles").begin_object();
  w.key("perception").begin_object();
  w.key("rate_hz").value(d.perception_rate_hz).key("latency_s").value(d.perception_latency_s);
  w.key("world_updates").value(d.world_updates);
  w.end_object();
  w.key("separation").begin_array();
  for (const SeparationRecord& s : d.separations) {
    w.begin_object();
    w.key("obstacle").value(s.obstacle).key("min_m").value(s.min_separation_m);
    w.key("t").value(s.t).key("link").value(s.link);
    w.end_object();
  }
  w.end_array();
  w.key("ssm").begin_object();
  w.key("violation_ticks").value(d.ssm_violation_ticks);
  w.key("min_margin_m").value(d.min_ssm_margin_m);
  w.key("slowed_s").value(d.slowed_s).key("stopped_s").value(d.stopped_s);
  w.key("violations").begin_array();
  for (const SsmViolationRecord& v : d.ssm_violations) {
    w.begin_object();
    w.key("t").value(v.t).key("obstacle").value(v.obstacle).key("link").value(v.link);
    w.key("separation_m").value(v.separation_m).key("protective_m").value(v.protective_m);
    w.key("duration_s").value(v.duration_s);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  write_replans(w, d.replans);
  w.end_object();
}

// "why": what held a run that did not succeed (diagnosis.h); a part that
// does not apply is null.
void write_why(JsonWriter& w, const WhyRecord& y) {
  w.key("why").begin_object();
  w.key("summary").value(y.summary).key("task").value(y.task);
  w.key("position").begin_object();
  w.key("error_m").value(y.position_error_m).key("tolerance_m").value(y.position_tolerance_m);
  w.key("within").value(y.position_within).end_object();
  w.key("orientation").begin_object();
  w.key("error_rad").value(y.orientation_error_rad).key("tolerance_rad").value(y.orientation_tolerance_rad);
  w.key("within").value(y.orientation_within).end_object();
  w.key("tool_speed_m_s").value(y.tool_speed_m_s).key("tool_angular_speed_rad_s").value(y.tool_angular_speed_rad_s);
  w.key("stalled").value(y.stalled);
  w.key("damper");
  if (y.damper.present) {
    w.begin_object().key("link").value(y.damper.link).key("obstacle").value(y.damper.obstacle);
    w.key("distance_m").value(y.damper.distance_m).key("cutoff_m").value(y.damper.cutoff_m).end_object();
  } else {
    w.null();
  }
  w.key("joint_limit");
  if (y.joint_limit.joint != 0) {
    w.begin_object().key("joint").value(y.joint_limit.joint).key("side").value(y.joint_limit.side);
    w.key("margin_rad").value(y.joint_limit.margin_rad).key("at_limit").value(y.joint_limit.at_limit).end_object();
  } else {
    w.null();
  }
  w.key("limit_violation");
  if (y.limit_violation.present) {
    const auto& v = y.limit_violation;
    w.begin_object().key("t").value(v.t).key("joint").value(v.joint).key("kind").value(v.kind);
    w.key("value").value(v.value).key("limit").value(v.limit).end_object();
  } else {
    w.null();
  }
  w.key("contact");
  if (y.contact.present) {
    const ContactRecord& c = y.contact.contact;
    w.begin_object().key("t").value(c.t).key("link").value(c.link).key("obstacle").value(c.obstacle);
    w.key("depth_m").value(c.depth_m).end_object();
  } else {
    w.null();
  }
  w.key("controller").begin_object();
  w.key("status").value(y.controller_status).key("reason").value(y.controller_reason).end_object();
  w.end_object();
}

}  // namespace

std::string to_json(const RunResult& r) {
  static const char* kStages[4] = {"planner", "trajectory", "guidance", "controller"};
  JsonWriter w;
  w.begin_object();
  w.key("schema").value("vsnet.result/1");
  w.key("scenario").value(r.scenario);
  w.key("variant").value(r.variant);
  w.key("status").value(to_string(r.status));
  w.key("success").value(r.success());
  w.key("collision_free").value(r.collision_free());
  w.key("message").value(r.message);
  if (r.why.present) write_why(w, r.why);  // only when the run did not succeed
  w.key("contacts").begin_array();
  for (const auto& c : r.contacts) {
    w.begin_object();
    w.key("t").value(c.t).key("link").value(c.link).key("obstacle").value(c.obstacle);
    w.key("depth_m").value(c.depth_m);
    if (c.robot != RobotMotion::Unreported) w.key("robot").value(to_string(c.robot));
    w.end_object();
  }
  w.end_array();
  w.key("min_clearance_m").value(r.min_clearance_m);
  w.key("min_clearance_link").value(r.min_clearance_link);
  w.key("min_clearance_obstacle").value(r.min_clearance_obstacle);
  w.key("time_to_goal_s").value(r.time_to_goal_s);
  w.key("final_position_error_m").value(r.final_position_error_m);
  w.key("final_orientation_error_rad").value(r.final_orientation_error_rad);
  w.key("cross_track_error_m").begin_object();
  w.key("max").value(r.cross_track_max_m).key("rms").value(r.cross_track_rms_m);
  w.end_object();
  w.key("limit_violations").begin_object();
  w.key("position").value(r.limit_violations[0]).key("velocity").value(r.limit_violations[1]);
  w.key("acceleration").value(r.limit_violations[2]).key("jerk").value(r.limit_violations[3]);
  w.end_object();
  w.key("joint_limit_margin_min_rad").value(r.joint_limit_margin_min_rad);
  w.key("path").begin_object();
  w.key("waypoints").value(r.path_waypoints).key("length_m").value(r.path_length_m);
  w.end_object();
  if (r.dynamic.present) write_dynamic(w, r.dynamic);
  auto percentile_object = [&](const char* name, const Percentiles& p) {
    w.key(name).begin_object();
    w.key("median").value(p.median).key("p99").value(p.p99).key("max").value(p.max);
    w.end_object();
  };
  w.key("timing").begin_object();
  w.key("edt_ms").value(r.timing.edt_ms).key("plan_ms").value(r.timing.plan_ms);
  w.key("trajectory_ms").value(r.timing.trajectory_ms);
  percentile_object("controller_us", r.timing.controller_us);
  percentile_object("step_us", r.timing.step_us);
  w.key("wall_s").value(r.timing.wall_s).key("sim_s").value(r.timing.sim_s);
  w.key("real_time_factor").value(r.timing.real_time_factor);
  w.key("trace_writer_cpu_ms").value(r.timing.trace_writer_cpu_ms);
  w.key("edt_cpu_ms").value(r.timing.edt_cpu_ms);
  w.end_object();
  w.key("plugins").begin_object();
  for (int i = 0; i < 4; ++i) {
    if (r.plugins[i].name.empty()) continue;
    w.key(kStages[i]).begin_object();
    w.key("name").value(r.plugins[i].name).key("version").value(r.plugins[i].version);
    w.end_object();
  }
  w.end_object();
  w.key("vsnet_version").value(VSNET_VERSION);
  w.end_object();
  return w.str();
}

}  // namespace vsnet
