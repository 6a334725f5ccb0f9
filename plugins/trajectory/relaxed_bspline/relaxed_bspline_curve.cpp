#include "relaxed_bspline_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// 5-point Gauss-Legendre on [-1, 1]: exact for degree 9, and the speed of a
// cubic (the root of a quartic) is smooth enough on a quarter segment that
// one rule per piece gives ~1e-12 relative arc length.
constexpr double kGaussX[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                               0.9061798459386640};
constexpr double kGaussW[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                               0.2369268850561891, 0.2369268850561891};

// Spacing of the three starting estimates of the quadratic minimisation [m]:
// close enough that D is near-quadratic between them once warm-started.
constexpr double kQuadSpacing = 1e-3;
constexpr int kQuadIterations = 3;  // thesis 4.2.3.2: every estimate can be replaced once
constexpr int kMaxNewton = 12;
constexpr double kNewtonTolerance = 1e-12;  // [1] step in U
constexpr int kSamplesPerSegment = 16;     // global search and fallback

// The index of the largest of three values, exactly as
// d0 >= d1 ? (d0 >= d2 ? 0 : 2) : (d1 >= d2 ? 1 : 2) (ties included), and of
// the smallest, as integer arithmetic on the comparisons: the nested
// ternaries compile to branches on the D values, measured slower in the warm
// query (the quadratic minimisation picks its estimate to drop with these).
inline int worst_of(const double d[3]) {
  const int c01 = d[0] >= d[1], c02 = d[0] >= d[2], c12 = d[1] >= d[2];
  return c01 * (2 - 2 * c02) + (1 - c01) * (2 - c12);
}
inline int best_of(const double d[3]) {  // d0 <= d1 ? (d0 <= d2 ? 0 : 2) : (d1 <= d2 ? 1 : 2)
  const int c01 = d[0] <= d[1], c02 = d[0] <= d[2], c12 = d[1] <= d[2];
  return c01 * (2 - 2 * c02) + (1 - c01) * (2 - c12);
}

}  // namespace

