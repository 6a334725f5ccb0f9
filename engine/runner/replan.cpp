#include "vsnet/runner/replan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "vsnet/geometry/distance.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/runner/simulation.h"
#include "vsnet/runner/world_query.h"

namespace vsnet {

ReplanStart replan_start(const Simulation& running, std::size_t running_first_task, const Scenario& edited,
                         AfterLastTask after_last) {
  std::size_t first = running_first_task + running.task_index();
  if (first >= edited.tasks.size() && after_last == AfterLastTask::RepeatLast && !edited.tasks.empty())
    first = edited.tasks.size() - 1;
  if (first >= edited.tasks.size())
    throw ReplanError("replan: every task is already reached (" + std::to_string(edited.tasks.size()) +
                      " of " + std::to_string(edited.tasks.size()) + ")");
  ReplanStart next;
  next.first_task = first;
  next.scenario = edited;
  next.scenario.tasks.assign(edited.tasks.begin() + static_cast<std::ptrdiff_t>(first), edited.tasks.end());
  const Eigen::VectorXd& q = running.state().q;
  const auto& limits = running.model().limits();
  next.scenario.robot.initial_q.resize(static_cast<std::size_t>(q.size()));
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const JointLimits& l = limits[static_cast<std::size_t>(i)];
    next.scenario.robot.initial_q[static_cast<std::size_t>(i)] = std::clamp(q[i], l.lower, l.upper);
  }
  return next;
}

std::string start_collision(const Simulation& fresh) {
  // the constructor measured the exact clearance of the start configuration
  const Clearance& c = fresh.clearance();
  if (c.distance > 0.0) return "";  // NaN is not free
  char depth[64];
  std::snprintf(depth, sizeof depth, "%.1f mm", -1000.0 * c.distance);
  return "replan: the start pose is in collision: " + c.link + " is inside " + c.obstacle + " by " + depth +
         " (move the obstacle away, or start again from initial_q)";
}

void check_replan_start(const Simulation& fresh) {
  const std::string why = start_collision(fresh);
  if (!why.empty()) throw ReplanError(why);
}

}  // namespace vsnet

// ---------------------------------------------------------------------------
// The net's own replans

namespace vsnet {

namespace {

constexpr double kCloser = 0.001;     // [m] "closer than now" beyond noise
constexpr double kSample = 0.01;      // [m] tool path samples
// [s] a timed joint reference's samples: their chords stray from it by at
// most a_i h^2 / 8 per joint (about 0.5 mm of capsule motion at the Panda's
// accelerations), well inside the trigger's margin
constexpr double kReferenceSample = 0.01;
constexpr double kHeldTravel = 0.01;  // [m] a tool moving less than this is held

std::string mm(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", 1000.0 * metres);
  return text;
}

// Squared distance from q to the joint-space segment a-b.
double segment_distance_sq(const Eigen::VectorXd& q, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + u * ab - q).squaredNorm();
}

}  // namespace

ReplanTrigger::ReplanTrigger(const ReplanConfig& config, const RobotModel& model, const Eigen::Isometry3d& base,
                             const std::vector<Obstacle>& obstacles, const std::vector<int>& moving)
    : config_(config), moving_(moving) {
  for (int index : moving_) shapes_at_start_.push_back(obstacles[static_cast<std::size_t>(index)]);
  seen_ = shapes_at_start_;
  arm_ = std::make_unique<ClearanceWorldQuery>(model, base, shapes_at_start_);
}

ReplanTrigger::~ReplanTrigger() = default;

void ReplanTrigger::see(const std::vector<ObstaclePose>& view) {
  for (std::size_t m = 0; m < moving_.size(); ++m) {
    const Eigen::Isometry3d& pose = view[static_cast<std::size_t>(moving_[m])].pose;
    for (std::size_t k = 0; k < seen_[m].shapes.size(); ++k)
      seen_[m].shapes[k].pose = pose * shapes_at_start_[m].shapes[k].pose;
    arm_->set_obstacle_pose(static_cast<int>(m), pose);
  }
}

void ReplanTrigger::follow(const JointReference* reference) {
  reference_ = reference;
  reference_samples_.clear();
  sampled_ = false;
}

