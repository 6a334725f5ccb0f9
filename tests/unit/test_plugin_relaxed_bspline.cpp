// Trajectory relaxed_bspline: the construction of thesis 4.2.2 (ends, relaxed
// ends, C2 joins), the arc-length parametrisation, and the closest point of
// 4.2.3 against a dense brute-force oracle, including branch keeping.
//
// The curve class is compiled in directly for its internals (the uniform
// parameter U); the plugin itself is loaded through the registry.
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "stage_harness.h"

#include "vsnet/plugin/plugin_registry.h"

#include "../../plugins/trajectory/relaxed_bspline/relaxed_bspline_curve.cpp"

namespace vsnet {
namespace {

using plugins::RelaxedBSplineCurve;
using V3 = Eigen::Vector3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The thesis's construction, written out independently of the plugin:
// segment i is the Bezier S_{i-1}, (2B_{i-1} + B_i)/3, (B_{i-1} + 2B_i)/3, S_i.
class Oracle {
 public:
  explicit Oracle(const std::vector<V3>& b) {
    const std::size_t n = b.size() - 1;
    std::vector<V3> s(n + 1);
    s[0] = b[0];
    s[n] = b[n];
    for (std::size_t i = 1; i < n; ++i) s[i] = b[i - 1] / 6.0 + 2.0 * b[i] / 3.0 + b[i + 1] / 6.0;
    for (std::size_t i = 1; i <= n; ++i)
      bezier_.push_back({s[i - 1], (2.0 * b[i - 1] + b[i]) / 3.0, (b[i - 1] + 2.0 * b[i]) / 3.0, s[i]});
  }
  std::size_t segments() const { return bezier_.size(); }
  V3 at(double u) const {
    const std::size_t i = std::min(static_cast<std::size_t>(std::max(u, 0.0)), bezier_.size() - 1);
    const double t = std::clamp(u - static_cast<double>(i), 0.0, 1.0), r = 1.0 - t;
    const auto& p = bezier_[i];
    return r * r * r * p[0] + 3 * r * r * t * p[1] + 3 * r * t * t * p[2] + t * t * t * p[3];
  }
  // dense sampling of every segment, then golden-section polish around the best sample
  double distance(const V3& q, int per_segment = 2000) const {
    const int count = per_segment * static_cast<int>(bezier_.size());
    double best = std::numeric_limits<double>::infinity();
    int best_k = 0;
    for (int k = 0; k <= count; ++k) {
      const double d = (at(static_cast<double>(k) / per_segment) - q).squaredNorm();
      if (d < best) {
        best = d;
        best_k = k;
      }
    }
    double a = std::max(0, best_k - 1) / static_cast<double>(per_segment);
    double b = std::min(count, best_k + 1) / static_cast<double>(per_segment);
    for (int it = 0; it < 80; ++it) {
      const double c = b - 0.618 * (b - a), e = a + 0.618 * (b - a);
      if ((at(c) - q).squaredNorm() <= (at(e) - q).squaredNorm()) b = e; else a = c;
    }
    return std::sqrt(std::min(best, (at(0.5 * (a + b)) - q).squaredNorm()));
  }

