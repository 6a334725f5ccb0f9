#include "joint_profile.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNullSegment = 1e-12;  // [rad] shorter segments are dropped
constexpr double kSamePoint = 1e-9;     // [m] tool samples nearer than this are merged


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

double DoubleS::jerk(double t) const {
  const double total = duration();
  if (length_ <= 0.0 || t < 0.0 || t > total) return 0.0;
  // the braking phase is the accelerating one backwards in time, negated:
  // its jerk is the accelerating phase's at the mirrored time
  const double u = t <= ta_ ? t : t >= ta_ + tv_ ? total - t : -1.0;
  if (u < 0.0) return 0.0;  // cruising
  if (u < tj_) return j_;
  if (u > ta_ - tj_) return -j_;
  return 0.0;
}

void DoubleS::boundaries(std::vector<double>& out) const {
  const double total = duration();
  for (const double b : {0.0, tj_, ta_ - tj_, ta_, ta_ + tv_, total - (ta_ - tj_), total - tj_, total})
    out.push_back(std::clamp(b, 0.0, total));
}

// ---------------------------------------------------------------------------
// TimedJointPath

double TimedJointPath::end() const {
  double end = 0.0;  // segments end in order; the last one ends last
  if (!segments_.empty()) end = segments_.back().t0 + segments_.back().profile.duration();
  return end;
}