const std::vector<Eigen::VectorXd>& ReplanTrigger::reference_samples() const {
  if (sampled_) return reference_samples_;
  sampled_ = true;
  reference_samples_.clear();
  if (reference_ == nullptr || reference_->parameter() != JointReference::Parameter::Time) return reference_samples_;
  Eigen::VectorXd qs, dq, ddq;
  const int n = std::max(1, static_cast<int>(std::ceil(reference_->end() / kReferenceSample)));
  reference_samples_.reserve(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    reference_->evaluate(reference_->end() * k / n, qs, dq, ddq);
    reference_samples_.push_back(qs);
  }
  reference_dt_ = reference_->end() / n;
  return reference_samples_;
}

std::string ReplanTrigger::blocked(const Path& path, const Curve* curve, double s_star,
                                   const Eigen::Vector3d& tool, const Eigen::VectorXd& q) const {
  if (!enabled()) return "";
  if (path.joint_waypoints.size() >= 2) {
    // what runs is the timed reference, which may leave the edges (blended corners)
    if (const auto& samples = reference_samples(); !samples.empty()) return joint_path_blocked(samples, q, reference_dt_);
    return joint_path_blocked(path.joint_waypoints, q, 0.0);
  }
  return curve != nullptr ? tool_path_blocked(*curve, s_star, tool) : "";
}

std::string ReplanTrigger::tool_path_blocked(const Curve& curve, double s_star, const Eigen::Vector3d& tool) const {
  const double length = curve.length();
  for (const Obstacle& o : seen_) {
    double now = std::numeric_limits<double>::infinity();
    for (const Shape& shape : o.shapes) now = std::min(now, capsule_shape({tool, tool, 0.0}, shape).distance);
    const double limit = std::min(config_.margin, now - kCloser);
    Eigen::Vector3d from = curve.position(s_star);
    for (double s = s_star; s < length;) {
      s = std::min(length, s + kSample);
      const Eigen::Vector3d to = curve.position(s);
      for (const Shape& shape : o.shapes) {
        const double d = capsule_shape({from, to, 0.0}, shape).distance;
        if (d < limit)
          return "blocked: the tool path comes within " + mm(d) + " of " + o.name + " at s = " +
                 mm(s) + " along it (margin " + mm(config_.margin) + ")";
      }
      from = to;
    }
  }
  return "";
}

std::string ReplanTrigger::joint_path_blocked(const std::vector<Eigen::VectorXd>& joints, const Eigen::VectorXd& q,
                                              double sample_dt) const {
  // where on the path the robot is: the edge nearest to q
  std::size_t edge = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < joints.size(); ++i) {
    const double d = segment_distance_sq(q, joints[i], joints[i + 1]);
    if (d < best) best = d, edge = i;
  }
  const double now = arm_->clearance(q);
  const double margin = std::min(config_.margin, now - kCloser);
  Eigen::VectorXd from = q;
  for (std::size_t i = edge + 1; i < joints.size(); ++i) {
    if (!arm_->motion_free(from, joints[i], margin)) {
      char where[64];
      if (sample_dt > 0.0)
        std::snprintf(where, sizeof(where), "joint path (its timed reference) by t = %.2f s",
                      sample_dt * static_cast<double>(i));
      else
        std::snprintf(where, sizeof(where), "joint path edge %zu", i);
      return "blocked: " + std::string(where) + " is not free by " + mm(config_.margin) +
             " of the moving obstacles (nearest " + arm_->closest_pair(joints[i]) + ")";
    }
    from = joints[i];
  }
  return "";
}

std::string ReplanTrigger::held(double t, const Eigen::Vector3d& tool, double goal_distance, double speed_scale) {
  if (!enabled() || config_.hold_time <= 0.0) return "";
  // the clock runs only while the arm could move and is not near its goal
  if ((tool - anchor_).norm() > kHeldTravel || goal_distance < kHeldTravel || speed_scale < 1.0) {
    anchor_ = tool;
    anchor_t_ = t;
    return "";
  }
  if (t - anchor_t_ < config_.hold_time) return "";
  char text[128];
  std::snprintf(text, sizeof text, "held: the tool moved less than 10 mm in %.2f s, %.0f mm from the goal",
                t - anchor_t_, 1000.0 * goal_distance);
  return text;
}

bool ReplanTrigger::may_replan(double t) const {
  return enabled() && replans_ < config_.max_replans && t - last_replan_ >= config_.min_interval;
}

void ReplanTrigger::replanning(double t) {
  ++replans_;
  last_replan_ = t;
  anchor_t_ = t;
}

}  // namespace vsnet