 private:
  std::vector<std::array<V3, 4>> bezier_;
};

std::vector<V3> random_polygon(std::mt19937& rng, int points, double half_extent) {
  std::uniform_real_distribution<double> u(-half_extent, half_extent);
  std::vector<V3> b;
  for (int i = 0; i < points; ++i) b.emplace_back(u(rng), u(rng), u(rng));
  return b;
}

// A planner-like polygon: a random walk with legs of 5-15 cm turning at most
// about 100 degrees (random points in a box make near-cusps, whose curvature
// of hundreds of 1/m swamps finite differences).
std::vector<V3> random_walk(std::mt19937& rng, int points) {
  std::uniform_real_distribution<double> leg(0.05, 0.15), u(-1.0, 1.0);
  std::vector<V3> b = {V3(0.3, 0.0, 0.4)};
  V3 dir(1, 0, 0);
  for (int i = 1; i < points; ++i) {
    const V3 turn = (dir + 1.2 * V3(u(rng), u(rng), u(rng))).normalized();
    dir = turn;
    b.push_back(b.back() + leg(rng) * dir);
  }
  return b;
}

RelaxedBSplineCurve make(const std::vector<V3>& b, RelaxedBSplineCurve::Options o = {}) {
  RelaxedBSplineCurve c(o);
  EXPECT_TRUE(c.assign(b));
  return c;
}

const std::vector<V3> kPolygon = {{0.3, 0.0, 0.5}, {0.4, 0.05, 0.5}, {0.45, 0.1, 0.45},
                                  {0.5, -0.1, 0.4}, {0.5, -0.2, 0.3}, {0.6, -0.2, 0.3}};

TEST(RelaxedBSplineCurve, PassesThroughTheFirstAndLastControlPoint) {
  const auto c = make(kPolygon);
  EXPECT_LT((c.position(0.0) - kPolygon.front()).norm(), 1e-15);
  EXPECT_LT((c.position(c.length()) - kPolygon.back()).norm(), 1e-12);
  EXPECT_LT((c.position(-1.0) - kPolygon.front()).norm(), 1e-15);
  EXPECT_LT((c.position(c.length() + 1.0) - kPolygon.back()).norm(), 1e-12);
  // the inner control points are approximated, not interpolated: the curve cuts corners
  EXPECT_GT((c.position(c.closest(kPolygon[2], kNaN)) - kPolygon[2]).norm(), 1e-3);
  // the junctions are S_i = (B_{i-1} + 4 B_i + B_{i+1}) / 6, and on the curve at U = i
  ASSERT_EQ(c.junctions().size(), kPolygon.size());
  for (std::size_t i = 1; i + 1 < kPolygon.size(); ++i) {
    const V3 s = (kPolygon[i - 1] + 4.0 * kPolygon[i] + kPolygon[i + 1]) / 6.0;
    EXPECT_LT((c.junctions()[i] - s).norm(), 1e-15);
    EXPECT_LT((c.position(c.segment_start(i)) - s).norm(), 1e-12);
  }
}

TEST(RelaxedBSplineCurve, MatchesTheThesisConstruction) {
  std::mt19937 rng(3);
  const auto b = random_polygon(rng, 12, 0.4);
  const auto c = make(b);
  const Oracle oracle(b);
  ASSERT_EQ(c.segments(), oracle.segments());
  for (int k = 0; k <= 1100; ++k) {
    const double u = 11.0 * k / 1100.0;
    EXPECT_LT((c.point_at_u(u) - oracle.at(u)).norm(), 1e-14) << "U = " << u;
  }
}

TEST(RelaxedBSplineCurve, RelaxedEnds) {
  const auto c = make(kPolygon);
  // d2C/dU2 = 6 (P0 - 2 P1 + P2) vanishes exactly at both ends, so d2C/ds2 does too
  EXPECT_LT(c.d2_at_u(0.0).norm(), 1e-14);
  EXPECT_LT(c.d2_at_u(static_cast<double>(c.segments())).norm(), 1e-14);
  EXPECT_LT(c.second_derivative(0.0).norm(), 1e-12);
  EXPECT_LT(c.second_derivative(c.length()).norm(), 1e-12);
  EXPECT_LT(c.curvature(0.0), 1e-12);
  // ... but not inside, where it bends
  EXPECT_GT(c.curvature(c.segment_start(2)), 1.0);
  // numerically: the one-sided second difference at the ends goes to zero with h
  for (double h : {1e-3, 1e-4}) {
    const V3 d2_start = (c.position(2 * h) - 2.0 * c.position(h) + c.position(0)) / (h * h);
    const double l = c.length();
    const V3 d2_end = (c.position(l - 2 * h) - 2.0 * c.position(l - h) + c.position(l)) / (h * h);
    EXPECT_LT(d2_start.norm(), 400.0 * h) << "h = " << h;
    EXPECT_LT(d2_end.norm(), 400.0 * h) << "h = " << h;
  }
}

// Second-order one-sided differences of C(s) either side of s: first and
// second derivative estimates that use only the points left (right) of s.
struct OneSided {
  V3 d1_left, d1_right, d2_left, d2_right;
};
OneSided one_sided(const Curve& c, double s, double h) {
  const V3 p0 = c.position(s);
  const V3 l1 = c.position(s - h), l2 = c.position(s - 2 * h), l3 = c.position(s - 3 * h);
  const V3 r1 = c.position(s + h), r2 = c.position(s + 2 * h), r3 = c.position(s + 3 * h);
  return {(3 * p0 - 4 * l1 + l2) / (2 * h), (-3 * p0 + 4 * r1 - r2) / (2 * h),
          (2 * p0 - 5 * l1 + 4 * l2 - l3) / (h * h), (2 * p0 - 5 * r1 + 4 * r2 - r3) / (h * h)};
}

TEST(RelaxedBSplineCurve, C2AtEveryJoin) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    const auto b = random_walk(rng, 8 + trial);
    const auto c = make(b);
    for (std::size_t i = 1; i < c.segments(); ++i) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " join " + std::to_string(i));
      const double s = c.segment_start(i);
      // in the uniform parameter, exactly: the A-frame condition of eq. 4.3
      const double u = static_cast<double>(i);
      EXPECT_LT((c.d1_at_u(u, true) - c.d1_at_u(u, false)).norm(), 1e-13);
      EXPECT_LT((c.d2_at_u(u, true) - c.d2_at_u(u, false)).norm(), 1e-12);
      // in arc length, numerically: the left and right estimates converge onto
      // each other as h shrinks (a jump would stay)
      const OneSided coarse = one_sided(c, s, 4e-4), fine = one_sided(c, s, 1e-4);
      const double jump1_coarse = (coarse.d1_left - coarse.d1_right).norm();
      const double jump1_fine = (fine.d1_left - fine.d1_right).norm();
      const double jump2_coarse = (coarse.d2_left - coarse.d2_right).norm();
      const double jump2_fine = (fine.d2_left - fine.d2_right).norm();
      EXPECT_LT(jump1_fine, 0.15 * jump1_coarse + 1e-8);  // O(h^2)
      EXPECT_LT(jump2_fine, 0.15 * jump2_coarse + 1e-4);  // O(h^2)
      EXPECT_LT(jump2_fine, 1e-2 * (1.0 + c.curvature(s)));
      // and they agree with the analytic values
      EXPECT_LT((fine.d1_right - c.tangent(s)).norm(), 1e-4);  // O(h^2) C'''
      EXPECT_LT((fine.d2_right - c.second_derivative(s)).norm(), 1e-2 * (1.0 + c.curvature(s)));
    }
  }
  // the check can fail: at a polyline corner the first-derivative jump stays
  struct Corner : Curve {
    double length() const override { return 2.0; }
    V3 position(double s) const override {
      s = std::clamp(s, 0.0, 2.0);
      return s < 1.0 ? V3(s, 0, 0) : V3(1, s - 1, 0);
    }
    V3 tangent(double) const override { return V3::UnitX(); }
    V3 second_derivative(double) const override { return V3::Zero(); }
    double closest(const V3&, double) const override { return 0.0; }
  } corner;
  const OneSided coarse = one_sided(corner, 1.0, 4e-4), fine = one_sided(corner, 1.0, 1e-4);
  EXPECT_GT((fine.d1_left - fine.d1_right).norm(), 0.15 * (coarse.d1_left - coarse.d1_right).norm() + 1e-8);
}