bool RelaxedBSplineCurve::assign(const std::vector<Eigen::Vector3d>& control_points) {
  control_.clear();
  junctions_.clear();
  segments_.clear();
  knot_s_.clear();
  knot_speed_.clear();
  pieces_.clear();
  bucket_.clear();
  length_ = 0.0;
  for (const Eigen::Vector3d& b : control_points) {
    if (!b.allFinite()) {
      control_.clear();
      return false;
    }
    // a repeated point would make a segment of zero speed: no arc-length parameter there
    if (!control_.empty() && (b - control_.back()).norm() < 1e-12) continue;
    control_.push_back(b);
  }
  if (control_.empty()) return false;

  const std::size_t n = control_.size() - 1;
  if (n == 0) {  // one point: a curve of zero length that stays there
    junctions_ = control_;
    knot_s_ = {0.0};
    knot_speed_ = {0.0};
    return true;
  }
  junctions_.resize(n + 1);
  junctions_[0] = control_[0];
  junctions_[n] = control_[n];
  for (std::size_t i = 1; i < n; ++i)
    junctions_[i] = (control_[i - 1] + 4.0 * control_[i] + control_[i + 1]) / 6.0;

  segments_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Bezier control points of segment i: S_i, the two third-points of leg B_i B_{i+1}, S_{i+1}
    const Eigen::Vector3d& p0 = junctions_[i];
    const Eigen::Vector3d p1 = (2.0 * control_[i] + control_[i + 1]) / 3.0;
    const Eigen::Vector3d p2 = (control_[i] + 2.0 * control_[i + 1]) / 3.0;
    const Eigen::Vector3d& p3 = junctions_[i + 1];
    Segment& g = segments_[i];
    g.a = p0;
    g.b = 3.0 * (p1 - p0);
    g.c = 3.0 * (p0 - 2.0 * p1 + p2);
    g.d = p3 - p0 + 3.0 * (p1 - p2);
    // dC/dt = b + 2 c t + 3 d t^2, squared
    g.q[0] = g.b.dot(g.b);
    g.q[1] = 4.0 * g.b.dot(g.c);
    g.q[2] = 4.0 * g.c.dot(g.c) + 6.0 * g.b.dot(g.d);
    g.q[3] = 12.0 * g.c.dot(g.d);
    g.q[4] = 9.0 * g.d.dot(g.d);
  }

  const int m = std::max(1, options_.subdivisions);
  const double h = 1.0 / m;
  const std::size_t knots = n * static_cast<std::size_t>(m) + 1;
  knot_s_.resize(knots);
  knot_speed_.resize(knots);
  knot_s_[0] = 0.0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j, ++k) {
      const double t0 = j * h;
      const double t1 = j + 1 == m ? 1.0 : (j + 1) * h;
      knot_speed_[k] = speed(i, t0);
      knot_s_[k + 1] = knot_s_[k] + arc(i, t0, t1);
    }
  }
  knot_speed_[k] = speed(n - 1, 1.0);
  length_ = knot_s_.back();
  // The farthest Bezier control point of local [t0, t1] of segment i from `centre`:
  // the piece lies in their convex hull, so in this ball (much tighter than an
  // arc length where the curve is nearly straight).
  auto hull_radius = [&](std::size_t i, double t0, double t1, const Eigen::Vector3d& centre) {
    const Segment& g = segments_[i];
    const double w = t1 - t0;
    const Eigen::Vector3d a = g.a + t0 * (g.b + t0 * (g.c + t0 * g.d));  // the piece in power basis
    const Eigen::Vector3d b = w * (g.b + t0 * (2.0 * g.c + 3.0 * t0 * g.d));
    const Eigen::Vector3d c = (w * w) * (g.c + 3.0 * t0 * g.d);
    const Eigen::Vector3d d = (w * w * w) * g.d;
    // times 1/3, not divided by 3: six divisions were a fifth of the build;
    // the last-bit difference is far inside `pad`
    constexpr double kThird = 1.0 / 3.0;
    const Eigen::Vector3d q1 = a + kThird * b, q2 = a + (2.0 * kThird) * b + kThird * c, q3 = a + b + c + d;
    // one square root of the largest squared distance: the same value (sqrt is
    // monotone and correctly rounded), a quarter of the square roots
    return std::sqrt(std::max({(a - centre).squaredNorm(), (q1 - centre).squaredNorm(),
                               (q2 - centre).squaredNorm(), (q3 - centre).squaredNorm()}));
  };
  // both radii are upper bounds; the margins cover rounding in the centre and the hull
  auto pad = [](double r) { return r * (1.0 + 1e-12) + 1e-15; };
  for (std::size_t i = 0; i < n; ++i) {
    const double s0 = knot_s_[i * m], s1 = knot_s_[(i + 1) * m];
    const double mid = knot_s_[i * m + m / 2];  // exact when subdivisions is even
    segments_[i].centre = point_at_u(static_cast<double>(i) + 0.5);
    const double arc_radius = m % 2 == 0 ? std::max(mid - s0, s1 - mid) : s1 - s0;
    segments_[i].radius = pad(std::min(arc_radius, hull_radius(i, 0.0, 1.0, segments_[i].centre)));
  }
  pieces_.resize(knots - 1);
  // local t of each piece start, as s_of_u had it (k % m / m): one division per jj
  double t0_of[64];
  const bool t0_table = m <= 64;
  if (t0_table)
    for (int jj = 0; jj < m; ++jj) t0_of[jj] = static_cast<double>(jj) / m;
  for (std::size_t i = 0, j = 0; i < n; ++i) {
    const Segment& g = segments_[i];
    // |C''| at the piece ends (for the convexity balls, see Piece::convex2):
    // C'' is affine in t, so on a piece its norm peaks at an end
    double acc_lo = (2.0 * g.c).norm();
    for (std::size_t jj = 0; jj < static_cast<std::size_t>(m); ++jj, ++j) {
      Piece& pc = pieces_[j];
      pc.seg = static_cast<std::uint32_t>(i);
      pc.t0 = t0_table ? t0_of[jj] : static_cast<double>(jj) / m;
      const double tc = (static_cast<double>(j) + 0.5) * h - static_cast<double>(i);  // as point_at_u
      pc.centre = g.a + tc * (g.b + tc * (g.c + tc * g.d));
      const double t0 = static_cast<double>(jj) * h;
      const double t1 = jj + 1 == static_cast<std::size_t>(m) ? 1.0 : t0 + h;
      pc.radius = pad(std::min(knot_s_[j + 1] - knot_s_[j], hull_radius(i, t0, t1, pc.centre)));
      // |C'| >= the smaller end speed - a_max * half-width (the knot speeds;
      // at a join the next segment's, equal to rounding since C is C1)
      const double acc_hi = (2.0 * g.c + 6.0 * t1 * g.d).norm();
      const double a_max = pad(std::max(acc_lo, acc_hi));
      acc_lo = acc_hi;
      const double v_lo = std::max(0.0, std::min(knot_speed_[j], knot_speed_[j + 1]) * (1.0 - 1e-12) -
                                             a_max * 0.5 * (t1 - t0));
      // convex where |p - centre| a_max < v_lo^2 - radius a_max =: w, i.e. where
      // |p - centre|^2 a_max^2 < w^2 with w > 0 (no division, no square root);
      // the factor is a margin for rounding in the query's distance and here
      const double w = (v_lo * v_lo - pc.radius * a_max) * (1.0 - 1e-9);
      pc.convex_a2 = a_max * a_max;
      pc.convex_w2 = w > 0.0 ? w * w : -1.0;
    }
  }

  // bucket b holds the knot interval containing s = b * L / B: an O(1) start for U(s)
  const std::size_t intervals = knots - 1;
  bucket_.resize(intervals + 1);
  bucket_scale_ = length_ > 0.0 ? static_cast<double>(intervals) / length_ : 0.0;
  std::size_t interval = 0;
  for (std::size_t b = 0; b <= intervals; ++b) {
    const double s = static_cast<double>(b) / bucket_scale_;
    while (interval + 1 < intervals && knot_s_[interval + 1] <= s) ++interval;
    bucket_[b] = static_cast<std::uint32_t>(interval);
  }
  return true;
}

