// Occupancy: conservative rasterisation against a GJK oracle, the lattice
// case, the ground, the robot base column, the OctoMap round trip.

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "vsnet/geometry/gjk.h"
#include "temp_dir.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/world/occupancy.h"

namespace vsnet {
namespace {

Eigen::AlignedBox3d voxel_box(const VoxelGrid& g, int i, int j, int k) {
  const Eigen::Vector3d min = g.origin() + g.voxel_size() * Eigen::Vector3d(i, j, k);
  return Eigen::AlignedBox3d(min, min + Eigen::Vector3d::Constant(g.voxel_size()));
}

// every marked voxel reaches the shape, every unmarked one stays out of it
// (GJK signed distance, to its precision)
void expect_conservative_and_tight(const Shape& shape) {
  VoxelGrid g(Eigen::Vector3d(-0.5, -0.5, -0.5), Eigen::Vector3d(0.5, 0.5, 0.5), 0.04);
  const std::int64_t marked = rasterise(shape, g);
  EXPECT_GT(marked, 0);
  const Eigen::Vector3i d = g.dims();
  int checked = 0;
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        const Eigen::AlignedBox3d b = voxel_box(g, i, j, k);
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.translation() = b.center();
        const double dist = gjk_distance(Shape::box(b.sizes(), pose), shape).distance;
        if (std::abs(dist) > 0.1) continue;  // far from the surface: obvious
        ++checked;
        if (g.occupied(i, j, k)) EXPECT_LT(dist, 1e-6) << to_string(shape.type) << " " << i << "," << j << "," << k;
        else EXPECT_GT(dist, -1e-6) << to_string(shape.type) << " " << i << "," << j << "," << k;
      }
  EXPECT_GT(checked, 100);
}

TEST(Occupancy, ShapesAgainstGjk) {
  const Eigen::Isometry3d tilted = make_pose({0.03, -0.02, 0.05}, {0.4, -0.7, 1.1});
  expect_conservative_and_tight(Shape::box(Eigen::Vector3d(0.3, 0.2, 0.45), tilted));
  expect_conservative_and_tight(Shape::cylinder(0.12, 0.5, tilted));
  expect_conservative_and_tight(Shape::cylinder(0.11, 0.37, make_pose({0.01, 0.02, 0.0}, {0, 0, 0})));
  expect_conservative_and_tight(Shape::sphere(0.17, tilted));
  expect_conservative_and_tight(Shape::capsule(0.08, 0.4, tilted));
}

// A tilted cylinder's voxels decided by the band's two exact tests (a
// separating plane, a witness point) are the voxels GJK decides for every
// band cube (the rule before them): the same grid, voxel for voxel, over
// random poles like scripts/random_clutter's, at 2 cm.
TEST(Occupancy, TiltedCylinderSameAsGjkOnEveryBandVoxel) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto sdf = [](const Eigen::Vector3d& p, double r, double hl) {
    const double radial = std::hypot(p.x(), p.y()) - r, axial = std::abs(p.z()) - hl;
    return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0)) + std::min(std::max(radial, axial), 0.0);
  };
  std::int64_t band = 0, occupied = 0;
  for (int pole = 0; pole < 24; ++pole) {
    const double r = 0.02 + 0.06 * u(rng), length = 0.1 + 0.9 * u(rng);
    const Eigen::Isometry3d pose =
        make_pose({0.5 * u(rng) - 0.25, 0.5 * u(rng) - 0.25, 0.4 + 0.2 * u(rng)},
                  {pole % 3 == 0 ? 1.5707963267948966 : 3.0 * u(rng), 3.0 * u(rng), 6.0 * u(rng)});
    const Shape s = Shape::cylinder(r, length, pose);
    VoxelGrid g(Eigen::Vector3d(-0.8, -0.8, 0.0), Eigen::Vector3d(0.8, 0.8, 1.0), 0.02);
    rasterise(s, g);
    const Eigen::Vector3i d = g.dims();
    for (int k = 0; k < d.z(); ++k)
      for (int j = 0; j < d.y(); ++j)
        for (int i = 0; i < d.x(); ++i) {
          // the cube shrunk by 1e-9 m as voxel_intersects() does (touching is not intersecting)
          const Eigen::AlignedBox3d v = voxel_box(g, i, j, k);
          const Eigen::AlignedBox3d b(v.min().array() + 1e-9, v.max().array() - 1e-9);
          const Eigen::Vector3d half = 0.5 * b.sizes();
          const double centre_sdf = sdf(pose.inverse() * b.center(), r, 0.5 * length);
          bool expected = centre_sdf <= 0.0;
          if (centre_sdf > 0.0 && centre_sdf < half.norm()) {
            ++band;
            Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
            at.translation() = b.center();
            expected = gjk_distance(Shape::box(2.0 * half, at), s).distance < 0.0;
          }
          occupied += expected;
          ASSERT_EQ(g.occupied(i, j, k), expected) << "pole " << pole << " voxel " << i << "," << j << "," << k;
        }
  }
  EXPECT_GT(band, 10000);
  EXPECT_GT(occupied, 10000);
}