TEST(RelaxedBSplineCurve, ArcLengthParametrisation) {
  std::mt19937 rng(9);
  const auto b = random_walk(rng, 15);
  const auto c = make(b);
  // the length against fine chord sums in U, Richardson-extrapolated (the
  // chord error is O(h^2))
  auto chord = [&](int count) {
    double sum = 0.0;
    V3 prev = c.point_at_u(0.0);
    for (int k = 1; k <= count; ++k) {
      const V3 p = c.point_at_u(14.0 * k / count);
      sum += (p - prev).norm();
      prev = p;
    }
    return sum;
  };
  EXPECT_NEAR(c.length(), (4.0 * chord(200000) - chord(100000)) / 3.0, 1e-11);
  for (int k = 0; k <= 2000; ++k) {
    const double s = c.length() * k / 2000.0;
    ASSERT_NEAR(c.s_of_u(c.u_of_s(s)), s, 1e-12);
    ASSERT_NEAR(c.tangent(s).norm(), 1.0, 1e-12);
    // |dC/ds| = 1, by central differences
    if (s > 1e-4 && s < c.length() - 1e-4) {
      const double h = 1e-5;
      ASSERT_NEAR((c.position(s + h) - c.position(s - h)).norm() / (2 * h), 1.0, 1e-8) << "s = " << s;
    }
  }
  // the segment starts are the arc length of the pieces before them
  double sum = 0.0;
  for (std::size_t i = 0; i < c.segments(); ++i) {
    EXPECT_NEAR(c.segment_start(i), sum, 1e-12);
    sum = c.s_of_u(static_cast<double>(i + 1));
  }
  EXPECT_NEAR(sum, c.length(), 1e-12);
  // a finer table gives the same length: the quadrature has converged
  RelaxedBSplineCurve::Options fine;
  fine.subdivisions = 32;
  EXPECT_NEAR(make(b, fine).length(), c.length(), 1e-11);
}