double RelaxedBSplineCurve::quad_spacing(std::size_t k) const {
  // kQuadSpacing in arc length; a division, but not on the query's dependency chain
  const double speed0 = knot_speed_[k];
  return speed0 > 1e-9 ? kQuadSpacing / speed0 : 1e-3;
}

double RelaxedBSplineCurve::speed(std::size_t i, double t) const {
  const double* q = segments_[i].q;
  return std::sqrt(std::max(0.0, q[0] + t * (q[1] + t * (q[2] + t * (q[3] + t * q[4])))));
}

double RelaxedBSplineCurve::arc(std::size_t i, double t0, double t1) const {
  const double mid = 0.5 * (t0 + t1);
  const double half = 0.5 * (t1 - t0);
  double sum = 0.0;
  for (int k = 0; k < 5; ++k) sum += kGaussW[k] * speed(i, mid + half * kGaussX[k]);
  return half * sum;
}

double RelaxedBSplineCurve::segment_start(std::size_t i) const {
  if (knot_s_.empty()) return 0.0;
  const std::size_t k = std::min(i * static_cast<std::size_t>(std::max(1, options_.subdivisions)),
                                 knot_s_.size() - 1);
  return knot_s_[k];
}

double RelaxedBSplineCurve::s_of_u(double u) const {
  if (segments_.empty()) return 0.0;
  const int m = std::max(1, options_.subdivisions);
  const double n = static_cast<double>(segments_.size());
  u = std::clamp(u, 0.0, n);
  const std::size_t last = knot_s_.size() - 2;
  const std::size_t k = std::min(static_cast<std::size_t>(u * m), last);
  const Piece& pc = pieces_[k];
  return knot_s_[k] + arc(pc.seg, pc.t0, u - static_cast<double>(pc.seg));
}

double RelaxedBSplineCurve::s_of_u_near(double u, std::size_t k) const {
  const int m = std::max(1, options_.subdivisions);
  const double n = static_cast<double>(segments_.size());
  const std::size_t last = knot_s_.size() - 2;
  // s_of_u's own interval test, as a branch: when it holds (nearly always, the
  // answer is near the hint) the table entries are loaded while U is searched
  if (u >= 0.0 && u <= n && std::min(static_cast<std::size_t>(u * m), last) == k) [[likely]] {
    const Piece& pc = pieces_[k];
    return knot_s_[k] + arc(pc.seg, pc.t0, u - static_cast<double>(pc.seg));
  }
  return s_of_u(u);
}

std::size_t RelaxedBSplineCurve::interval_of(double s) const {
  const std::size_t intervals = knot_s_.size() - 1;
  std::size_t k = bucket_[std::min(static_cast<std::size_t>(s * bucket_scale_), intervals)];
  while (k + 1 < intervals && knot_s_[k + 1] <= s) ++k;
  while (k > 0 && knot_s_[k] > s) --k;
  return k;
}

