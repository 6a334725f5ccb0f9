#pragma once
// The relaxed uniform cubic B-spline of thesis 4.2.2, parametrised by arc
// length, with the closest-point search of 4.2.3. Kept apart from the plugin
// entry point so tests and benchmarks can compile it in directly.
//
// Internally the curve is a chain of n cubic Bezier segments over the uniform
// parameter U in [0, n] (segment i covers [i, i+1]); C(U) is C2 in U, so
// searches may cross joins freely. Arc length s(U) is exact to ~1e-12 m: a
// table at `subdivisions` knots per segment (Gauss-Legendre on each piece)
// plus Gauss-Legendre on the partial piece at query time.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vsnet/plugin/plugin_api.h"

namespace vsnet::plugins {

class RelaxedBSplineCurve : public Curve {
 public:
  struct Options {
    double window = 0.1;           // [m] half-width of the warm-started search around the hint
    double relock_distance = 0.05; // [m] jump outside the window only when closer by this much
    int subdivisions = 4;          // arc-length table knots per segment
  };

  RelaxedBSplineCurve() = default;
  explicit RelaxedBSplineCurve(Options options) : options_(options) {}

  /// Control points B_0..B_n; consecutive duplicates are dropped. False when
  /// there is no point or one is not finite (the curve is then empty).
  bool assign(const std::vector<Eigen::Vector3d>& control_points);

  double length() const override { return length_; }
  Eigen::Vector3d position(double s) const override;
  Eigen::Vector3d tangent(double s) const override;            // unit
  Eigen::Vector3d second_derivative(double s) const override;  // curvature * normal [1/m]
  double closest(const Eigen::Vector3d& p, double hint_s) const override;

  /// [1/m] |d2C/ds2|.
  double curvature(double s) const { return second_derivative(s).norm(); }

  // The uniform parameter, for tests and diagnostics.
  std::size_t segments() const { return segments_.size(); }
  /// [m] arc length at the start of segment i (i = segments() gives length()).
  double segment_start(std::size_t i) const;
  /// [m] s(U), exact; U is clamped to [0, segments()].
  double s_of_u(double u) const;
  /// U(s), the inverse of s_of_u to ~1e-13 in U.
  double u_of_s(double s) const;
  Eigen::Vector3d point_at_u(double u) const;
  /// dC/dU and d2C/dU2 at U; `from_left` picks the segment ending at an integer U.
  Eigen::Vector3d d1_at_u(double u, bool from_left = false) const;
  Eigen::Vector3d d2_at_u(double u, bool from_left = false) const;
  /// Arc-length table pieces, U in [k, k+1] / subdivisions.
  std::size_t pieces() const { return pieces_.size(); }
  /// Whether D(U) = |C(U) - p|^2 is provably convex on piece k: the test by
  /// which the nearer-basin check leaves out pieces in the answer's basin.
  bool provably_convex(std::size_t k, const Eigen::Vector3d& p) const {
    const Piece& pc = pieces_[k];
    return (pc.centre - p).squaredNorm() * pc.convex_a2 < pc.convex_w2;
  }
  /// The relaxed-spline junction points S_0..S_n.
  const std::vector<Eigen::Vector3d>& junctions() const { return junctions_; }

 private:
  // power-basis cubic C(t) = a + t (b + t (c + t d)), t in [0, 1]
  struct Segment {
    Segment() {}  // assign() sets every field: no zero-filling in resize()
    Eigen::Vector3d a, b, c, d;
    double q[5];  // |dC/dt|^2 = q0 + t (q1 + t (q2 + t (q3 + t q4))): a scalar speed, cheap
    // a ball holding the whole segment: centre C(i + 1/2), radius the smaller of
    // the longer arc from it to an end (a chord is never longer than its arc) and
    // the farthest Bezier control point (the convex hull)
    Eigen::Vector3d centre;
    double radius;  // [m]
  };
  // One arc-length table interval k, [k, k+1] / subdivisions in U: a piece of
  // segment `seg`, so s_of_u does no integer division (k / m, k % m) on the
  // query's dependency chain. 64 bytes.
  struct Piece {
    Piece() {}  // assign() sets every field: no zero-filling in resize()
    double t0;  // local t of the piece's start
    // a ball holding the piece: centre at its middle U, radius the smaller of
    // its arc length (never shorter than the arc from the middle) and the
    // farthest of its Bezier control points (the convex hull)
    Eigen::Vector3d centre;
    double radius;  // [m]
    // D(U) = |C(U) - p|^2 is convex on the piece when
    // |p - centre|^2 convex_a2 < convex_w2: D''/2 = |C'|^2 + (C - p).C'' >=
    // v_lo^2 - (|p - centre| + radius) a_max, with a_max >= |C''| and
    // v_lo <= |C'| on the piece; convex_a2 = a_max^2 [m^2], convex_w2 =
    // (v_lo^2 - radius a_max)^2 [m^4], or negative when no point makes it convex
    double convex_a2, convex_w2;
    std::uint32_t seg;
  };
  struct Local {  // a segment index and its local parameter
    std::size_t i;
    double t;
  };
  // The segment a search is in. The searches stay in one segment almost
  // always; t = U - base is then one subtraction, where locate() would put a
  // double -> integer -> double round trip and a dependent load on the
  // dependency chain of every evaluation. Same t as locate() in every case.
  struct Cursor {
    const Segment* g;
    double base, end;  // the segment covers base <= U < end
  };