TEST(RelaxedBSplineCurve, StraightLineAndDegenerateInputs) {
  // two points: a straight segment, uniformly parametrised
  const auto line = make({{0, 0, 0}, {0.3, 0.4, 0}});
  EXPECT_NEAR(line.length(), 0.5, 1e-15);
  EXPECT_LT((line.position(0.25) - V3(0.15, 0.2, 0)).norm(), 1e-14);
  EXPECT_LT((line.tangent(0.1) - V3(0.6, 0.8, 0)).norm(), 1e-14);
  EXPECT_LT(line.second_derivative(0.2).norm(), 1e-12);
  // collinear points: still straight, exactly
  const auto straight = make({{0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}, {0.5, 0, 0}});
  EXPECT_NEAR(straight.length(), 0.5, 1e-14);
  for (int k = 0; k <= 10; ++k) EXPECT_NEAR(straight.position(0.05 * k).x(), 0.05 * k, 1e-12);
  // duplicates are dropped; one distinct point is a zero-length curve
  RelaxedBSplineCurve point;
  ASSERT_TRUE(point.assign({{1, 2, 3}, {1, 2, 3}}));
  EXPECT_EQ(point.length(), 0.0);
  EXPECT_EQ(point.position(0.3), V3(1, 2, 3));
  EXPECT_EQ(point.closest(V3(0, 0, 0), 0.0), 0.0);
  EXPECT_EQ(point.closest(V3(0, 0, 0), kNaN), 0.0);
  const auto dup = make({{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 1, 0}});
  EXPECT_EQ(dup.segments(), 2u);
  RelaxedBSplineCurve bad;
  EXPECT_FALSE(bad.assign({}));
  EXPECT_FALSE(bad.assign({{0, 0, 0}, {kNaN, 0, 0}}));
  EXPECT_EQ(bad.length(), 0.0);
}

TEST(RelaxedBSplineCurve, GlobalClosestPointMatchesDenseBruteForce) {
  // 10,000 random queries over 10 random curves: half anywhere in the box,
  // half within 2 cm of the curve (where a foot point error shows undamped)
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> box(-0.5, 0.5), near(-0.02, 0.02), unit(0.0, 1.0);
  double max_excess = 0.0, max_shortfall = 0.0;
  for (int curve = 0; curve < 10; ++curve) {
    const auto b = random_polygon(rng, 4 + 3 * curve, 0.4);
    const auto c = make(b);
    const Oracle oracle(b);
    for (int q = 0; q < 1000; ++q) {
      V3 p;
      if (q % 2 == 0) {
        p = V3(box(rng), box(rng), box(rng));
      } else {
        p = c.position(unit(rng) * c.length()) + V3(near(rng), near(rng), near(rng));
      }
      const double s = c.closest(p, kNaN);
      ASSERT_GE(s, 0.0);
      ASSERT_LE(s, c.length());
      const double ours = (c.position(s) - p).norm();
      const double truth = oracle.distance(p, 500);
      max_excess = std::max(max_excess, ours - truth);
      max_shortfall = std::max(max_shortfall, truth - ours);
    }
  }
  RecordProperty("max_excess_m", std::to_string(max_excess));
  std::printf("closest point vs brute force: max excess %.3g m, max shortfall %.3g m\n", max_excess,
              max_shortfall);
  EXPECT_LE(max_excess, 1e-6);
  EXPECT_LE(max_shortfall, 1e-9) << "the oracle is never beaten by more than its own error";
}