double RelaxedBSplineCurve::u_of_s_approx(double s, std::size_t& k, int iterations) const {
  const int m = std::max(1, options_.subdivisions);
  const double h = 1.0 / m;
  s = std::clamp(s, 0.0, length_);
  k = interval_of(s);
  // cubic Hermite s(x) - s0 = x (a1 + x (a2 + x a3)) on the interval, x in [0, 1],
  // slopes from the knot speeds
  const double ds = knot_s_[k + 1] - knot_s_[k];
  const double m0 = knot_speed_[k] * h, m1 = knot_speed_[k + 1] * h;
  const double a1 = m0, a2 = 3.0 * ds - 2.0 * m0 - m1, a3 = m0 + m1 - 2.0 * ds;
  const double r = s - knot_s_[k];
  double x = ds > 0.0 ? r / ds : 0.0;
  for (int it = 0; it < iterations; ++it) {
    const double value = x * (a1 + x * (a2 + x * a3)) - r;
    const double slope = a1 + x * (2.0 * a2 + 3.0 * x * a3);
    if (!(slope > 0.0)) break;
    x = std::clamp(x - value / slope, 0.0, 1.0);
  }
  return (static_cast<double>(k) + x) * h;
}

double RelaxedBSplineCurve::u_of_s(double s) const {
  if (segments_.empty()) return 0.0;
  const int m = std::max(1, options_.subdivisions);
  s = std::clamp(s, 0.0, length_);
  std::size_t k;
  double u = u_of_s_approx(s, k);
  // exact: safeguarded Newton on s(U) = s inside the table interval
  const Piece& pc = pieces_[k];
  const std::size_t i = pc.seg;
  const double t0 = pc.t0;
  double lo = static_cast<double>(k) / m, hi = static_cast<double>(k + 1) / m;
  for (int it = 0; it < 40; ++it) {
    const double t = u - static_cast<double>(i);
    const double f = knot_s_[k] + arc(i, t0, t) - s;
    if (std::abs(f) <= 1e-14 * (1.0 + length_)) break;
    if (f > 0.0) hi = u; else lo = u;
    const double v = speed(i, t);
    double next = v > 0.0 ? u - f / v : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // a near-cusp: bisect
    if (std::abs(next - u) < 1e-15) break;
    u = next;
  }
  return u;
}

Eigen::Vector3d RelaxedBSplineCurve::point_at_u(double u) const {
  if (segments_.empty()) return control_.empty() ? Eigen::Vector3d::Zero() : control_[0];
  const Local l = locate(u);
  const Segment& g = segments_[l.i];
  return g.a + l.t * (g.b + l.t * (g.c + l.t * g.d));
}

Eigen::Vector3d RelaxedBSplineCurve::d1_at_u(double u, bool from_left) const {
  if (segments_.empty()) return Eigen::Vector3d::Zero();
  const Local l = locate(u, from_left);
  const Segment& g = segments_[l.i];
  return g.b + l.t * (2.0 * g.c + 3.0 * l.t * g.d);
}

Eigen::Vector3d RelaxedBSplineCurve::d2_at_u(double u, bool from_left) const {
  if (segments_.empty()) return Eigen::Vector3d::Zero();
  const Local l = locate(u, from_left);
  const Segment& g = segments_[l.i];
  return 2.0 * g.c + 6.0 * l.t * g.d;
}

Eigen::Vector3d RelaxedBSplineCurve::position(double s) const { return point_at_u(u_of_s(s)); }

Eigen::Vector3d RelaxedBSplineCurve::tangent(double s) const {
  if (segments_.empty()) return Eigen::Vector3d::Zero();
  const double u = u_of_s(s);
  const Eigen::Vector3d v = d1_at_u(u);
  const double norm = v.norm();
  if (norm > 1e-12) return v / norm;
  // a cusp (the control polygon doubles back on itself): the chord direction
  const double n = static_cast<double>(segments_.size());
  const Eigen::Vector3d chord = point_at_u(std::min(n, u + 1e-6)) - point_at_u(std::max(0.0, u - 1e-6));
  return chord.norm() > 0.0 ? Eigen::Vector3d(chord.normalized()) : Eigen::Vector3d::Zero();
}