// rasterise() and shape_voxels() decide the voxels far outside and deep
// inside a rotated box or a tilted cylinder from the centre alone (a
// prefilter with a 1 um margin); the rest go to voxel_intersects(). The
// grid is the one voxel_intersects() gives on every voxel: random poses
// (yawed like scripts/random_clutter's, and any rotation), shapes from
// thinner than a voxel to long poles, grids at 2 cm and 1.3 cm with an
// origin off the lattice, also shapes that leave the grid.
TEST(Occupancy, PrefilterSameAsTestingEveryVoxel) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::int64_t marked = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const double vs = trial % 2 == 0 ? 0.02 : 0.013;
    VoxelGrid g(Eigen::Vector3d(-0.41, -0.437, 0.003), Eigen::Vector3d(0.4, 0.4, 0.6), vs);
    const Eigen::Vector3d rpy = trial % 4 < 2 ? Eigen::Vector3d(0.0, 0.0, 6.3 * u(rng))
                                              : Eigen::Vector3d(3.0 * u(rng), 3.0 * u(rng), 6.3 * u(rng));
    const Eigen::Isometry3d pose = make_pose({0.6 * u(rng) - 0.3, 0.6 * u(rng) - 0.3, 0.6 * u(rng)},
                                             {trial % 8 == 1 ? 1.5707963267948966 : rpy.x(), rpy.y(), rpy.z()});
    const double thin = trial % 5 == 0 ? 0.1 : 1.0;  // some thinner than a voxel
    const Shape s = trial % 3 == 0 ? Shape::box(Eigen::Vector3d(0.01 + 0.3 * thin * u(rng), 0.01 + 0.3 * u(rng),
                                                                0.01 + 0.3 * u(rng)), pose)
                                   : Shape::cylinder(0.005 + 0.08 * thin * u(rng), 0.05 + 0.9 * u(rng), pose);
    std::vector<std::int64_t> expected;
    const Eigen::Vector3i d = g.dims();
    for (int k = 0; k < d.z(); ++k)
      for (int j = 0; j < d.y(); ++j)
        for (int i = 0; i < d.x(); ++i)
          if (voxel_intersects(voxel_box(g, i, j, k), s)) expected.push_back(g.index(i, j, k));
    ASSERT_EQ(shape_voxels(s, g), expected) << "trial " << trial;
    VoxelGrid r = g;
    ASSERT_EQ(rasterise(s, r), std::int64_t(expected.size())) << "trial " << trial;
    marked += std::int64_t(expected.size());
  }
  EXPECT_GT(marked, 50000);
}

