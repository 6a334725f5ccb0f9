#include "joint_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNullSegment = 1e-12;  // [rad] shorter segments are dropped
constexpr double kSamePoint = 1e-9;     // [m] tool samples nearer than this are merged

constexpr ParamSpec kParams[] = {
    {.name = "limit_fraction", .type = ParamType::Number, .default_value = "0.8", .unit = "", .min = 0.01,
     .max = 1.0,
     .doc = "fraction of each joint's velocity, acceleration and jerk limits the timing uses (the rest is the "
            "controller's room to correct)"},
    {.name = "sample_dt", .type = ParamType::Number, .default_value = "0.01", .unit = "s", .min = 1e-4, .max = 1.0,
     .doc = "time between the tool curve's samples"},
    params::kWindow,
};

}  // namespace

// ---------------------------------------------------------------------------
// DoubleS

DoubleS::DoubleS(double length, double v, double a, double j) : length_(length), a_max_(a), j_(j) {
  if (length <= 0.0) return;  // at rest: everything 0
  phase(v);
  if (v * ta_ <= length) {  // the top speed is reached: cruise the rest
    tv_ = (length - v * ta_) / v;
    return;
  }
  // too short for the top speed: the peak speed whose accelerating and
  // braking phases alone cover the length (their distance grows with it)
  double lo = 0.0, hi = v;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    phase(mid);
    (mid * ta_ < length ? lo : hi) = mid;
  }
  phase(hi);
  tv_ = std::max(0.0, (length - v_ * ta_) / v_);
}

void DoubleS::phase(double v) {
  v_ = v;
  if (v * j_ < a_max_ * a_max_) {  // the acceleration limit is not reached
    tj_ = std::sqrt(v / j_);
    ta_ = 2.0 * tj_;
    a_peak_ = j_ * tj_;
  } else {
    tj_ = a_max_ / j_;
    ta_ = tj_ + v / a_max_;
    a_peak_ = a_max_;
  }
}

void DoubleS::accelerating(double t, double& s, double& ds, double& dds) const {
  if (t <= tj_) {  // jerk +j
    s = j_ * t * t * t / 6.0, ds = 0.5 * j_ * t * t, dds = j_ * t;
  } else if (t <= ta_ - tj_) {  // constant acceleration
    const double tau = t - tj_, v1 = 0.5 * j_ * tj_ * tj_;
    s = j_ * tj_ * tj_ * tj_ / 6.0 + v1 * tau + 0.5 * a_peak_ * tau * tau;
    ds = v1 + a_peak_ * tau, dds = a_peak_;
  } else {  // jerk -j, mirrored about the phase's middle
    const double tau = ta_ - t;
    s = 0.5 * v_ * ta_ - v_ * tau + j_ * tau * tau * tau / 6.0;
    ds = v_ - 0.5 * j_ * tau * tau, dds = j_ * tau;
  }
}

void DoubleS::evaluate(double t, double& s, double& ds, double& dds) const {
  const double total = duration();
  if (length_ <= 0.0 || t >= total) {
    s = std::max(length_, 0.0), ds = 0.0, dds = 0.0;
    return;
  }
  t = std::max(t, 0.0);
  if (t <= ta_) {
    accelerating(t, s, ds, dds);
  } else if (t <= ta_ + tv_) {
    s = 0.5 * v_ * ta_ + v_ * (t - ta_), ds = v_, dds = 0.0;
  } else {  // braking: the accelerating phase backwards in time
    accelerating(total - t, s, ds, dds);
    s = length_ - s, dds = -dds;
  }
  s = std::clamp(s, 0.0, length_);
}

// ---------------------------------------------------------------------------
// TimedJointPath

double TimedJointPath::end() const {
  return segments_.empty() ? 0.0 : segments_.back().t0 + segments_.back().profile.duration();
}

void TimedJointPath::evaluate(double t, Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq) const {
  const auto after = std::upper_bound(segments_.begin(), segments_.end(), t,
                                      [](double time, const Segment& seg) { return time < seg.t0; });
  const Segment& seg = after == segments_.begin() ? segments_.front() : *(after - 1);
  double s = 0.0, ds = 0.0, dds = 0.0;
  seg.profile.evaluate(t - seg.t0, s, ds, dds);
  q = seg.from + s * seg.unit;
  dq = ds * seg.unit;
  ddq = dds * seg.unit;
}

// ---------------------------------------------------------------------------
// SampledCurve

void SampledCurve::assign(std::vector<Eigen::Vector3d> points, double window) {
  points_.clear();
  arc_.clear();
  window_ = window;
  for (const Eigen::Vector3d& p : points) {
    if (!points_.empty() && (p - points_.back()).norm() < kSamePoint) continue;
    arc_.push_back(points_.empty() ? 0.0 : arc_.back() + (p - points_.back()).norm());
    points_.push_back(p);
  }
}

int SampledCurve::segment_at(double s) const {
  if (points_.size() < 2) return -1;
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
  const int i = static_cast<int>(it - arc_.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(points_.size()) - 2);
}