Eigen::Vector3d RelaxedBSplineCurve::second_derivative(double s) const {
  if (segments_.empty()) return Eigen::Vector3d::Zero();
  const double u = u_of_s(s);
  const Eigen::Vector3d v = d1_at_u(u);
  const Eigen::Vector3d a = d2_at_u(u);
  const double v2 = v.squaredNorm();
  if (v2 < 1e-24) return Eigen::Vector3d::Zero();
  // d2C/ds2 = (C'' - (C'' . t) t) / |C'|^2: the part of C'' normal to the tangent
  const Eigen::Vector3d t = v / std::sqrt(v2);
  return (a - a.dot(t) * t) / v2;
}

bool RelaxedBSplineCurve::local_search(const Eigen::Vector3d& p, double u0, double du_start,
                                       std::size_t seg, double lo, double hi, double& u_out,
                                       double& d2_out) const {
  if (!(hi > lo)) {
    u_out = lo;
    d2_out = distance2(p, lo);
    return true;
  }
  Cursor cur = cursor(seg);
  // Quadratic minimisation (eq. 4.8) from three estimates about kQuadSpacing apart.
  const double du = std::min(du_start, 0.5 * (hi - lo));
  double x[3] = {u0 - du, u0, u0 + du};
  if (x[0] < lo) { x[0] = lo; x[1] = lo + du; x[2] = lo + 2 * du; }
  if (x[2] > hi) { x[0] = hi - 2 * du; x[1] = hi - du; x[2] = hi; }
  double d[3] = {distance2(p, x[0], cur), distance2(p, x[1], cur), distance2(p, x[2], cur)};
  const double ref = x[1];  // work relative to it: U^2 terms would cancel badly at large U
  int newest = -1;          // the slot of the last estimate taken in
  double newest_x = 0.0;    // and its U
  for (int it = 0; it < kQuadIterations; ++it) {
    const double a = x[0] - ref, b = x[1] - ref, c = x[2] - ref;
    // the vertex is ref + num / (2 den); the factor 1/2 is applied to the
    // coefficients, which are ready before the D values: exact (a power of
    // two), so bit for bit ref + 0.5 * num / den, one multiply off the chain
    const double num = (0.5 * (b * b - c * c)) * d[0] + (0.5 * (c * c - a * a)) * d[1] +
                       (0.5 * (a * a - b * b)) * d[2];
    const double den = (b - c) * d[0] + (c - a) * d[1] + (a - b) * d[2];
    if (den == 0.0) break;
    const double candidate = std::clamp(ref + num / den, lo, hi);
    if (!std::isfinite(candidate)) break;
    const double dc = distance2(p, candidate, cur);
    // drop the estimate with the largest value, if the new one beats it
    const int worst = worst_of(d);
    if (!(dc < d[worst])) break;
    // written as selects, not an indexed store: the estimates stay in
    // registers (an indexed store makes the next iteration reload them)
    const bool w0 = worst == 0, w1 = worst == 1, w2 = worst == 2;
    x[0] = w0 ? candidate : x[0];
    x[1] = w1 ? candidate : x[1];
    x[2] = w2 ? candidate : x[2];
    d[0] = w0 ? dc : d[0];
    d[1] = w1 ? dc : d[1];
    d[2] = w2 ? dc : d[2];
    newest = worst;
    newest_x = candidate;
  }
  const int best = best_of(d);

  // Newton on D'(U) = 0 (eq. 4.10), projected onto the window.
  // The best estimate is nearly always the newest; a branch on that (well
  // predicted) lets Newton start from it while D there is still being
  // computed, instead of waiting for the comparison: same start either way.
  double u;
  if (best == newest) [[likely]]
    u = newest_x;
  else
    u = x[best];
  double d_last = d[best];  // D at the last Newton iterate
  bool converged = false;
  for (int it = 0; it < kMaxNewton; ++it) {
    double t;
    const Segment& g = at(u, cur, t);
    const Eigen::Vector3d r = g.a + t * (g.b + t * (g.c + t * g.d)) - p;
    const Eigen::Vector3d v = g.b + t * (2.0 * g.c + 3.0 * t * g.d);
    const Eigen::Vector3d acc = 2.0 * g.c + 6.0 * t * g.d;
    d_last = r.squaredNorm();
    const double f = r.dot(v);                         // D'/2
    const double curv = v.squaredNorm() + r.dot(acc);  // D''/2
    if (!(curv > 0.0)) return false;  // not locally convex: Newton would climb
    const double next = std::clamp(u - f / curv, lo, hi);
    const double step = next - u;
    u = next;
    if (std::abs(step) <= kNewtonTolerance) {
      converged = true;
      break;
    }
  }
  if (!converged) return false;
  // went uphill (the last step was below tolerance, so D there is d_last)
  if (d_last > d[best] * (1.0 + 1e-12) + 1e-30) return false;
  u_out = u;
  d2_out = d_last;
  return true;
}