TEST(RelaxedBSplineCurve, WarmStartedClosestPointIsExactNearTheHint) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> near(-0.005, 0.005);
  const auto b = random_polygon(rng, 25, 0.4);
  const auto c = make(b);
  const Oracle oracle(b);
  for (int k = 0; k < 1000; ++k) {
    const double s_true = c.length() * (k + 0.5) / 1000.0;
    const V3 p = c.position(s_true) + V3(near(rng), near(rng), near(rng));
    // the previous tick's answer: a little behind
    const double s = c.closest(p, std::max(0.0, s_true - 1e-4));
    ASSERT_LE(std::abs(s - s_true), 0.1 + 1e-9) << "stays in the window";
    // nothing within the window is closer than the answer
    for (int j = -200; j <= 200; ++j) {
      const double q = std::clamp(s_true + 0.1 * j / 200.0, 0.0, c.length());
      ASSERT_LE((c.position(s) - p).norm(), (c.position(q) - p).norm() + 1e-9) << "k = " << k;
    }
  }
}

TEST(RelaxedBSplineCurve, ConvexityBoundHoldsWhereItClaims) {
  // The nearer-basin check leaves out a piece when D(U) = |C(U) - p|^2 is
  // provably convex from the answer's piece to it. Wherever the bound says
  // so, D'' must be positive all over the piece; and near the curve it must
  // say so for most pieces, or the check searches them all again.
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> unit(0.0, 1.0), offset(-1.0, 1.0);
  int near_pieces = 0, near_convex = 0, claimed = 0;
  for (int curve = 0; curve < 5; ++curve) {
    const auto c = make(curve < 3 ? random_walk(rng, 12) : random_polygon(rng, 10, 0.3));
    const double m = static_cast<double>(c.pieces()) / static_cast<double>(c.segments());
    for (int q = 0; q < 200; ++q) {
      const double reach = q % 4 == 0 ? 0.1 : 0.005;  // some far, most a few mm off
      const double s = unit(rng) * c.length();
      const V3 p = c.position(s) + reach * V3(offset(rng), offset(rng), offset(rng));
      const std::size_t own = std::min(static_cast<std::size_t>(c.u_of_s(s) * m), c.pieces() - 1);
      for (std::size_t k = 0; k < c.pieces(); ++k) {
        if (curve < 3 && reach < 0.01 && k == own) {
          ++near_pieces;
          near_convex += c.provably_convex(k, p);
        }
        if (!c.provably_convex(k, p)) continue;
        ++claimed;
        for (int j = 0; j <= 40; ++j) {
          const double u = (static_cast<double>(k) + j / 40.0) / m;
          const bool left = j == 40;  // the piece's own segment at its end
          const double half_d2 = c.d1_at_u(u, left).squaredNorm() + (c.point_at_u(u) - p).dot(c.d2_at_u(u, left));
          ASSERT_GT(half_d2, 0.0) << "D''/2, curve " << curve << " piece " << k << " u " << u;
        }
      }
    }
  }
  std::printf("convexity bound: %d of %d answer pieces provably convex at <= 5 mm, %d claims checked\n",
              near_convex, near_pieces, claimed);
  EXPECT_GT(claimed, 1000);
  EXPECT_GT(near_convex, 0.9 * near_pieces);
}

// Straight legs sampled every <= 2 cm, as the straight_line planner makes them.
std::vector<V3> legs(const std::vector<V3>& corners, double spacing = 0.02) {
  std::vector<V3> b = {corners.front()};
  for (std::size_t i = 1; i < corners.size(); ++i) {
    const int steps = static_cast<int>(std::ceil((corners[i] - corners[i - 1]).norm() / spacing));
    for (int k = 1; k <= steps; ++k) b.push_back(corners[i - 1] + (corners[i] - corners[i - 1]) * k / steps);
  }
  return b;
}