TEST(Occupancy, BoxOnTheLatticeMapsOneToOne) {
  VoxelGrid g(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1), 0.02);
  // [0.1, 0.3] x [-0.2, 0] x [0, 0.144]: faces on voxel faces except the top
  const Shape box = Shape::box(Eigen::Vector3d(0.2, 0.2, 0.144), make_pose({0.2, -0.1, 0.072}, {0, 0, 0}));
  EXPECT_EQ(rasterise(box, g), 10 * 10 * 8);  // 0.144 / 0.02 = 7.2 -> 8 layers
  EXPECT_TRUE(g.occupied(55, 40, 0));
  EXPECT_FALSE(g.occupied(54, 40, 0));  // touches the face x = 0.1 only
  EXPECT_FALSE(g.occupied(55, 40, 8));
}

TEST(Occupancy, GroundAndBaseColumn) {
  OccupancySpec spec;
  spec.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1.3));
  spec.voxel_size = 0.02;
  spec.ground = true;
  spec.robot_base = make_pose({0.3, 0.1, 0.0}, {0, 0, 0.5});
  const VoxelGrid g = build_occupancy(spec, {});
  EXPECT_TRUE(g.floor_occupied());
  // no workspace layer lost to the ground: only the base column is occupied at k = 0
  const Eigen::Vector3i base = g.voxel_of(Eigen::Vector3d(0.3, 0.1, 0.01));
  EXPECT_TRUE(g.occupied(base.x(), base.y(), 0));
  EXPECT_FALSE(g.occupied(0, 0, 0));
  // the column: r 0.09 up to z 0.14
  const Eigen::Vector3i top = g.voxel_of(Eigen::Vector3d(0.3, 0.1, 0.13));
  EXPECT_TRUE(g.occupied(top.x(), top.y(), top.z()));
  const Eigen::Vector3i above = g.voxel_of(Eigen::Vector3d(0.3, 0.1, 0.15));
  EXPECT_FALSE(g.occupied(above.x(), above.y(), above.z()));
  const Eigen::Vector3i side = g.voxel_of(Eigen::Vector3d(0.3 + 0.11, 0.1, 0.05));
  EXPECT_FALSE(g.occupied(side.x(), side.y(), side.z()));
  // the field sees the ground below the grid
  const DistanceField f(g);
  EXPECT_NEAR(f.distance(Eigen::Vector3d(-0.8, -0.8, 0.31)), 0.32, 1e-9);

  // a map reaching below the ground marks those layers
  spec.bounds.min().z() = -0.1;
  spec.robot_base.reset();
  const VoxelGrid below = build_occupancy(spec, {});
  for (int k = 0; k < below.dims().z(); ++k)
    EXPECT_EQ(below.occupied(7, 9, k), k < 5) << k;
  // no ground: nothing
  spec.ground = false;
  const VoxelGrid none = build_occupancy(spec, {});
  EXPECT_EQ(none.count_occupied(), 0);
  EXPECT_FALSE(none.floor_occupied());
}

TEST(Occupancy, OctreeRoundTrip) {
  OccupancySpec spec;
  spec.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-0.5, -0.5, 0), Eigen::Vector3d(0.5, 0.5, 0.6));
  spec.voxel_size = 0.02;
  spec.ground = false;
  Obstacle obstacle{"things", {Shape::box(Eigen::Vector3d(0.2, 0.1, 0.3), make_pose({0.1, 0, 0.2}, {0.3, 0, 0.2})),
                               Shape::sphere(0.07, make_pose({-0.2, 0.2, 0.3}, {0, 0, 0}))}};
  const VoxelGrid g = build_occupancy(spec, {obstacle});
  const std::string path = (test::temp_dir("occupancy_roundtrip") / "roundtrip.bt").string();
  write_octree(g, path);
  // the .bt comes back as one box per (pruned) leaf; rasterised, the same voxels
  Obstacle scan{"scan", load_octomap_boxes(path)};
  EXPECT_FALSE(scan.shapes.empty());
  const VoxelGrid back = build_occupancy(spec, {scan});
  EXPECT_EQ(back.data(), g.data());
  std::remove(path.c_str());
  EXPECT_THROW(write_octree(g, "/nonexistent-dir/x.bt"), std::runtime_error);
}

}  // namespace
}  // namespace vsnet