double RelaxedBSplineCurve::refine(const Eigen::Vector3d& p, double lo, double hi, double u) const {
  // golden section to a small bracket (robust), then Newton polish (exact)
  constexpr double kGolden = 0.6180339887498949;
  double a = lo, b = hi;
  double c = b - kGolden * (b - a), e = a + kGolden * (b - a);
  double fc = distance2(p, c), fe = distance2(p, e);
  for (int it = 0; it < 40 && b - a > 1e-10; ++it) {
    if (fc <= fe) {
      b = e; e = c; fe = fc;
      c = b - kGolden * (b - a); fc = distance2(p, c);
    } else {
      a = c; c = e; fc = fe;
      e = a + kGolden * (b - a); fe = distance2(p, e);
    }
  }
  double best = fc <= fe ? c : e;
  double best_d = std::min(fc, fe);
  // the sampled minimum or the bracket ends may still be better (a boundary minimum)
  for (double cand : {u, lo, hi}) {
    const double dc = distance2(p, cand);
    if (dc < best_d) { best_d = dc; best = cand; }
  }
  for (int it = 0; it < 8; ++it) {
    const Local l = locate(best);
    const Segment& g = segments_[l.i];
    const double t = l.t;
    const Eigen::Vector3d r = g.a + t * (g.b + t * (g.c + t * g.d)) - p;
    const Eigen::Vector3d v = g.b + t * (2.0 * g.c + 3.0 * t * g.d);
    const Eigen::Vector3d acc = 2.0 * g.c + 6.0 * t * g.d;
    const double curv = v.squaredNorm() + r.dot(acc);
    if (!(curv > 0.0)) break;
    const double next = std::clamp(best - r.dot(v) / curv, lo, hi);
    const double dn = distance2(p, next);
    if (!(dn <= best_d)) break;
    const double step = std::abs(next - best);
    best = next;
    best_d = dn;
    if (step <= kNewtonTolerance) break;
  }
  return best;
}

double RelaxedBSplineCurve::sampled_search(const Eigen::Vector3d& p, double lo, double hi,
                                           int per_segment) const {
  if (!(hi > lo)) return lo;
  const int count = std::max(8, static_cast<int>(std::ceil((hi - lo) * per_segment)));
  const double step = (hi - lo) / count;
  auto at = [&](int k) { return k == count ? hi : lo + k * step; };
  double best_u = lo, best_d = kInf;
  double prev = kInf, cur = distance2(p, lo);
  for (int k = 0; k <= count; ++k) {
    const double next = k < count ? distance2(p, at(k + 1)) : kInf;
    if (cur <= prev && cur <= next) {  // a sampled local minimum (ends one-sided)
      const double u = refine(p, at(std::max(0, k - 1)), at(std::min(count, k + 1)), at(k));
      const double d = distance2(p, u);
      if (d < best_d) {  // strict: ties keep the earlier arc length
        best_d = d;
        best_u = u;
      }
    }
    prev = cur;
    cur = next;
  }
  return best_u;
}