TEST(RelaxedBSplineCurve, WarmStartedTrackingFindsTheBestPointInTheWindow) {
  // Each tick warm-started from the last answer, which must be the nearest
  // point of the window (dense sampling): a tool weaving up to 15 mm about
  // planner-like curves, and one cutting the corners of straight legs by
  // centimetres, where the nearest point passes to the next leg's basin
  // while the old basin is still a minimum (the stale-basin case, tick by tick).
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> leg(0.15, 0.25), turn(-1.0, 1.0);
  for (int curve = 0; curve < 6; ++curve) {
    std::vector<V3> tool_path;  // [m] the tool, every 0.5 mm
    RelaxedBSplineCurve c;
    if (curve < 3) {
      c = make(random_walk(rng, 15));
      for (double along = 0.0; along <= c.length(); along += 5e-4) {
        const double k = static_cast<double>(tool_path.size());
        tool_path.push_back(c.position(along) + 0.015 * V3(std::sin(0.031 * k), std::cos(0.023 * k),
                                                            std::sin(0.017 * k + 1.0)));
      }
    } else {
      std::vector<V3> corners = {V3(0.3, 0.0, 0.4)};
      V3 dir(1, 0, 0);
      for (int i = 0; i < 6; ++i) {
        dir = (dir + 1.5 * V3(turn(rng), turn(rng), 0.3 * turn(rng))).normalized();
        corners.push_back(corners.back() + leg(rng) * dir);
      }
      c = make(legs(corners));
      // through the legs' midpoints: a chord that cuts every corner
      for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
        const V3 from = 0.5 * (corners[i - 1] + corners[i]), to = 0.5 * (corners[i] + corners[i + 1]);
        const int steps = static_cast<int>((to - from).norm() / 5e-4);
        for (int k = 0; k < steps; ++k) tool_path.push_back(from + (to - from) * k / steps);
      }
    }
    double s = c.closest(tool_path.front(), kNaN);
    for (std::size_t tick = 0; tick < tool_path.size(); ++tick) {
      const V3& tool = tool_path[tick];
      const double hint = s;
      s = c.closest(tool, hint);
      const double found = (c.position(s) - tool).norm();
      ASSERT_LE(std::abs(s - hint), 0.1 + 1e-9);
      for (int j = -250; j <= 250; ++j) {
        const double q = std::clamp(hint + 0.1 * j / 250.0, 0.0, c.length());
        ASSERT_LE(found, (c.position(q) - tool).norm() + 1e-9) << "curve " << curve << " tick " << tick;
      }
    }
  }
}

TEST(RelaxedBSplineCurve, NewtonFailureFallsBackSafely) {
  // a quarter circle of control points, queried at its centre and on the
  // concave side, where D'' <= 0 near the hint and plain Newton would climb
  std::vector<V3> b;
  for (int k = 0; k <= 8; ++k) {
    const double a = 0.5 * M_PI * k / 8.0;
    b.emplace_back(0.1 * std::cos(a), 0.1 * std::sin(a), 0.0);
  }
  RelaxedBSplineCurve::Options o;
  o.window = 1.0;  // the whole curve: compare with the global oracle
  const auto c = make(b, o);
  const Oracle oracle(b);
  for (const V3& p : {V3(0, 0, 0), V3(0.01, 0.01, 0), V3(0.0, 0.0, 0.05), V3(0.05, 0.06, 0.0)}) {
    for (double hint : {0.0, 0.3 * c.length(), 0.5 * c.length(), c.length()}) {
      const double s = c.closest(p, hint);
      ASSERT_TRUE(std::isfinite(s));
      EXPECT_LE((c.position(s) - p).norm(), oracle.distance(p) + 1e-6) << p.transpose() << " hint " << hint;
    }
  }
}

// Out along y = 0, a U-turn, back along y = 0.02: the two branches 2 cm apart.
std::vector<V3> hairpin() {
  std::vector<V3> b;
  for (int k = 0; k <= 8; ++k) b.emplace_back(0.125 * k, 0.0, 0.0);
  for (int k = 8; k >= 0; --k) b.emplace_back(0.125 * k, 0.02, 0.0);
  return b;
}

