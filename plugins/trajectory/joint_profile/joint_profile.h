#pragma once
// Trajectory "joint_profile": times a joint-space path (Path::joint_waypoints,
// e.g. from the rrt_connect planner) within the robot's velocity,
// acceleration and jerk limits times `limit_fraction`, and exposes the
// result as a JointReference over time q(t), dq/dt, d2q/dt2, plus the tool
// curve it traces (forward kinematics, sampled) for the guidance's progress,
// the plots and curve.csv.
//
// Each edge of the path is a straight joint segment, the motion every
// planner edge was certified on, so the timing must not leave it: the arm
// comes to rest at every corner and moves along each segment with the
// time-optimal rest-to-rest jerk-limited ("double S") profile of the
// segment's tightest joint (Biagiotti and Melchiorri, 2008, 3.4). Jerk is
// bounded, acceleration continuous; per segment it is time-optimal, and the
// corners cost a stop each (shortcut paths have few corners).

#include <vector>

#include "vsnet/plugin/plugin_api.h"

namespace vsnet::plugins {

/// The rest-to-rest jerk-limited profile of a distance `length` with scalar
/// limits: s(t) in [0, length] over [0, duration()].
class DoubleS {
 public:
  DoubleS() = default;
  /// length >= 0 and v, a, j > 0, all finite.
  DoubleS(double length, double v, double a, double j);
  double duration() const { return 2.0 * ta_ + tv_; }
  /// s [unit of length], ds/dt, d2s/dt2 at t (clamped to [0, duration()]).
  void evaluate(double t, double& s, double& ds, double& dds) const;
  double peak_velocity() const { return v_; }

 private:
  // the acceleration phase of peak speed v: jerk time tj, phase time ta, peak acceleration
  void phase(double v);
  void accelerating(double t, double& s, double& ds, double& dds) const;

  double length_ = 0.0, a_max_ = 1.0, j_ = 1.0;
  double v_ = 0.0, tj_ = 0.0, ta_ = 0.0, tv_ = 0.0, a_peak_ = 0.0;
};

/// The joint path's timing: segments one after another, each from rest to rest.
class TimedJointPath final : public JointReference {
 public:
  struct Segment {
    double t0 = 0.0;        // [s] start
    Eigen::VectorXd from;   // [rad]
    Eigen::VectorXd unit;   // direction, unit Euclidean norm (zero for a null segment)
    DoubleS profile;        // distance along `unit` [rad]
  };
  void clear() { segments_.clear(); }
  void add(Segment segment) { segments_.push_back(std::move(segment)); }
  const std::vector<Segment>& segments() const { return segments_; }

  Parameter parameter() const override { return Parameter::Time; }
  double end() const override;
  void evaluate(double t, Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq) const override;

 private:
  std::vector<Segment> segments_;
};

/// A polyline tool curve through sampled points, arc-length parametrised.
class SampledCurve final : public Curve {
 public:
  void assign(std::vector<Eigen::Vector3d> points, double window);
  double length() const override { return arc_.empty() ? 0.0 : arc_.back(); }
  Eigen::Vector3d position(double s) const override;
  Eigen::Vector3d tangent(double s) const override;
  Eigen::Vector3d second_derivative(double s) const override;
  double closest(const Eigen::Vector3d& p, double hint_s) const override;

 private:
  int segment_at(double s) const;  // the piece holding s; -1 for a curve of one point

  std::vector<Eigen::Vector3d> points_;
  std::vector<double> arc_;  // [m] arc length at each point
  double window_ = 0.1;      // [m] the warm-started search's half-width
};

class JointProfile : public Trajectory {
 public:
  explicit JointProfile(const Params& params);
  PlanStatus build(const TrajectoryInput& input, TrajectoryOutput& out) override;

 private:
  double limit_fraction_;  // of the velocity, acceleration and jerk limits
  double sample_dt_;       // [s] tool curve sampling
  double window_;          // [m] the curve's warm-started closest-point search
  TimedJointPath reference_;
  SampledCurve curve_;
};

}  // namespace vsnet::plugins