void RelaxedBSplineCurve::improve_in_window(const Eigen::Vector3d& p, double lo_s, double hi_s,
                                            std::size_t seg, double& u, double& d2) const {
  const std::size_t m = static_cast<std::size_t>(std::max(1, options_.subdivisions));
  const std::size_t own = locate(u).i;
  // the segments overlapping [lo_s, hi_s], walking out from one inside it
  std::size_t first = seg, last = seg;
  while (first > 0 && knot_s_[first * m] > lo_s) --first;
  while (last + 1 < segments_.size() && knot_s_[(last + 1) * m] < hi_s) ++last;
  double lo_u = -1.0, hi_u = -1.0;  // the window in U, computed only when needed
  double d = std::sqrt(d2);
  // The answer's piece, while the answer is the local search's minimum over
  // [0, n]; a replacement may sit on a clipped end, not a minimum of D, so
  // then the convexity argument is off.
  const std::size_t anchor = std::min(static_cast<std::size_t>(u * static_cast<double>(m)), pieces_.size() - 1);
  bool anchored = true;
  auto convex_from_anchor = [&](std::size_t j) {
    for (std::size_t k = std::min(anchor, j), e = std::max(anchor, j); k <= e; ++k)
      if (!provably_convex(k, p)) return false;
    return true;
  };
  for (std::size_t i = first; i <= last; ++i) {
    if (i == own) continue;
    const Segment& g = segments_[i];
    const double reach = d + g.radius;
    if ((g.centre - p).squaredNorm() >= reach * reach) continue;  // nothing nearer in this ball
    // the segment's ball reaches nearer than the answer: look at its pieces
    for (std::size_t j = i * m; j < (i + 1) * m; ++j) {
      const Piece& pc = pieces_[j];
      const double piece_reach = d + pc.radius;
      if ((pc.centre - p).squaredNorm() >= piece_reach * piece_reach) continue;
      // the same basin as the answer (typically the next segment's first
      // piece, with the tool near the join): nothing nearer there
      if (anchored && convex_from_anchor(j)) continue;
      if (lo_u < 0.0) {
        std::size_t k;
        lo_u = lo_s <= 0.0 ? 0.0 : u_of_s_approx(lo_s, k);
        hi_u = hi_s >= length_ ? static_cast<double>(segments_.size()) : u_of_s_approx(hi_s, k);
      }
      const double a = std::max(lo_u, static_cast<double>(j) / m);
      const double b = std::min(hi_u, static_cast<double>(j + 1) / m);
      if (!(b > a)) continue;
      double candidate, dc;
      if (!local_search(p, 0.5 * (a + b), quad_spacing(j), i, a, b, candidate, dc)) {
        candidate = refine(p, a, b, 0.5 * (a + b));
        dc = distance2(p, candidate);
      }
      if (dc < d2 * (1.0 - 1e-12)) {  // clearly nearer: a join point of two basins stays put
        d2 = dc;
        u = candidate;
        d = std::sqrt(d2);
        anchored = false;
      }
    }
  }
}

double RelaxedBSplineCurve::closest(const Eigen::Vector3d& p, double hint_s) const {
  if (segments_.empty()) return 0.0;
  const double n = static_cast<double>(segments_.size());
  if (std::isnan(hint_s)) return s_of_u(sampled_search(p, 0.0, n, kSamplesPerSegment));

  // The window keeps the branch we are on where the curve comes back close
  // to itself; the global search rescues a stale hint, but only when it is
  // clearly better, so noise cannot flip branches (as in polyline).
  const double hint = std::clamp(hint_s, 0.0, length_);
  std::size_t k;
  const double u0 = u_of_s_approx(hint, k, 1);  // a starting point: one Hermite step is plenty
  const std::size_t seg = pieces_[k].seg;          // the hint's segment, in the window
  // Search the whole parameter range from the hint and check the window
  // afterwards: a warm start rarely leaves it, and s(U*) is needed anyway.
  double u, d2 = 0.0;
  double s = -1.0;
  if (local_search(p, u0, quad_spacing(k), seg, 0.0, n, u, d2)) {
    s = s_of_u_near(u, k);
    if (std::abs(s - hint) > options_.window) {
      s = -1.0;
    } else {
      const double u_local = u;
      improve_in_window(p, hint - options_.window, hint + options_.window, seg, u, d2);
      if (u != u_local) s = s_of_u(u);
    }
  }
  if (s < 0.0) {  // Newton failed or left the window: the robust search inside the window
    const double lo = hint - options_.window <= 0.0 ? 0.0 : u_of_s_approx(hint - options_.window, k);
    const double hi = hint + options_.window >= length_ ? n : u_of_s_approx(hint + options_.window, k);
    u = sampled_search(p, lo, hi, kSamplesPerSegment);
    s = s_of_u(u);
    d2 = distance2(p, u);
  }

  const double window_d = std::sqrt(d2);
  if (window_d > options_.relock_distance) {
    const double global_u = sampled_search(p, 0.0, n, kSamplesPerSegment);
    if (window_d - std::sqrt(distance2(p, global_u)) > options_.relock_distance) return s_of_u(global_u);
  }
  return s;
}

}  // namespace vsnet::plugins
