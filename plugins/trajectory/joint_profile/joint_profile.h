#pragma once
// Trajectory "joint_profile": times a joint-space path (Path::joint_waypoints,
// e.g. from the rrt_connect planner) within the robot's velocity,
// acceleration and jerk limits times `limit_fraction`, and exposes the
// result as a JointReference over time q(t), dq/dt, d2q/dt2, plus the tool
// curve it traces (forward kinematics, sampled) for the guidance's progress,
// the plots and curve.csv.
//
// Each edge of the path is a straight joint segment, the motion every
// planner edge was certified on. Each segment gets the time-optimal
// rest-to-rest jerk-limited ("double S") profile of its tightest joint
// (Biagiotti and Melchiorri, 2008, 3.4). Alone, that stops the arm at every
// corner. Corners are blended by overlapping the profiles in time
// (superposition, ibid. 4.4's idea for via points): segment k starts while
// the earlier ones still move, q(t) being the start plus the sum of every
// segment's displacement so far, so the arm sweeps through the corner
// without stopping, and a chain of short segments adds up their speeds.
// A sum of C2 profiles is C2 (acceleration continuous, jerk bounded).
//
// Segment k's start is chosen greedily, as early as it can be (at most its
// own duration before the previous segments end, never before segment
// k - 1 starts: starts and ends stay in order) among the longest overlap
// times kShrink^m for which, on the interval where it moves together with
// earlier segments,
//  - the summed velocity, acceleration and jerk of every joint stay within
//    the fraction of its limits (checked exactly: the jerk is piecewise
//    constant between the profiles' phase boundaries, the acceleration
//    piecewise linear, the velocity's extremes are at the boundaries or the
//    acceleration's zeros), and
//  - the curve, which leaves the certified edges there, is itself certified
//    by the world query's sound motion check at `blend_margin`: chords of
//    the curve at that margin raised by how far the curve can stray from
//    them (the acceleration bound gives |q_i - chord_i| <= a_i h^2 / 8 over
//    a chord of h seconds; no capsule point moves more than
//    sum_i |dq_i| r_i, r_i a bound on the distance of joint i's axis to the
//    capsules after it, and a self-collision pair comes closer by at most
//    twice that).
// Otherwise the overlap is 0: the arm stops at that corner, as the plain
// profile does. Where one segment moves alone, q(t) runs on the planner's
// edge. A later segment only changes q(t) after its own start, and its
// check covers everything it changes, so the whole curve is checked.
// The engine certifies the whole q(t) once more before it runs
// (planning/reference_check.h).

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
  /// The accelerating phase's duration, equal to the braking one's [s].
  double ramp() const { return ta_; }
  /// s [unit of length], ds/dt, d2s/dt2 at t (clamped to [0, duration()]).
  void evaluate(double t, double& s, double& ds, double& dds) const;
  /// d3s/dt3 at t inside a phase (at a phase boundary: either side's value).
  double jerk(double t) const;
  /// The phase boundaries in [0, duration()] (the jerk is constant between them).
  void boundaries(std::vector<double>& out) const;
  double peak_velocity() const { return v_; }

 private:
  // the acceleration phase of peak speed v: jerk time tj, phase time ta, peak acceleration
  void phase(double v);
  void accelerating(double t, double& s, double& ds, double& dds) const;

  double length_ = 0.0, a_max_ = 1.0, j_ = 1.0;
  double v_ = 0.0, tj_ = 0.0, ta_ = 0.0, tv_ = 0.0, a_peak_ = 0.0;
};

/// The joint path's timing: segments one after another, each from rest to
/// rest on its own, consecutive ones overlapping in time at blended corners.
class TimedJointPath final : public JointReference {
 public:
  struct Segment {
    double t0 = 0.0;        // [s] start
    Eigen::VectorXd from;   // [rad] the segment's first waypoint
    Eigen::VectorXd unit;   // direction, unit Euclidean norm (zero for a null segment)
    DoubleS profile;        // distance along `unit` [rad]
    double length = 0.0;    // [rad]
  };
  void clear() { segments_.clear(); }
  void add(Segment segment) { segments_.push_back(std::move(segment)); }
  const std::vector<Segment>& segments() const { return segments_; }

  Parameter parameter() const override { return Parameter::Time; }
  double end() const override;
  void evaluate(double t, Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq) const override {
    superpose(segments_, segments_.size(), t, q, dq, ddq, nullptr);
  }

  /// The first `count` of `segments` (starts and ends ascending) at t: the
  /// start of the latest segment begun by t plus its displacement, less
  /// what earlier segments still have to go (the walk back stops at the
  /// first one finished); `jerk` too when non-null.
  static void superpose(const std::vector<Segment>& segments, std::size_t count, double t, Eigen::VectorXd& q,
                        Eigen::VectorXd& dq, Eigen::VectorXd& ddq, Eigen::VectorXd* jerk);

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
  double window_ = 0.1;      // [m] the warm-started closest-point search's half-width
};

/// Per revolute joint, a bound [m] on the distance from its axis to every
/// point of the collision shapes it moves (as the whole-arm checker models
/// them: cylinders and boxes by capsules containing them): the chain of
/// joint origins after it plus the shape's extent (a point's distance to
/// the axis is at most its distance to the joint's origin, on the axis).
/// +inf for a prismatic joint (no blend is certified then).
std::vector<double> axis_reach(const RobotModel& model);

class JointProfile : public Trajectory {
 public:
  explicit JointProfile(const Params& params);
  PlanStatus build(const TrajectoryInput& input, TrajectoryOutput& out) override;

  /// What the last build() did at its corners: per corner between two
  /// segments, how long [s] the next segment starts before the earlier ones
  /// end (0: stopped there).
  const std::vector<double>& overlaps() const { return overlaps_; }

 private:
  struct Edge {
    Eigen::VectorXd from, unit;
    double length = 0.0, v = 0.0, a = 0.0, j = 0.0;  // the segment's scalar limits
  };
  using Segments = std::vector<TimedJointPath::Segment>;
  // The jerk factor (<= 1) that keeps two overlapping segments' summed
  // jerk within the limits, whatever their alignment.
  double jerk_share(const Edge& in, const Edge& out) const;
  // Times the edges: corner c blended with its largest admissible overlap
  // where `candidate[c]`, stopped otherwise; fills reference_ and overlaps_.
  void time_edges(const std::vector<Edge>& edges, const std::vector<char>& candidate, const WorldQuery& world);
  // Over [from, to], the first count segments (their starts set):
  // within the limits / certified free at blend_margin_.
  bool within_limits(const Segments& segments, std::size_t count, double from, double to) const;
  bool certified(const Segments& segments, std::size_t count, double from, double to, const WorldQuery& world) const;

  double limit_fraction_;  // of the velocity, acceleration and jerk limits
  double sample_dt_;       // [s] tool curve sampling
  double window_;          // [m] the curve's warm-started closest-point search
  bool blend_;             // blend corners at all
  double blend_margin_;    // [m] the margin a blend is certified at
  std::vector<JointLimits> limits_;  // the robot's, times limit_fraction_
  std::vector<double> reach_;        // axis_reach of the robot
  TimedJointPath reference_;
  SampledCurve curve_;
  std::vector<double> overlaps_;
};

}  // namespace vsnet::plugins