Eigen::Vector3d SampledCurve::position(double s) const {
  const int i = segment_at(s);
  if (i < 0) return points_.empty() ? Eigen::Vector3d::Zero() : points_.front();
  const double piece = arc_[i + 1] - arc_[i];
  const double u = std::clamp((s - arc_[i]) / piece, 0.0, 1.0);
  return points_[i] + u * (points_[i + 1] - points_[i]);
}

Eigen::Vector3d SampledCurve::tangent(double s) const {
  const int i = segment_at(s);
  if (i < 0) return Eigen::Vector3d::UnitX();  // a curve of one point has no direction
  return (points_[i + 1] - points_[i]).normalized();
}

// A polyline: straight pieces (the samples are sample_dt apart, so the
// corners are small).
Eigen::Vector3d SampledCurve::second_derivative(double) const { return Eigen::Vector3d::Zero(); }

double SampledCurve::closest(const Eigen::Vector3d& p, double hint_s) const {
  if (points_.size() < 2) return 0.0;
  const bool warm = std::isfinite(hint_s);
  const int first = warm ? segment_at(hint_s - window_) : 0;
  const int last = warm ? segment_at(hint_s + window_) : static_cast<int>(points_.size()) - 2;
  double best_s = 0.0, best_d2 = kInf;
  for (int i = first; i <= last; ++i) {
    const Eigen::Vector3d d = points_[i + 1] - points_[i];
    const double u = std::clamp((p - points_[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    const double d2 = (points_[i] + u * d - p).squaredNorm();
    if (d2 < best_d2) best_d2 = d2, best_s = arc_[i] + u * (arc_[i + 1] - arc_[i]);
  }
  return best_s;
}

// ---------------------------------------------------------------------------
// JointProfile

JointProfile::JointProfile(const Params& params)
    : limit_fraction_(params.number("limit_fraction")),
      sample_dt_(params.number("sample_dt")),
      window_(params.number("window")) {}

PlanStatus JointProfile::build(const TrajectoryInput& input, TrajectoryOutput& out) {
  const std::vector<Eigen::VectorXd>& joints = input.path.joint_waypoints;
  const RobotModel& model = input.robot.model;
  if (joints.size() < 2) {
    out.reason = "joint_profile times a joint-space path (Path::joint_waypoints, e.g. from rrt_connect); "
                 "this path has tool waypoints only";
    return PlanStatus::InvalidInput;
  }
  const std::vector<JointLimits>& limits = model.limits();
  for (int i = 0; i < model.dof(); ++i) {
    const JointLimits& l = limits[i];
    if (!(std::isfinite(l.velocity) && std::isfinite(l.acceleration) && std::isfinite(l.jerk) && l.velocity > 0 &&
          l.acceleration > 0 && l.jerk > 0)) {
      out.reason = "joint " + std::to_string(i + 1) + " has no finite positive velocity, acceleration and jerk limit";
      return PlanStatus::InvalidInput;
    }
  }
  reference_.clear();
  double t = 0.0;
  for (std::size_t k = 1; k < joints.size(); ++k) {
    const Eigen::VectorXd step = joints[k] - joints[k - 1];
    const double length = step.norm();
    if (length < kNullSegment) continue;
    const Eigen::VectorXd unit = step / length;
    // the segment's scalar limits: the tightest joint along it
    double v = kInf, a = kInf, j = kInf;
    for (int i = 0; i < model.dof(); ++i) {
      const double u = std::abs(unit[i]);
      if (u < kNullSegment) continue;
      v = std::min(v, limit_fraction_ * limits[i].velocity / u);
      a = std::min(a, limit_fraction_ * limits[i].acceleration / u);
      j = std::min(j, limit_fraction_ * limits[i].jerk / u);
    }
    reference_.add({t, joints[k - 1], unit, DoubleS(length, v, a, j)});
    t += reference_.segments().back().profile.duration();
  }
  if (reference_.segments().empty())  // start and goal coincide: a reference at rest
    reference_.add({0.0, joints.front(), Eigen::VectorXd::Zero(model.dof()), DoubleS()});

  // the tool curve it traces, for progress, plots and curve.csv
  std::vector<Eigen::Vector3d> points;
  const double end = reference_.end();
  const int samples = static_cast<int>(std::ceil(end / sample_dt_)) + 1;
  Poses poses;
  Eigen::VectorXd q, dq, ddq;
  for (int k = 0; k <= samples; ++k) {
    reference_.evaluate(std::min(end, k * sample_dt_), q, dq, ddq);
    model.forward_kinematics(q, poses);
    points.push_back((input.robot.base * model.frame_pose(poses, input.robot.tool)).translation());
  }
  curve_.assign(std::move(points), window_);
  out.curve = &curve_;
  out.joint_reference = &reference_;
  return PlanStatus::Ok;
}

VSNET_DEFINE_PLUGIN(JointProfile, "joint_profile", "1.0.0",
    "times a joint-space path within the velocity, acceleration and jerk limits (rest-to-rest double-S per "
    "segment); joint reference q(t) and the tool curve it traces", kParams)

}  // namespace vsnet::plugins
