// Trajectory polyline: arc length, derivatives, and the closest point checked
// against a brute-force oracle, including the branch-keeping window.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "stage_harness.h"

#include "vsnet/plugin/plugin_registry.h"

namespace vsnet {
namespace {

class PolylineTest : public ::testing::Test {
 protected:
  PluginRegistry registry_{{VSNET_BINARY_DIR "/plugins"}};

  test::BuiltTrajectory build(const std::vector<Eigen::Vector3d>& points,
                              std::vector<std::pair<std::string, std::string>> params = {}) {
    test::BuiltTrajectory built{registry_.create_trajectory(
        "polyline", registry_.make_params(PluginKind::Trajectory, "polyline", params))};
    Path path;
    path.waypoints = points;
    EXPECT_EQ(built.build(path), PlanStatus::Ok);
    return built;
  }
};

// The oracle: the smallest distance from p to any segment.
double brute_force_distance(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Eigen::Vector3d d = pts[i + 1] - pts[i];
    const double t = std::clamp((p - pts[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (pts[i] + t * d - p).norm());
  }
  return best;
}

TEST_F(PolylineTest, ArcLengthPositionAndDerivatives) {
  auto t = build({{0, 0, 0}, {0.3, 0, 0}, {0.3, 0.4, 0}, {0.3, 0.4, 0}, {0.3, 0.4, 1.2}});
  const Curve& c = t->curve();
  EXPECT_DOUBLE_EQ(c.length(), 1.9);  // the duplicate point adds nothing
  EXPECT_TRUE(c.position(0.3).isApprox(Eigen::Vector3d(0.3, 0, 0)));
  EXPECT_TRUE(c.position(0.5).isApprox(Eigen::Vector3d(0.3, 0.2, 0)));
  EXPECT_TRUE(c.position(1.9).isApprox(Eigen::Vector3d(0.3, 0.4, 1.2)));
  EXPECT_TRUE(c.position(5.0).isApprox(Eigen::Vector3d(0.3, 0.4, 1.2)));
  EXPECT_TRUE(c.position(-1.0).isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(c.tangent(0.1).isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(c.tangent(0.3).isApprox(Eigen::Vector3d(0, 1, 0)));  // a corner belongs to the next leg
  EXPECT_TRUE(c.tangent(1.9).isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_EQ(c.second_derivative(0.5), Eigen::Vector3d::Zero());
}

TEST_F(PolylineTest, SinglePointAndEmptyPaths) {
  auto t = build({{1, 2, 3}, {1, 2, 3}});
  EXPECT_EQ(t->curve().length(), 0.0);
  EXPECT_EQ(t->curve().position(0.5), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(t->curve().closest(Eigen::Vector3d(0, 0, 0), 0.0), 0.0);
  // fewer than 2 waypoints never reach a trajectory (TrajectoryInput's
  // guarantee); a path of coincident points is a curve of length 0, above
  Path empty;
  EXPECT_EQ(t->build(empty), PlanStatus::InvalidInput);
}

TEST_F(PolylineTest, GlobalClosestPointMatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 2 + trial % 20; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
    auto t = build(pts);
    const Curve& c = t->curve();
    for (int k = 0; k < 40; ++k) {
      const Eigen::Vector3d p(u(rng), u(rng), u(rng));
      const double s = c.closest(p, std::nan(""));
      ASSERT_GE(s, 0.0);
      ASSERT_LE(s, c.length());
      EXPECT_NEAR((c.position(s) - p).norm(), brute_force_distance(pts, p), 1e-12);
    }
  }
}

TEST_F(PolylineTest, WindowedClosestPointIsExactWithinTheWindow) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 30; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  auto t = build(pts, {{"window", "0.1"}});
  const Curve& c = t->curve();
  for (int k = 0; k < 500; ++k) {
    // a point near the curve, with the hint at its true foot point
    const double s_true = c.length() * (k + 0.5) / 500.0;
    const Eigen::Vector3d p = c.position(s_true) + 0.002 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double s = c.closest(p, s_true);
    ASSERT_LE(std::abs(s - s_true), 0.1 + 1e-12) << "stays in the window";
    // nothing in the window is closer than the answer
    for (int j = -100; j <= 100; ++j) {
      const double q = std::clamp(s_true + 0.1 * j / 100.0, 0.0, c.length());
      ASSERT_LE((c.position(s) - p).norm(), (c.position(q) - p).norm() + 1e-12);
    }
  }
}

TEST_F(PolylineTest, KeepsItsBranchOnAPathThatComesBackCloseToItself) {
  // out along y = 0 for 1 m, back along y = 0.01
  auto t = build({{0, 0, 0}, {1, 0, 0}, {1, 0.01, 0}, {0, 0.01, 0}});
  const Curve& c = t->curve();
  // a tool on the outward leg drifting 6 mm towards the return leg
  const Eigen::Vector3d p(0.5, 0.006, 0);
  EXPECT_NEAR(c.closest(p, 0.49), 0.5, 1e-12) << "windowed: the outward branch";
  EXPECT_NEAR(c.closest(p, std::nan("")), 1.51, 1e-12) << "global: the nearer return branch";
  // a stale hint far from the tool: the window finds nothing near, so relock
  EXPECT_NEAR(c.closest(Eigen::Vector3d(0.2, 0.0, 0), 1.0), 0.2, 1e-12);
  // with relock_distance 0 any better point outside the window wins
  auto eager = build({{0, 0, 0}, {1, 0, 0}, {1, 0.01, 0}, {0, 0.01, 0}}, {{"relock_distance", "0"}});
  EXPECT_NEAR(eager->curve().closest(p, 0.49), 1.51, 1e-12);
}

}  // namespace
}  // namespace vsnet