void TimedJointPath::superpose(const std::vector<Segment>& segments, std::size_t count, double t,
                               Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq,
                               Eigen::VectorXd* jerk) {
  const auto begin = segments.begin(), last = segments.begin() + static_cast<std::ptrdiff_t>(count);
  const auto after = std::upper_bound(begin, last, t, [](double time, const Segment& seg) { return time < seg.t0; });
  const std::size_t k = after == begin ? 0 : static_cast<std::size_t>(after - begin) - 1;
  const Segment& seg = segments[k];
  double s = 0.0, ds = 0.0, dds = 0.0;
  seg.profile.evaluate(t - seg.t0, s, ds, dds);
  q = seg.from + s * seg.unit;
  dq = ds * seg.unit;
  ddq = dds * seg.unit;
  if (jerk != nullptr) *jerk = seg.profile.jerk(t - seg.t0) * seg.unit;
  for (std::size_t j = k; j-- > 0;) {  // earlier segments still moving: blended corners
    const Segment& prev = segments[j];
    if (prev.t0 + prev.profile.duration() <= t) break;
    prev.profile.evaluate(t - prev.t0, s, ds, dds);
    q += (s - prev.length) * prev.unit;
    dq += ds * prev.unit;
    ddq += dds * prev.unit;
    if (jerk != nullptr) *jerk += prev.profile.jerk(t - prev.t0) * prev.unit;
  }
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
// axis_reach

namespace {

// [m] the farthest point of a collision shape from its link's origin, the
// checker's containing capsule included (a cylinder's capsule reaches r
// past each end; a box's capsule stays within its full diagonal).
double shape_extent(const Shape& shape) {
  const double centre = shape.pose.translation().norm();
  switch (shape.type) {
    case Shape::Type::Sphere: return centre + shape.radius;
    case Shape::Type::Capsule:
    case Shape::Type::Cylinder: return centre + 0.5 * shape.length + shape.radius;
    case Shape::Type::Box: return centre + shape.size.norm();
  }
  return kInf;
}

}  // namespace

std::vector<double> axis_reach(const RobotModel& model) {
  const std::vector<Link>& links = model.links();
  std::vector<double> extent(links.size(), 0.0);
  for (std::size_t l = 0; l < links.size(); ++l)
    for (const Shape& shape : links[l].collision) extent[l] = std::max(extent[l], shape_extent(shape));
  std::vector<double> reach(model.dof(), 0.0);
  for (int i = 0; i < model.dof(); ++i) {
    const int joint_link = model.joint_links()[i];
    if (links[joint_link].prismatic) {
      reach[i] = kInf;
      continue;
    }
    for (std::size_t l = 0; l < links.size(); ++l) {
      // the chain from the joint's origin down to link l (when l is after it)
      double chain = 0.0;
      int k = static_cast<int>(l);
      for (; k >= 0 && k != joint_link; k = links[k].parent) chain += links[k].origin.translation().norm();
      if (k == joint_link) reach[i] = std::max(reach[i], chain + extent[l]);
    }
  }
  return reach;
}

// ---------------------------------------------------------------------------
// JointProfile

namespace {

constexpr double kLimitSlack = 1e-9;  // relative: rounding in the limit checks
// A corner's overlap (how long before the earlier segments end the next
// starts): the largest within the limits among the longest possible times
// kShrink^m, m < kLimitSteps (a joint that reverses at the corner adds both
// segments' accelerations: only a short overlap keeps its limit); then of
// that, the largest certified of kCertifyFractions.
constexpr double kShrink = 0.7;
constexpr int kLimitSteps = 24;  // down to 2e-4 of the longest
constexpr double kCertifyFractions[] = {1.0, 0.5, 0.25, 0.1};
// the chords of a blend are at most this fraction of the blend margin off the curve
constexpr double kChordBudget = 0.25;

constexpr ParamSpec kParams[] = {
    {.name = "limit_fraction", .type = ParamType::Number, .default_value = "0.8", .unit = "", .min = 0.01,
     .max = 1.0,
     .doc = "fraction of each joint's velocity, acceleration and jerk limits the timing uses (the rest is the "
            "controller's room to correct)"},
    {.name = "sample_dt", .type = ParamType::Number, .default_value = "0.01", .unit = "s", .min = 1e-4, .max = 1.0,
     .doc = "time between the tool curve's samples"},
    params::kWindow,
    {.name = "blend", .type = ParamType::Bool, .default_value = "true",
     .doc = "sweep through the path's corners where the blend is certified free (false: stop at every corner)"},
    {.name = "blend_margin", .type = ParamType::Number, .default_value = "0.005", .unit = "m", .min = 0.0,
     .max = 1.0, .doc = "clearance a corner blend must keep (the planner's edges are certified by the engine)"},
};

}  // namespace

JointProfile::JointProfile(const Params& params)
    : limit_fraction_(params.number("limit_fraction")),
      sample_dt_(params.number("sample_dt")),
      window_(params.number("window")),
      blend_(params.boolean("blend")),
      blend_margin_(params.number("blend_margin")) {}

double JointProfile::jerk_share(const Edge& in, const Edge& out) const {
  double share = 1.0;
  for (std::size_t i = 0; i < limits_.size(); ++i) {
    const double sum = in.j * std::abs(in.unit[i]) + out.j * std::abs(out.unit[i]);
    if (sum > 0.0) share = std::min(share, limits_[i].jerk / sum);
  }
  return share;
}

bool JointProfile::within_limits(const Segments& segments, std::size_t count, double from, double to) const {
  // the phase boundaries inside [from, to], sorted: between them the jerk is constant
  std::vector<double> times = {from, to}, local;
  for (std::size_t k = 0; k < count; ++k) {
    local.clear();
    segments[k].profile.boundaries(local);
    for (const double b : local)
      if (const double t = segments[k].t0 + b; t > from && t < to) times.push_back(t);
  }
  std::sort(times.begin(), times.end());
  Eigen::VectorXd q, dq, ddq, dq_b, ddq_b, q_r, dq_r, ddq_r, jerk;
  auto over = [](double value, double limit) { return !(std::abs(value) <= limit * (1.0 + kLimitSlack)); };
  TimedJointPath::superpose(segments, count, times.front(), q, dq, ddq, nullptr);
  for (std::size_t p = 0; p + 1 < times.size(); ++p) {
    const double a = times[p], b = times[p + 1];
    if (b <= a) continue;
    TimedJointPath::superpose(segments, count, b, q, dq_b, ddq_b, nullptr);
    TimedJointPath::superpose(segments, count, 0.5 * (a + b), q_r, dq_r, ddq_r, &jerk);
    for (std::size_t i = 0; i < limits_.size(); ++i) {
      if (over(jerk[i], limits_[i].jerk) || over(ddq[i], limits_[i].acceleration) ||
          over(ddq_b[i], limits_[i].acceleration) || over(dq[i], limits_[i].velocity) ||
          over(dq_b[i], limits_[i].velocity))
        return false;
      // the velocity peaks inside where the (linear) acceleration crosses zero
      if (ddq[i] * ddq_b[i] < 0.0) {
        TimedJointPath::superpose(segments, count, a + (b - a) * ddq[i] / (ddq[i] - ddq_b[i]), q_r, dq_r, ddq_r,
                                  nullptr);
        if (over(dq_r[i], limits_[i].velocity)) return false;
      }
    }
    dq = dq_b, ddq = ddq_b;
  }
  return true;
}

bool JointProfile::certified(const Segments& segments, std::size_t count, double from, double to,
                             const WorldQuery& world) const {
  // a chord of h seconds strays at most a_i h^2 / 8 in joint i, which moves
  // no capsule point more than sum_i a_i r_i h^2 / 8; doubled for the
  // self-collision pairs (both links may move)
  double spread = 0.0;
  for (std::size_t i = 0; i < limits_.size(); ++i) spread += limits_[i].acceleration * reach_[i];
  spread *= 2.0 / 8.0;
  if (!std::isfinite(spread) || blend_margin_ <= 0.0) return false;
  const double h_max = std::sqrt(kChordBudget * blend_margin_ / spread);
  const int chords = std::max(1, static_cast<int>(std::ceil((to - from) / h_max)));
  const double h = (to - from) / chords;
  Eigen::VectorXd qa, qb, dq, ddq;
  TimedJointPath::superpose(segments, count, from, qa, dq, ddq, nullptr);
  for (int c = 1; c <= chords; ++c) {
    TimedJointPath::superpose(segments, count, c == chords ? to : from + c * h, qb, dq, ddq, nullptr);
    if (!world.motion_free(qa, qb, blend_margin_ + spread * h * h)) return false;
    qa = qb;
  }
  return true;
}

void JointProfile::time_edges(const std::vector<Edge>& edges, const std::vector<char>& candidate,
                              const WorldQuery& world) {
  const std::size_t n = edges.size();
  // a blended corner's segments share the jerk limit (their jerks add up there)
  std::vector<double> jerk(n);
  for (std::size_t k = 0; k < n; ++k) {
    double share = 1.0;
    if (k > 0 && candidate[k - 1]) share = std::min(share, jerk_share(edges[k - 1], edges[k]));
    if (k + 1 < n && candidate[k]) share = std::min(share, jerk_share(edges[k], edges[k + 1]));
    jerk[k] = share * edges[k].j;
  }
  Segments segments;
  for (std::size_t k = 0; k < n; ++k) {
    const Edge& e = edges[k];
    segments.push_back({0.0, e.from, e.unit, DoubleS(e.length, e.v, e.a, jerk[k]), e.length});
  }
  overlaps_.assign(n - 1, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    // the earlier segments end in order: k - 1 last
    const double end = segments[k - 1].t0 + segments[k - 1].profile.duration();
    segments[k].t0 = end;
    if (!candidate[k - 1]) continue;
    // starts in order, and k ends after the others
    // the overlaps tried, longest first: from the longest possible, and
    // from the classic blend's (k - 1 braking while k accelerates)
    const double longest = std::min(segments[k].profile.duration(), end - segments[k - 1].t0);
    const double classic = std::min({segments[k - 1].profile.ramp(), segments[k].profile.ramp(), longest});
    std::vector<double> tries;
    for (double a = longest, b = classic; tries.size() < 2 * kLimitSteps; a *= kShrink, b *= kShrink)
      tries.push_back(a), tries.push_back(b);
    std::sort(tries.begin(), tries.end(), std::greater<>());
    auto admissible = [&](double o) {
      segments[k].t0 = end - o;
      return within_limits(segments, k + 1, end - o, end);
    };
    const auto found = std::find_if(tries.begin(), tries.end(), [&](double o) { return o > 0.0 && admissible(o); });
    segments[k].t0 = end;
    if (found == tries.end()) continue;
    const double overlap = *found;
    for (const double fraction : kCertifyFractions) {
      const double o = fraction * overlap;
      if (admissible(o) && certified(segments, k + 1, end - o, end, world)) {
        overlaps_[k - 1] = o;
        break;
      }
      segments[k].t0 = end;
    }
  }
  reference_.clear();
  for (TimedJointPath::Segment& segment : segments) reference_.add(std::move(segment));
}

PlanStatus JointProfile::build(const TrajectoryInput& input, TrajectoryOutput& out) {
  const std::vector<Eigen::VectorXd>& joints = input.path.joint_waypoints;
  const RobotModel& model = input.robot.model;
  if (joints.size() < 2) {
    out.reason = "joint_profile times a joint-space path (Path::joint_waypoints, e.g. from rrt_connect); "
                 "this path has tool waypoints only";
    return PlanStatus::InvalidInput;
  }
  limits_ = model.limits();
  for (int i = 0; i < model.dof(); ++i) {
    JointLimits& l = limits_[i];
    if (!(std::isfinite(l.velocity) && std::isfinite(l.acceleration) && std::isfinite(l.jerk) && l.velocity > 0 &&
          l.acceleration > 0 && l.jerk > 0)) {
      out.reason = "joint " + std::to_string(i + 1) + " has no finite positive velocity, acceleration and jerk limit";
      return PlanStatus::InvalidInput;
    }
    l.velocity *= limit_fraction_, l.acceleration *= limit_fraction_, l.jerk *= limit_fraction_;
  }
  reach_ = axis_reach(model);
  std::vector<Edge> edges;
  for (std::size_t k = 1; k < joints.size(); ++k) {
    const Eigen::VectorXd step = joints[k] - joints[k - 1];
    const double length = step.norm();
    if (length < kNullSegment) continue;
    Edge e{joints[k - 1], step / length, length, kInf, kInf, kInf};
    // the segment's scalar limits: the tightest joint along it
    for (int i = 0; i < model.dof(); ++i) {
      const double u = std::abs(e.unit[i]);
      if (u < kNullSegment) continue;
      e.v = std::min(e.v, limits_[i].velocity / u);
      e.a = std::min(e.a, limits_[i].acceleration / u);
      e.j = std::min(e.j, limits_[i].jerk / u);
    }
    edges.push_back(std::move(e));
  }
  if (edges.empty()) {  // start and goal coincide: a reference at rest
    reference_.clear();
    overlaps_.clear();
    reference_.add({0.0, joints.front(), Eigen::VectorXd::Zero(model.dof()), DoubleS(), 0.0});
  } else {
    // every corner tried, then again with the jerk shared only at the
    // corners that did blend (the others keep their segments' full jerk)
    std::vector<char> candidate(edges.size() - 1, blend_ ? 1 : 0);
    time_edges(edges, candidate, input.world.query);
    if (std::any_of(candidate.begin(), candidate.end(), [](char c) { return c != 0; })) {
      for (std::size_t c = 0; c < candidate.size(); ++c) candidate[c] = overlaps_[c] > 0.0;
      time_edges(edges, candidate, input.world.query);
    }
  }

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

VSNET_DEFINE_PLUGIN(JointProfile, "joint_profile", "1.1.0",
    "times a joint-space path within the velocity, acceleration and jerk limits (double-S per segment, "
    "corners blended by overlapping profiles where the blend is certified free); joint reference q(t) and "
    "the tool curve it traces", kParams)

}  // namespace vsnet::plugins
