#include "polyline.h"

#include <algorithm>
#include <cmath>

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr ParamSpec kParams[] = {
    params::kWindow,
    params::kRelockDistance,
};

}  // namespace

bool PolylineCurve::assign(const std::vector<Eigen::Vector3d>& points) {
  points_.clear();
  s_.clear();
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) return false;
    if (!points_.empty() && (p - points_.back()).norm() < 1e-12) continue;
    s_.push_back(points_.empty() ? 0.0 : s_.back() + (p - points_.back()).norm());
    points_.push_back(p);
  }
  return !points_.empty();
}

std::size_t PolylineCurve::segment(double s) const {
  // first point with arc length > s, minus one: the segment starting at or before s
  auto it = std::upper_bound(s_.begin(), s_.end(), s);
  std::size_t i = it == s_.begin() ? 0 : static_cast<std::size_t>(it - s_.begin()) - 1;
  return std::min(i, s_.size() - 2);
}

Eigen::Vector3d PolylineCurve::position(double s) const {
  if (points_.size() < 2) return points_.empty() ? Eigen::Vector3d::Zero() : points_[0];
  s = std::clamp(s, 0.0, length());
  const std::size_t i = segment(s);
  const double t = (s - s_[i]) / (s_[i + 1] - s_[i]);
  return points_[i] + t * (points_[i + 1] - points_[i]);
}

Eigen::Vector3d PolylineCurve::tangent(double s) const {
  if (points_.size() < 2) return Eigen::Vector3d::Zero();
  const std::size_t i = segment(std::clamp(s, 0.0, length()));
  return (points_[i + 1] - points_[i]) / (s_[i + 1] - s_[i]);
}

Eigen::Vector3d PolylineCurve::second_derivative(double) const { return Eigen::Vector3d::Zero(); }

double PolylineCurve::project(std::size_t i, const Eigen::Vector3d& p, double lo, double hi,
                              double& d2) const {
  const Eigen::Vector3d& a = points_[i];
  const double seg = s_[i + 1] - s_[i];
  const Eigen::Vector3d u = (points_[i + 1] - a) / seg;
  const double s = std::clamp(s_[i] + (p - a).dot(u), std::max(lo, s_[i]), std::min(hi, s_[i + 1]));
  d2 = (a + (s - s_[i]) * u - p).squaredNorm();
  return s;
}

double PolylineCurve::closest(const Eigen::Vector3d& p, double hint_s) const {
  if (points_.size() < 2) return 0.0;
  auto best_in = [&](double lo, double hi, double& best_d2) {
    best_d2 = kInf;
    double best_s = lo;
    for (std::size_t i = segment(lo); i + 1 < points_.size() && s_[i] <= hi; ++i) {
      double d2;
      const double s = project(i, p, lo, hi, d2);
      if (d2 < best_d2) {  // strict: ties keep the earlier arc length
        best_d2 = d2;
        best_s = s;
      }
    }
    return best_s;
  };
  double global_d2;
  if (std::isnan(hint_s)) return best_in(0.0, length(), global_d2);

  // The window keeps the branch we are on where the path comes back close to
  // itself (a U-turn round an obstacle); the global search rescues a stale
  // hint, but only when it is clearly better, so noise cannot flip branches.
  const double hint = std::clamp(hint_s, 0.0, length());
  double window_d2;
  const double window_s = best_in(std::max(0.0, hint - window_), std::min(length(), hint + window_), window_d2);
  const double window_d = std::sqrt(window_d2);
  if (window_d <= relock_distance_) return window_s;  // no point can be closer by more
  const double global_s = best_in(0.0, length(), global_d2);
  return window_d - std::sqrt(global_d2) > relock_distance_ ? global_s : window_s;
}

Polyline::Polyline(const Params& params)
    : curve_(params.number("window"), params.number("relock_distance")) {}

PlanStatus Polyline::build(const TrajectoryInput& input, TrajectoryOutput& out) {
  return build_from_tool_waypoints(curve_, input, out);
}

VSNET_DEFINE_PLUGIN(Polyline, "polyline", "1.0.0",
    "arc-length polyline through the waypoints; exact closest point, windowed around the hint", kParams)

}  // namespace vsnet::plugins