  // inline: the searches evaluate these a few times per query
  Local locate(double u, bool from_left = false) const {
    const std::size_t n = segments_.size();
    if (!(u > 0.0)) return {0, 0.0};  // also catches NaN
    if (u >= static_cast<double>(n)) return {n - 1, 1.0};
    const auto i = static_cast<std::size_t>(u);
    const double t = u - static_cast<double>(i);
    if (from_left && t == 0.0 && i > 0) return {i - 1, 1.0};
    return {i, t};
  }
  Cursor cursor(std::size_t i) const {
    const double base = static_cast<double>(i);
    return {&segments_[i], base, base + 1.0};
  }
  // the segment of u and its local t, moving the cursor when u left it
  const Segment& at(double u, Cursor& c, double& t) const {
    if (u >= c.base && u < c.end) {
      t = u - c.base;
      return *c.g;
    }
    const Local l = locate(u);
    c = cursor(l.i);
    t = l.t;
    return *c.g;
  }
  double distance2(const Eigen::Vector3d& p, double u) const {
    const Local l = locate(u);
    const Segment& g = segments_[l.i];
    return (g.a + l.t * (g.b + l.t * (g.c + l.t * g.d)) - p).squaredNorm();
  }
  double distance2(const Eigen::Vector3d& p, double u, Cursor& c) const {
    double t;
    const Segment& g = at(u, c, t);
    return (g.a + t * (g.b + t * (g.c + t * g.d)) - p).squaredNorm();
  }
  // s_of_u(u) for a U probably in table interval k
  double s_of_u_near(double u, std::size_t k) const;
  // spacing in U of the quadratic minimisation's estimates started in table interval k
  double quad_spacing(std::size_t k) const;
  double speed(std::size_t i, double t) const;  // |dC/dU| [m]
  // integral of the speed over local [t0, t1] of segment i (5-point Gauss-Legendre)
  double arc(std::size_t i, double t0, double t1) const;
  // the table interval k with knot_s_[k] <= s < knot_s_[k + 1] (O(1) through the buckets)
  std::size_t interval_of(double s) const;
  // U(s) from the table's cubic Hermite interpolant (~1e-7 relative, cheap); sets its interval
  double u_of_s_approx(double s, std::size_t& k, int iterations = 2) const;
  // local search from u0 in [lo, hi]: quadratic minimisation (3 iterations), then
  // guarded Newton; false when it fails (the caller falls back)
  // `du` is the estimates' spacing (quad_spacing of u0's interval), `seg` the segment of u0
  // (only a starting guess for the cursor); sets U and D(U)
  bool local_search(const Eigen::Vector3d& p, double u0, double du, std::size_t seg, double lo,
                    double hi, double& u, double& d2) const;
  // minimum of D over [lo, hi] by sampling `per_segment` points per unit U, then refining
  // every sampled local minimum; robust, for the global search and the fallback
  double sampled_search(const Eigen::Vector3d& p, double lo, double hi, int per_segment) const;
  // Is there a point closer than sqrt(d2) in the window [lo_s, hi_s] off the
  // segment of u? The local search finds the minimum of its basin; where the
  // tool cuts a corner another basin in the window can become nearer, and the
  // warm start must not stay behind in the old one. Segments whose ball is
  // farther than sqrt(d2) are skipped, so this is cheap when tracking.
  // `seg` is a segment overlapping the window (the hint's), where the walk starts.
  // A piece is not searched when D is provably convex on every piece from the
  // answer's to it: the answer, a minimum of D, is then its minimum there too.
  void improve_in_window(const Eigen::Vector3d& p, double lo_s, double hi_s, std::size_t seg,
                         double& u, double& d2) const;
  // safeguarded Newton on D' inside [lo, hi] starting at u (a sampled minimum)
  double refine(const Eigen::Vector3d& p, double lo, double hi, double u) const;

  Options options_;
  std::vector<Eigen::Vector3d> control_;    // [m] B_0..B_n after dropping duplicates
  std::vector<Eigen::Vector3d> junctions_;  // [m] S_0..S_n
  std::vector<Segment> segments_;
  std::vector<double> knot_s_;      // [m] arc length at U = k / subdivisions
  std::vector<double> knot_speed_;  // [m] |dC/dU| there
  std::vector<Piece> pieces_;       // table interval k = [knot k, knot k + 1]
  std::vector<std::uint32_t> bucket_;  // table interval at s = b / bucket_scale_
  double bucket_scale_ = 0.0;       // [1/m] buckets per metre
  double length_ = 0.0;             // [m]
};

}  // namespace vsnet::plugins
