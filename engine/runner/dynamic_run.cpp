#include "vsnet/runner/dynamic_run.h"

#include <algorithm>

namespace vsnet {

DynamicRun::DynamicRun(const Scenario& scenario, const RobotModel& model,
                       const Eigen::Isometry3d& base, const std::vector<Obstacle>& obstacles)
    : world_(scenario),
      limits_(model.limits()),
      model_(model),
      config_(scenario.ssm),
      dt_(scenario.sim.dt),
      truth_separation_(model, base, obstacles),
      net_separation_(model, base, obstacles) {
  params_.person_speed = config_.person_speed;
  params_.intrusion = config_.intrusion;
  params_.sensor_uncertainty = config_.sensor_uncertainty;
  params_.robot_uncertainty = config_.robot_uncertainty;
  params_.reaction_time = SsmParams::reaction_time_of(scenario.perception.rate_hz,
                                                      scenario.perception.latency_s, dt_);
  for (const Obstacle& o : obstacles) truth_.push_back({o.name, Eigen::Isometry3d::Identity()});
  open_episode_.assign(truth_separation_.entries().size(), -1);
}

std::vector<std::string> DynamicRun::moving_names() const {
  std::vector<std::string> names;
  for (int index : world_.moving()) names.push_back(truth_[static_cast<std::size_t>(index)].name);
  return names;
}

void DynamicRun::true_poses(double t, std::vector<Eigen::Isometry3d>& out) const {
  out.clear();
  for (int index : world_.moving()) out.push_back(world_.motion(index).pose_at(t));
}

void DynamicRun::move_truth(double t, SimWorld& sim, ClearanceMonitor& clearance) {
  for (int index : world_.moving()) {
    const Eigen::Isometry3d pose = world_.displacement(index, t);
    truth_[static_cast<std::size_t>(index)].pose = pose;
    sim.set_obstacle_pose(index, pose);
    clearance.set_obstacle_pose(index, pose);
  }
}

bool DynamicRun::sense(double t, std::vector<ObstaclePose>& view) { return world_.perceive(t, view); }

double DynamicRun::speed_scale(double t, const Poses& root_poses, const Eigen::VectorXd& dq,
                               const std::vector<ObstaclePose>& view,
                               const std::vector<ProximityQuery::ObstacleNearest>* nearest) {
  if (!config_.speed_scaling) return 1.0;
  if (nearest != nullptr) net_separation_.update(root_poses, dq, *nearest);
  else net_separation_.update(root_poses, dq, view);
  // the person may have come this much closer since the frame was taken
  const double age = t - world_.frame_time(t);
  const double separation = net_separation_.nearest().distance - params_.person_speed * age;
  // plan the stop with the time the arm would need at full speed: today's
  // joint speeds over the scale they run at (at most the velocity limits)
  Eigen::VectorXd full = dq / std::max(last_scale_, 0.1);
  for (Eigen::Index i = 0; i < full.size(); ++i)
    full[i] = std::clamp(full[i], -limits_[i].velocity, limits_[i].velocity);
  const double stop_full = std::max(stopping_time(limits_, dq), stopping_time(limits_, full));
  last_scale_ = ssm_speed_scale(params_, separation, stop_full, config_.robot_speed, config_.margin);
  return last_scale_;
}

void DynamicRun::monitor(double t, const Poses& root_poses, const Eigen::VectorXd& dq, double scale,
                         const std::vector<ProximityQuery::ObstacleNearest>& nearest,
                         DynamicWorldResult& out) {
  const auto& entries = truth_separation_.update(root_poses, dq, nearest);
  if (out.separations.size() != entries.size()) {
    out.separations.clear();
    for (const auto& e : entries) {
      SeparationRecord& rec = out.separations.emplace_back();
      rec.obstacle = truth_[static_cast<std::size_t>(e.obstacle)].name;
    }
  }
  if (scale < 1.0) out.slowed_s += dt_;
  if (scale <= 0.0) out.stopped_s += dt_;
  const bool moving = dq.cwiseAbs().maxCoeff() > kRobotMovingThreshold;
  const double stop_time = stopping_time(limits_, dq);
  bool violated = false;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const SeparationMonitor::Entry& e = entries[i];
    const std::string link = e.link >= 0 ? model_.links()[e.link].name : "";
    SeparationRecord& rec = out.separations[i];
    if (e.distance < rec.min_separation_m) rec = {rec.obstacle, e.distance, t, link};
    // contact with a stopped robot is allowed in this mode: S_p binds a moving one
    const double protective = params_.protective_distance(e.robot_speed, stop_time);
    if (moving) out.min_ssm_margin_m = std::min(out.min_ssm_margin_m, e.distance - protective);
    if (!moving || e.distance >= protective) {
      open_episode_[i] = -1;
      continue;
    }
    violated = true;
    if (open_episode_[i] >= 0) {
      SsmViolationRecord& v = out.ssm_violations[static_cast<std::size_t>(open_episode_[i])];
      v.duration_s += dt_;
      if (e.distance < v.separation_m) {
        v.separation_m = e.distance;
        v.protective_m = protective;
        v.link = link;
      }
    } else if (out.ssm_violations.size() < 1000) {
      open_episode_[i] = static_cast<int>(out.ssm_violations.size());
      out.ssm_violations.push_back({t, rec.obstacle, link, e.distance, protective, dt_});
    }
  }
  if (violated) ++out.ssm_violation_ticks;
}

}  // namespace vsnet
