#include "vsnet/geometry/distance.h"

#include <algorithm>
#include <cmath>

namespace vsnet {
namespace {

using Eigen::Vector3d;

// Fills the result from the two core witnesses: `p` on the capsule's segment,
// `q` on the other shape's surface (or core, with `q_radius` > 0). `gap` is
// the signed distance between the cores; a zero gap leaves the normal given.
DistanceResult from_cores(const Vector3d& p, double p_radius, const Vector3d& q, double q_radius,
                          const Vector3d& fallback_normal) {
  DistanceResult r;
  Vector3d diff = p - q;
  const double gap = diff.norm();
  // coincident cores: any direction separates equally well; keep the caller's
  r.normal = gap > 1e-15 ? Vector3d(diff / gap) : fallback_normal;
  r.distance = gap - p_radius - q_radius;
  r.point_a = p - p_radius * r.normal;
  r.point_b = q + q_radius * r.normal;
  return r;
}

Vector3d any_perpendicular(const Vector3d& d) {
  const Vector3d other = std::abs(d.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  const Vector3d n = d.cross(other);
  const double len = n.norm();
  return len > 0.0 ? Vector3d(n / len) : Vector3d::UnitZ();
}

double clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

}  // namespace

Capsule to_capsule(const Shape& shape, const Eigen::Isometry3d& parent) {
  const Eigen::Isometry3d pose = parent * shape.pose;
  Capsule c;
  c.radius = shape.radius;
  if (shape.type == Shape::Type::Capsule) {
    const Vector3d half_axis = pose.linear().col(2) * (0.5 * shape.length);
    c.a = pose.translation() - half_axis;
    c.b = pose.translation() + half_axis;
  } else {
    c.a = c.b = pose.translation();
    if (shape.type != Shape::Type::Sphere) c.radius = 0.0;
  }
  return c;
}

double segment_segment(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2,
                       const Vector3d& q2, double& s, double& t) {
  const Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-30;  // [m^2] a degenerate (point) segment
  if (a <= kTiny && e <= kTiny) {
    s = t = 0.0;
  } else if (a <= kTiny) {
    s = 0.0;
    t = clamp01(f / e);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      t = 0.0;
      s = clamp01(-c / a);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      if (denom > 1e-14 * a * e) {
        s = clamp01((b * f - c * e) / denom);
      } else {
        // within 1e-7 rad of parallel a e - b^2 cancels to noise, and taking
        // an end for s (right when exactly parallel: then every s on the
        // overlap is optimal) is up to |d1| sin(angle) too far. The same
        // quotient by Lagrange's identity has no cancellation: its terms are
        // cross products, accurate down to angles near the rounding of the
        // directions themselves; below 1e-12 rad the end is within 1e-12 |d1|.
        const Vector3d n = d1.cross(d2);
        const double n2 = n.squaredNorm();
        s = n2 > 1e-24 * a * e ? clamp01(n.dot(d2.cross(r)) / n2) : 0.0;
      }
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = clamp01(-c / a);
      } else if (t > 1.0) {
        t = 1.0;
        s = clamp01((b - c) / a);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).squaredNorm();
}

DistanceResult capsule_sphere(const Capsule& c, const Vector3d& centre, double radius) {
  const Vector3d d = c.b - c.a;
  const double dd = d.squaredNorm();
  const double t = dd > 1e-30 ? clamp01((centre - c.a).dot(d) / dd) : 0.0;
  return from_cores(c.a + t * d, c.radius, centre, radius, any_perpendicular(d));
}

DistanceResult capsule_capsule(const Capsule& c, const Capsule& d) {
  double s = 0.0, t = 0.0;
  segment_segment(c.a, c.b, d.a, d.b, s, t);
  const Vector3d dc = c.b - c.a, dd = d.b - d.a;
  Vector3d fallback = dc.cross(dd);
  fallback = fallback.norm() > 1e-15 ? Vector3d(fallback.normalized()) : any_perpendicular(dc);
  return from_cores(c.a + s * dc, c.radius, d.a + t * dd, d.radius, fallback);
}

namespace {

// The segment p0 + t d, t in [0, 1], in the box frame, against the box
// [-half, half]: the parameter that minimises its squared distance to the
// box. That distance, |x - clamp(x)|^2, is a convex C1 piecewise quadratic
// in t whose breakpoints are where a coordinate crosses a face plane; its
// derivative is piecewise linear, so the minimiser is found exactly.
double closest_box_parameter(const Vector3d& p0, const Vector3d& d, const Vector3d& half) {
  auto slope = [&](double t) {
    const Vector3d x = p0 + t * d;
    return (x - x.cwiseMax(-half).cwiseMin(half)).dot(d);  // half of dD/dt
  };
  const double g0 = slope(0.0), g1 = slope(1.0);
  if (g0 >= 0.0) return 0.0;
  if (g1 <= 0.0) return 1.0;
  double breaks[6];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    for (double face : {-half[i], half[i]}) {
      const double t = (face - p0[i]) / d[i];
      if (t > 0.0 && t < 1.0) breaks[n++] = t;
    }
  }
  // insertion sort of at most 6 (std::sort here draws GCC 12's false
  // -Warray-bounds from its 16-element insertion threshold)
  for (int k = 1; k < n; ++k)
    for (int j = k; j > 0 && breaks[j] < breaks[j - 1]; --j) std::swap(breaks[j], breaks[j - 1]);
  double lo = 0.0, g_lo = g0;
  double hi = 1.0, g_hi = g1;
  for (int k = 0; k < n; ++k) {
    const double g = slope(breaks[k]);
    if (g >= 0.0) {
      hi = breaks[k];
      g_hi = g;
      break;
    }
    lo = breaks[k];
    g_lo = g;
  }
  // the slope is linear on [lo, hi]
  const double t_star = g_hi > g_lo ? lo - g_lo * (hi - lo) / (g_hi - g_lo) : lo;
  return std::clamp(t_star, lo, hi);
}

// The same segment where it reaches into the box: the parameter that
// minimises the inner signed distance m(t) = max_i(|x_i(t)| - h_i), convex
// and piecewise linear, over the candidates where two of its six lines
// cross, the ends and `t_outside` (the minimiser of the outer distance).
// Sets `depth` to m there.
double deepest_box_parameter(const Vector3d& p0, const Vector3d& d, const Vector3d& half, double t_outside,
                             double& depth) {
  auto depth_value = [&](double t) {
    const Vector3d y = p0 + t * d;
    return (y.cwiseAbs() - half).maxCoeff();
  };
  double best_t = 0.0, best_m = depth_value(0.0);
  auto consider = [&](double t) {
    if (!(t >= 0.0 && t <= 1.0)) return;
    const double m = depth_value(t);
    if (m < best_m) {
      best_m = m;
      best_t = t;
    }
  };
  consider(1.0);
  consider(t_outside);
  // line (i, si): si * (p0_i + t d_i) - h_i
  for (int i = 0; i < 6; ++i) {
    const int ai = i / 2;
    const double si = (i % 2) ? 1.0 : -1.0;
    for (int j = i + 1; j < 6; ++j) {
      const int aj = j / 2;
      const double sj = (j % 2) ? 1.0 : -1.0;
      const double slope_diff = si * d[ai] - sj * d[aj];
      if (slope_diff == 0.0) continue;
      const double offset_diff = (sj * p0[aj] - half[aj]) - (si * p0[ai] - half[ai]);
      consider(offset_diff / slope_diff);
    }
  }
  depth = best_m;
  return best_t;
}

}  // namespace

DistanceResult capsule_box(const Capsule& c, const Eigen::Isometry3d& pose, const Vector3d& half) {
  const Eigen::Matrix3d& R = pose.linear();
  const Vector3d p0 = R.transpose() * (c.a - pose.translation());
  const Vector3d d = R.transpose() * (c.b - c.a);
  auto point = [&](double t) -> Vector3d { return p0 + t * d; };

  const double t_star = closest_box_parameter(p0, d, half);
  Vector3d x = point(t_star);
  Vector3d q = x.cwiseMax(-half).cwiseMin(half);
  const double gap2 = (x - q).squaredNorm();
  DistanceResult r;
  if (gap2 > 1e-24) {
    const double gap = std::sqrt(gap2);
    const Vector3d n_local = (x - q) / gap;
    r.distance = gap - c.radius;
    r.normal = R * n_local;
    r.point_b = pose * q;
    r.point_a = pose * x - c.radius * r.normal;
    return r;
  }

  double best_m = 0.0;
  x = point(deepest_box_parameter(p0, d, half, t_star, best_m));
  const Vector3d excess = x.cwiseAbs() - half;
  int k = 0;
  excess.maxCoeff(&k);
  const double sign = x[k] >= 0.0 ? 1.0 : -1.0;
  q = x;
  q[k] = sign * half[k];
  Vector3d n_local = Vector3d::Zero();
  n_local[k] = sign;
  r.distance = best_m - c.radius;
  r.normal = R * n_local;
  r.point_b = pose * q;
  r.point_a = pose * x - c.radius * r.normal;
  return r;
}

namespace {

// The capsule's core segment in the cylinder frame against the solid cylinder
// of `radius` and `half_length` along z: the parameter t in [0, 1] of the
// segment's point deepest in (or nearest to) it. The signed distance of a
// solid cylinder is convex, so its minimum along the segment is the root of
// a monotone derivative: a bracketed Illinois (regula falsi) iteration to
// 1e-13 in t.
double closest_cylinder_parameter(const Vector3d& p0, const Vector3d& d, double radius, double half_length) {
  // gradient of the cylinder's signed distance at x (continuous outside).
  // sqrt(x^2 + y^2), not hypot: every coordinate is far below 1e150 m (shape
  // sizes are capped at 100 m), so nothing overflows; what underflows is
  // below 1e-150 m, where the guards below take over
  auto gradient = [&](const Vector3d& x) -> Vector3d {
    const double rho = std::sqrt(x.x() * x.x() + x.y() * x.y());
    const Vector3d radial = rho > 0.0 ? Vector3d(x.x() / rho, x.y() / rho, 0.0) : Vector3d::Zero();
    const Vector3d axial(0.0, 0.0, x.z() >= 0.0 ? 1.0 : -1.0);
    const double dr = rho - radius, dz = std::abs(x.z()) - half_length;
    if (dr > 0.0 || dz > 0.0) {
      const double qr = std::max(dr, 0.0), qz = std::max(dz, 0.0);
      const double n = std::sqrt(qr * qr + qz * qz);
      if (!(n > 0.0)) return qr >= qz ? radial : axial;  // both below 1e-154 m: on the surface
      return (qr / n) * radial + (qz / n) * axial;
    }
    return dr > dz ? radial : axial;
  };
  auto slope = [&](double t) { return gradient(p0 + t * d).dot(d); };

  const double g0 = slope(0.0);
  if (g0 >= 0.0) return 0.0;
  const double g1 = slope(1.0);
  if (g1 <= 0.0) return 1.0;
  // Illinois: regula falsi that halves the stale end's value, superlinear
  // on the smooth (separated) branch and always bracketed. It crawls where
  // one side's slope is nearly flat (a capsule within 1e-9 rad of the axis
  // running past a rim: 2e-8 m too far after 100 steps), so every third
  // step bisects unless the bracket has halved since the last third: at most
  // 3 x 44 steps to 1e-13.
  double lo = 0.0, hi = 1.0, g_lo = g0, g_hi = g1;
  int side = 0;
  double t_star = 0.5, mark = 1.0;
  for (int it = 0; it < 200 && hi - lo > 1e-13; ++it) {
    double t = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
    if (it % 3 == 2) {
      if (hi - lo > 0.5 * mark) t = 0.5 * (lo + hi);
      mark = hi - lo;
    }
    if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
    const double g = slope(t);
    t_star = t;
    if (g == 0.0) break;
    if (g < 0.0) {
      lo = t;
      g_lo = g;
      if (side == -1) g_hi *= 0.5;
      side = -1;
    } else {
      hi = t;
      g_hi = g;
      if (side == 1) g_lo *= 0.5;
      side = 1;
    }
  }
  return t_star;
}

}  // namespace

double capsule_cylinder_side(const Capsule& c, const Vector3d& axis_a, const Vector3d& axis_b, double radius,
                             DistanceResult& result, bool& exact) {
  const Vector3d d1 = c.b - c.a, d2 = axis_b - axis_a;
  double s = 0.0, t = 0.0;
  const double gap2 = segment_segment(c.a, c.b, axis_a, axis_b, s, t);
  const double gap = std::sqrt(gap2);
  // t at an end: the nearest point of the enclosing capsule may be on a
  // hemisphere, outside the cylinder. Inside the radius: penetrating.
  exact = t > 0.0 && t < 1.0 && gap > radius;
  if (exact) {
    // segment_segment's parallel branch takes an end of the capsule's segment,
    // not the minimiser (up to |d1| * 1e-7 too far within 1e-7 rad of
    // parallel): those go to the iteration
    const double a = d1.squaredNorm(), e = d2.squaredNorm(), b = d1.dot(d2);
    exact = a <= 1e-30 || a * e - b * b > 1e-14 * a * e;
  }
  // t inside (0, 1): the core difference is normal to the axis, so the
  // enclosing capsule's nearest point is on the cylinder's side, and the
  // cylinder lies inside that capsule: both have this distance
  if (exact) result = from_cores(c.a + s * d1, c.radius, axis_a + t * d2, radius, Vector3d::UnitZ());
  return gap - c.radius - radius;
}

DistanceResult capsule_cylinder(const Capsule& c, const Eigen::Isometry3d& pose, double radius,
                                double half_length) {
  DistanceResult r;
  bool exact = false;
  const Vector3d half_axis = pose.linear().col(2) * half_length;
  capsule_cylinder_side(c, pose.translation() - half_axis, pose.translation() + half_axis, radius, r, exact);
  return exact ? r : capsule_cylinder_iterative(c, pose, radius, half_length);
}

DistanceResult capsule_cylinder_iterative(const Capsule& c, const Eigen::Isometry3d& pose, double radius,
                                          double half_length) {
  const Eigen::Matrix3d& R = pose.linear();
  const Vector3d p0 = R.transpose() * (c.a - pose.translation());
  const Vector3d d = R.transpose() * (c.b - c.a);
  const Vector3d x = p0 + closest_cylinder_parameter(p0, d, radius, half_length) * d;
  const double rho = std::sqrt(x.x() * x.x() + x.y() * x.y());
  const double dr = rho - radius, dz = std::abs(x.z()) - half_length;
  const double zsign = x.z() >= 0.0 ? 1.0 : -1.0;
  Vector3d q = x;
  double sdf = 0.0;
  Vector3d n_local;
  if (dr > 0.0 || dz > 0.0) {
    if (dr > 0.0) {
      q.x() *= radius / rho;
      q.y() *= radius / rho;
    }
    if (dz > 0.0) q.z() = zsign * half_length;
    sdf = (x - q).norm();
    n_local = sdf > 0.0 ? Vector3d((x - q) / sdf) : Vector3d::UnitZ();
  } else if (dr > dz) {
    sdf = dr;
    n_local = rho > 0.0 ? Vector3d(x.x() / rho, x.y() / rho, 0.0) : Vector3d::UnitX();
    q.head<2>() = n_local.head<2>() * radius;
  } else {
    sdf = dz;
    n_local = Vector3d(0.0, 0.0, zsign);
    q.z() = zsign * half_length;
  }
  DistanceResult r;
  r.distance = sdf - c.radius;
  r.normal = R * n_local;
  r.point_b = pose * q;
  r.point_a = pose * x - c.radius * r.normal;
  return r;
}

DistanceResult capsule_ground(const Capsule& c) {
  // the lower end is deepest; on a level segment any point is, take the middle
  Vector3d p = c.a.z() < c.b.z() ? c.a : (c.b.z() < c.a.z() ? c.b : Vector3d(0.5 * (c.a + c.b)));
  DistanceResult r;
  r.normal = Vector3d::UnitZ();
  r.distance = p.z() - c.radius;
  r.point_a = p - c.radius * r.normal;
  r.point_b = Vector3d(p.x(), p.y(), 0.0);
  return r;
}

DistanceResult capsule_shape(const Capsule& c, const Shape& s) {
  switch (s.type) {
    case Shape::Type::Sphere: return capsule_sphere(c, s.pose.translation(), s.radius);
    case Shape::Type::Capsule: return capsule_capsule(c, to_capsule(s, Eigen::Isometry3d::Identity()));
    case Shape::Type::Box: return capsule_box(c, s.pose, 0.5 * s.size);
    case Shape::Type::Cylinder: return capsule_cylinder(c, s.pose, s.radius, 0.5 * s.length);
  }
  return {};
}

Eigen::AlignedBox3d capsule_aabb(const Capsule& c) {
  const Vector3d r = Vector3d::Constant(c.radius);
  return Eigen::AlignedBox3d(c.a.cwiseMin(c.b) - r, c.a.cwiseMax(c.b) + r);
}

Eigen::AlignedBox3d world_aabb(const Shape& s) {
  const Vector3d centre = s.pose.translation();
  const Eigen::Matrix3d& R = s.pose.linear();
  Vector3d extent = Vector3d::Zero();
  switch (s.type) {
    case Shape::Type::Sphere: extent.setConstant(s.radius); break;
    case Shape::Type::Capsule:
      extent = (R.col(2) * (0.5 * s.length)).cwiseAbs() + Vector3d::Constant(s.radius);
      break;
    case Shape::Type::Box: extent = R.cwiseAbs() * (0.5 * s.size); break;
    case Shape::Type::Cylinder: {
      // the end discs bound it: a disc of radius r normal to unit a extends
      // r * sqrt(1 - a_i^2) along axis i
      const Vector3d axis = R.col(2);
      for (int i = 0; i < 3; ++i)
        extent[i] = std::abs(axis[i]) * 0.5 * s.length +
                    s.radius * std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i]));
      break;
    }
  }
  return Eigen::AlignedBox3d(centre - extent, centre + extent);
}

}  // namespace vsnet
