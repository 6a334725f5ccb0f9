// Closed-form capsule distances against Bullet's GJK (the oracle) on random
// separated pairs, and known penetration depths.

#include <gtest/gtest.h>

#include <iomanip>
#include <random>

#include "vsnet/geometry/distance.h"
#include "vsnet/geometry/gjk.h"

namespace vsnet {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

Vector3d any_perpendicular_for_test(const Vector3d& d) {
  return d.cross(std::abs(d.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY()).normalized();
}

class RandomShapes {
 public:
  explicit RandomShapes(unsigned seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  Isometry3d pose() {
    Isometry3d T = Isometry3d::Identity();
    Eigen::Quaterniond q(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = Vector3d(uniform(-0.4, 0.4), uniform(-0.4, 0.4), uniform(-0.4, 0.4));
    return T;
  }
  Shape make(Shape::Type type) {
    switch (type) {
      case Shape::Type::Sphere: return Shape::sphere(uniform(0.01, 0.15), pose());
      case Shape::Type::Capsule: return Shape::capsule(uniform(0.01, 0.1), uniform(0.0, 0.4), pose());
      case Shape::Type::Box:
        return Shape::box(Vector3d(uniform(0.02, 0.4), uniform(0.02, 0.4), uniform(0.02, 0.4)), pose());
      case Shape::Type::Cylinder: return Shape::cylinder(uniform(0.01, 0.2), uniform(0.02, 0.5), pose());
    }
    return {};
  }

 private:
  std::mt19937 rng_;
};

void expect_agreement_with_gjk(Shape::Type other_type, unsigned seed) {
  RandomShapes random(seed);
  int separated = 0;
  double worst = 0.0;
  for (int trial = 0; separated < 1000 && trial < 100000; ++trial) {
    const Shape capsule = random.make(Shape::Type::Capsule);
    const Shape other = random.make(other_type);
    const DistanceResult oracle = gjk_distance(capsule, other);
    if (oracle.distance < 1e-3) continue;  // separated pairs only
    ++separated;
    const DistanceResult mine = capsule_shape(to_capsule(capsule, Isometry3d::Identity()), other);
    worst = std::max(worst, std::abs(mine.distance - oracle.distance));
    ASSERT_NEAR(mine.distance, oracle.distance, 1e-6) << "trial " << trial;
    // the witnesses realise the distance and lie on the surfaces
    ASSERT_NEAR((mine.point_a - mine.point_b).norm(), mine.distance, 1e-9);
    const DistanceResult check_b =
        capsule_shape(Capsule{mine.point_b, mine.point_b, 0.0}, other);
    ASSERT_NEAR(check_b.distance, 0.0, 1e-9);
  }
  EXPECT_EQ(separated, 1000);
  ::testing::Test::RecordProperty("worst_abs_error_m", std::to_string(worst));
  std::printf("capsule-%s: worst |closed form - GJK| over 1000 pairs = %.3g m\n",
              to_string(other_type), worst);
}

TEST(CapsuleDistance, SphereAgreesWithGjk) { expect_agreement_with_gjk(Shape::Type::Sphere, 1); }
TEST(CapsuleDistance, CapsuleAgreesWithGjk) { expect_agreement_with_gjk(Shape::Type::Capsule, 2); }
TEST(CapsuleDistance, BoxAgreesWithGjk) { expect_agreement_with_gjk(Shape::Type::Box, 3); }
// Bullet's GJK stops early on the cylinder's curved support (seen up to
// 1.5e-5 m too far, with the exact cylinder and with a 4096-gon prism hull
// alike), while its result is always an upper bound (realised by witness
// points). So: the closed form must never exceed GJK, stay within 2e-5 of it,
// and agree to 1e-6 with an independent oracle, a golden-section search of
// the point-to-cylinder distance along the segment.
double point_cylinder(const Vector3d& p, double radius, double half_length) {
  const double dr = std::hypot(p.x(), p.y()) - radius, dz = std::abs(p.z()) - half_length;
  const double outside = std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
  return outside > 0.0 ? outside : std::max(dr, dz);
}

TEST(CapsuleDistance, CylinderAgreesWithGjkAndGoldenSection) {
  RandomShapes random(4);
  int separated = 0;
  double worst_gjk = 0.0, worst_golden = 0.0;
  for (int trial = 0; separated < 1000 && trial < 100000; ++trial) {
    const Shape capsule = random.make(Shape::Type::Capsule);
    const Shape cyl = random.make(Shape::Type::Cylinder);
    const DistanceResult oracle = gjk_distance(capsule, cyl);
    if (oracle.distance < 1e-3) continue;
    ++separated;
    const Capsule c = to_capsule(capsule, Isometry3d::Identity());
    const DistanceResult mine = capsule_shape(c, cyl);
    ASSERT_LE(mine.distance, oracle.distance + 1e-9) << "trial " << trial;
    ASSERT_NEAR(mine.distance, oracle.distance, 2e-5) << "trial " << trial;
    worst_gjk = std::max(worst_gjk, oracle.distance - mine.distance);
    // golden section on f(t) = dist(cylinder, segment(t)), convex in t
    const Isometry3d inv = cyl.pose.inverse();
    auto f = [&](double t) {
      return point_cylinder(inv * (c.a + t * (c.b - c.a)), cyl.radius, 0.5 * cyl.length) - c.radius;
    };
    double lo = 0.0, hi = 1.0;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int it = 0; it < 200; ++it) {
      const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
      if (f(m1) < f(m2)) hi = m2; else lo = m1;
    }
    const double golden = std::min({f(0.5 * (lo + hi)), f(0.0), f(1.0)});
    worst_golden = std::max(worst_golden, std::abs(mine.distance - golden));
    ASSERT_NEAR(mine.distance, golden, 1e-6) << "trial " << trial;
    ASSERT_NEAR((mine.point_a - mine.point_b).norm(), mine.distance, 1e-9);
  }
  EXPECT_EQ(separated, 1000);
  std::printf("capsule-cylinder: worst GJK - closed form = %.3g m, |closed form - golden| = %.3g m\n",
              worst_gjk, worst_golden);
}

// The golden-section oracle at any sign: the signed distance of a solid
// cylinder is convex inside too, so f is convex along the segment.
double golden_cylinder(const Capsule& c, const Isometry3d& pose, double radius, double half_length) {
  const Isometry3d inv = pose.inverse();
  auto f = [&](double t) { return point_cylinder(inv * (c.a + t * (c.b - c.a)), radius, half_length) - c.radius; };
  double lo = 0.0, hi = 1.0;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 200; ++it) {
    const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
    if (f(m1) < f(m2)) hi = m2; else lo = m1;
  }
  return std::min({f(0.5 * (lo + hi)), f(0.0), f(1.0)});
}

// capsule_cylinder's closed form beside the cylinder (capsule_cylinder_side)
// against the iteration alone and the golden section, on random pairs at any
// sign: separated, penetrating, point capsules, capsules parallel to the
// axis (exactly and within 1e-9 rad), pairs nearest at a rim or an end face.
TEST(CapsuleDistance, CylinderClosedFormAgreesWithTheIterationAtAnySign) {
  RandomShapes random(11);
  int side = 0, penetrating = 0, parallel = 0;
  double worst_iterative = 0.0, worst_golden = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Shape cyl = random.make(Shape::Type::Cylinder);
    const double half_length = 0.5 * cyl.length;
    const Vector3d axis = cyl.pose.linear().col(2);
    Shape capsule = random.make(Shape::Type::Capsule);
    const int kind = trial % 5;
    if (kind == 1) capsule.length = 0.0;  // a sphere
    if (kind == 2 || kind == 3) {  // along the axis, beside or inside it
      Eigen::Matrix3d R = cyl.pose.linear();
      if (kind == 3) R = Eigen::AngleAxisd(1e-9, any_perpendicular_for_test(axis)) * R;
      capsule.pose.linear() = R;
      ++parallel;
    }
    const Capsule c = to_capsule(capsule, Isometry3d::Identity());
    const DistanceResult mine = capsule_cylinder(c, cyl.pose, cyl.radius, half_length);
    const DistanceResult iterative = capsule_cylinder_iterative(c, cyl.pose, cyl.radius, half_length);
    const double golden = golden_cylinder(c, cyl.pose, cyl.radius, half_length);
    DistanceResult probe;
    bool exact = false;
    const Vector3d ha = axis * half_length;
    const double lower =
        capsule_cylinder_side(c, cyl.pose.translation() - ha, cyl.pose.translation() + ha, cyl.radius, probe, exact);
    side += exact;
    // the enclosing capsule's distance bounds the cylinder's from below, and is it when exact
    ASSERT_LE(lower, golden + 1e-12) << "trial " << trial << " exact " << exact << " kind " << kind << std::setprecision(17) << " lower " << lower << " golden " << golden << " mine " << mine.distance << " iter " << iterative.distance;
    if (exact) ASSERT_EQ(lower, probe.distance) << "trial " << trial;
    if (mine.distance < 0.0) ++penetrating;
    worst_iterative = std::max(worst_iterative, std::abs(mine.distance - iterative.distance));
    worst_golden = std::max(worst_golden, std::abs(mine.distance - golden));
    ASSERT_NEAR(mine.distance, iterative.distance, 1e-12) << "trial " << trial;
    ASSERT_NEAR(mine.distance, golden, 1e-12) << "trial " << trial << std::setprecision(17) << " a " << (cyl.pose.inverse() * c.a).transpose() << " b " << (cyl.pose.inverse() * c.b).transpose() << " r " << c.radius << " R " << cyl.radius << " h " << half_length;
    if (mine.distance > 0.0) {
      // the witnesses realise the distance, the obstacle's lies on the cylinder
      ASSERT_NEAR((mine.point_a - mine.point_b).norm(), mine.distance, 1e-12) << "trial " << trial;
      const Vector3d local = cyl.pose.inverse() * mine.point_b;
      ASSERT_NEAR(point_cylinder(local, cyl.radius, half_length), 0.0, 1e-12) << "trial " << trial;
      ASSERT_NEAR((mine.normal - iterative.normal).norm(), 0.0, 1e-6) << "trial " << trial;
    }
  }
  // every branch was exercised
  EXPECT_GT(side, 2000);
  EXPECT_GT(penetrating, 1000);
  EXPECT_GT(parallel, 5000);
  std::printf("capsule-cylinder: %d of 20000 pairs closed form, %d penetrating; worst |closed form - "
              "iteration| = %.3g m, |closed form - golden| = %.3g m\n",
              side, penetrating, worst_iterative, worst_golden);
}

TEST(CapsuleDistance, CylinderKnownDistances) {
  // axis z, radius 0.1, half length 0.5
  const Isometry3d pose = Isometry3d::Identity();
  DistanceResult side;
  bool exact = false;
  const Vector3d top(0, 0, 0.5), bottom(0, 0, -0.5);
  // a horizontal capsule beside it: the closed form, gap 0.3 - 0.1 - 0.02
  const Capsule beside{Vector3d(0.3, -0.2, 0.1), Vector3d(0.3, 0.2, 0.1), 0.02};
  capsule_cylinder_side(beside, bottom, top, 0.1, side, exact);
  ASSERT_TRUE(exact);
  EXPECT_NEAR(side.distance, 0.18, 1e-15);
  EXPECT_NEAR(capsule_cylinder(beside, pose, 0.1, 0.5).distance, 0.18, 1e-15);
  EXPECT_NEAR(side.point_b.x(), 0.1, 1e-15);
  // parallel to the axis, beside it: the iteration, the same gap
  const Capsule vertical{Vector3d(0.3, 0, -0.2), Vector3d(0.3, 0, 0.2), 0.02};
  capsule_cylinder_side(vertical, bottom, top, 0.1, side, exact);
  EXPECT_FALSE(exact);
  EXPECT_NEAR(capsule_cylinder(vertical, pose, 0.1, 0.5).distance, 0.18, 1e-12);
  // a sphere off the top rim: nearest at the rim, not on the enclosing
  // capsule's hemisphere (which is nearer: sqrt(0.3^2 + 0.1^2) - 0.1)
  const Capsule off_rim{Vector3d(0.2, 0, 0.6), Vector3d(0.2, 0, 0.6), 0.01};
  capsule_cylinder_side(off_rim, bottom, top, 0.1, side, exact);
  EXPECT_FALSE(exact);
  EXPECT_NEAR(capsule_cylinder(off_rim, pose, 0.1, 0.5).distance, std::sqrt(0.02) - 0.01, 1e-12);
  // a capsule crossing over the top face: nearest inside the face
  const Capsule over{Vector3d(-0.3, 0.05, 0.55), Vector3d(0.3, 0.05, 0.55), 0.01};
  capsule_cylinder_side(over, bottom, top, 0.1, side, exact);
  EXPECT_FALSE(exact);
  EXPECT_NEAR(capsule_cylinder(over, pose, 0.1, 0.5).distance, 0.04, 1e-12);
  // through the side, its core 0.04 inside the surface: penetrating by 0.04 + 0.02
  const Capsule through{Vector3d(0.06, -0.3, 0.0), Vector3d(0.06, 0.3, 0.0), 0.02};
  capsule_cylinder_side(through, bottom, top, 0.1, side, exact);
  EXPECT_FALSE(exact);
  EXPECT_NEAR(capsule_cylinder(through, pose, 0.1, 0.5).distance, -0.06, 1e-12);
}

// Segments within 1e-7 rad of parallel: segment_segment used to take an end
// of the first for s there, up to |d1| sin(angle) too far (4e-9 m here at
// 1e-8 rad: a capsule pair reported apart by more than it is). Against a
// golden section over s of the exact point-segment distance.
TEST(CapsuleDistance, NearlyParallelSegmentsGetTheirTrueDistance) {
  auto point_segment = [](const Vector3d& p, const Vector3d& a, const Vector3d& b) {
    const Vector3d d = b - a;
    const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (p - (a + t * d)).norm();
  };
  double worst = 0.0;
  for (double angle : {1e-6, 1e-7, 3e-8, 1e-8, 1e-9, 1e-10, 1e-11, 1e-13, 0.0}) {
    for (double sign : {1.0, -1.0}) {
      for (double tilt : {0.0, 0.7}) {  // in the plane of the offset, or out of it
        const Vector3d p1(0, 0, 0), q1(0.4, 0, 0);
        const Vector3d dir(std::cos(angle), sign * std::sin(angle) * std::cos(tilt), sign * std::sin(angle) * std::sin(tilt));
        const Vector3d p2(-0.2, 0.01, 0.0), q2 = p2 + 0.8 * dir;
        double s = 0.0, t = 0.0;
        const double mine = std::sqrt(segment_segment(p1, q1, p2, q2, s, t));
        double lo = 0.0, hi = 1.0;
        const double g = 0.5 * (std::sqrt(5.0) - 1.0);
        auto f = [&](double u) { return point_segment(p1 + u * (q1 - p1), p2, q2); };
        for (int it = 0; it < 200; ++it) {
          const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
          if (f(m1) < f(m2)) hi = m2; else lo = m1;
        }
        const double oracle = std::min({f(0.5 * (lo + hi)), f(0.0), f(1.0)});
        worst = std::max(worst, std::abs(mine - oracle));
        EXPECT_NEAR(mine, oracle, 1e-12) << "angle " << angle << " sign " << sign << " tilt " << tilt;
        // and (s, t) realises it
        EXPECT_NEAR(((p1 + s * (q1 - p1)) - (p2 + t * (q2 - p2))).norm(), mine, 1e-15);
      }
    }
  }
  std::printf("nearly parallel segments: worst |segment_segment - golden| = %.3g m\n", worst);
}

TEST(CapsuleDistance, GroundAgreesWithGjkOnAThickSlab) {
  RandomShapes random(5);
  // the half space z <= 0, as a slab far larger than the capsules
  Isometry3d slab_pose = Isometry3d::Identity();
  slab_pose.translation() = Vector3d(0, 0, -5.0);
  const Shape slab = Shape::box(Vector3d(100, 100, 10), slab_pose);
  for (int i = 0; i < 1000; ++i) {
    Shape capsule = random.make(Shape::Type::Capsule);
    capsule.pose.translation().z() = random.uniform(0.3, 1.0);
    const DistanceResult mine = capsule_ground(to_capsule(capsule, Isometry3d::Identity()));
    ASSERT_GT(mine.distance, 0.0);
    ASSERT_NEAR(mine.distance, gjk_distance(capsule, slab).distance, 1e-6);
  }
}

TEST(CapsuleDistance, PenetrationDepths) {
  const Capsule c{Vector3d(-0.1, 0, 0.02), Vector3d(0.1, 0, 0.02), 0.05};
  // ground: lowest point at z = -0.03
  EXPECT_NEAR(capsule_ground(c).distance, -0.03, 1e-12);
  // sphere centred 0.06 above the axis, radius 0.04: depth 0.03
  EXPECT_NEAR(capsule_sphere(c, Vector3d(0.05, 0, 0.08), 0.04).distance, -0.03, 1e-12);
  // crossing capsule 0.07 above: depth 0.05 + 0.03 - 0.07
  const Capsule d{Vector3d(0, -0.1, 0.09), Vector3d(0, 0.1, 0.09), 0.03};
  EXPECT_NEAR(capsule_capsule(c, d).distance, -0.01, 1e-12);
  // box whose top face is at z = 0.0: the axis is 0.02 above it, depth 0.03
  Isometry3d box_pose = Isometry3d::Identity();
  box_pose.translation() = Vector3d(0, 0, -0.1);
  const DistanceResult on_box = capsule_box(c, box_pose, Vector3d(0.5, 0.5, 0.1));
  EXPECT_NEAR(on_box.distance, -0.03, 1e-12);
  EXPECT_NEAR(on_box.normal.z(), 1.0, 1e-12);
  // axis 0.03 inside the box's +x face (the segment's end is inside)
  Isometry3d side = Isometry3d::Identity();
  side.translation() = Vector3d(0.17, 0, 0.02);
  const DistanceResult into_side = capsule_box(c, side, Vector3d(0.1, 0.5, 0.5));
  EXPECT_NEAR(into_side.distance, -0.08, 1e-12);  // end 0.03 deep + radius
  EXPECT_NEAR(into_side.normal.x(), -1.0, 1e-12);
  // cylinder: axis z, radius 0.05, the capsule end 0.02 inside its side
  Isometry3d cyl = Isometry3d::Identity();
  cyl.translation() = Vector3d(0.13, 0, 0);
  EXPECT_NEAR(capsule_cylinder(c, cyl, 0.05, 0.2).distance, -0.02 - 0.05, 1e-9);
}

TEST(CapsuleDistance, AabbContainsShape) {
  RandomShapes random(6);
  for (Shape::Type type : {Shape::Type::Sphere, Shape::Type::Capsule, Shape::Type::Box,
                           Shape::Type::Cylinder}) {
    for (int i = 0; i < 200; ++i) {
      const Shape s = random.make(type);
      const Eigen::AlignedBox3d box = world_aabb(s);
      // the GJK distance from each face plane region: a probe capsule just
      // outside the box never touches the shape
      for (int axis = 0; axis < 3; ++axis) {
        for (double side : {-1.0, 1.0}) {
          Vector3d p = box.center();
          p[axis] = side > 0 ? box.max()[axis] + 1e-6 : box.min()[axis] - 1e-6;
          Isometry3d probe_pose = Isometry3d::Identity();
          probe_pose.translation() = p;
          EXPECT_GE(gjk_distance(Shape::sphere(1e-7, probe_pose), s).distance, -1e-9);
        }
      }
    }
  }
}

}  // namespace
}  // namespace vsnet