TEST(RelaxedBSplineCurve, WindowedSearchKeepsItsBranchOnACurveThatApproachesItself) {
  const auto c = make(hairpin());
  const double half = 0.5 * c.length();
  // a tool on the outward leg drifting 13 mm towards the return leg (7 mm from it)
  const V3 p(0.5, 0.013, 0.0);
  const double windowed = c.closest(p, 0.49);
  EXPECT_NEAR(c.position(windowed).y(), 0.0, 1e-9) << "windowed: the outward branch";
  EXPECT_LT(windowed, half);
  const double global = c.closest(p, kNaN);
  EXPECT_NEAR(c.position(global).y(), 0.02, 1e-9) << "global: the nearer return branch";
  EXPECT_GT(global, half);

  // a whole run: the tool sweeps along the outward leg, weaving up to 15 mm
  // towards the other one; each tick is warm-started from the last answer
  double s = 0.0;
  for (int tick = 0; tick <= 1000; ++tick) {
    const double x = 0.05 + 0.7 * tick / 1000.0;  // where the legs are straight
    const V3 tool(x, 0.0075 + 0.0075 * std::sin(0.05 * tick), 0.0);
    const double next = c.closest(tool, s);
    ASSERT_LT(next, half) << "tick " << tick << ": jumped to the other branch";
    ASSERT_GE(next, s - 1e-3) << "tick " << tick << ": went backwards";
    ASSERT_NEAR(c.position(next).x(), x, 1e-6);
    s = next;
  }
  // a stale hint far from the tool: nothing near in the window, so relock
  EXPECT_NEAR(c.position(c.closest(V3(0.2, 0.0, 0.0), 1.5)).x(), 0.2, 1e-9);
  // with relock_distance 0 any better point outside the window wins
  RelaxedBSplineCurve::Options eager;
  eager.relock_distance = 0.0;
  const auto e = make(hairpin(), eager);
  EXPECT_GT(e.closest(p, 0.49), half);
}

TEST(RelaxedBSplineCurve, DoesNotStayBehindInAStaleBasinWhenTheToolCutsACorner) {
  // Seen in a run: the tool cut the corner at the via point and ended 6 mm
  // from the next leg, while the warm-started Newton stayed in the distance
  // minimum on the first leg 5 cm away (too little to relock), for good.
  const auto c = make(legs({{0.3069, 0.0, 0.4869}, {0.55, 0.0, 0.45}, {0.45, -0.4, 0.4}}));
  const V3 tool(0.5311, -0.0501, 0.4447);
  const double stale = 0.2281;
  // the stale answer is a genuine local minimum of the distance
  const double d_stale = (c.position(stale) - tool).norm();
  ASSERT_GT((c.position(stale - 2e-3) - tool).norm(), d_stale - 1e-5);
  ASSERT_GT((c.position(stale + 2e-3) - tool).norm(), d_stale - 1e-5);
  ASSERT_GT(d_stale, 0.045);
  const double s = c.closest(tool, stale);
  EXPECT_LT((c.position(s) - tool).norm(), 0.007);
  EXPECT_NEAR(s, c.closest(tool, kNaN), 1e-9) << "the best point in the window, here the global one";
}

TEST(RelaxedBSplinePlugin, BuildsThroughTheRegistry) {
  PluginRegistry registry({VSNET_BINARY_DIR "/plugins"});
  auto trajectory = registry.create_trajectory(
      "relaxed_bspline",
      registry.make_params(PluginKind::Trajectory, "relaxed_bspline", {{"window", "0.2"}}));
  Path path;
  path.waypoints = kPolygon;
  const Curve* built = test::build(*trajectory, path);
  ASSERT_NE(built, nullptr);
  const Curve& curve = *built;
  const auto direct = make(kPolygon);
  EXPECT_DOUBLE_EQ(curve.length(), direct.length());
  EXPECT_EQ(curve.position(0.1), direct.position(0.1));
  EXPECT_EQ(curve.closest(V3(0.45, 0.0, 0.45), kNaN), direct.closest(V3(0.45, 0.0, 0.45), kNaN));
  Path empty;
  PlanStatus status = PlanStatus::Ok;
  test::build(*trajectory, empty, &status);
  EXPECT_EQ(status, PlanStatus::InvalidInput);
  EXPECT_THROW(registry.make_params(PluginKind::Trajectory, "relaxed_bspline", {{"subdivisions", "0"}}),
               ParamError);
}

}  // namespace
}  // namespace vsnet
