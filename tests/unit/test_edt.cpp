// The exact squared EDT against brute force, and the metric queries.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "edt_oracle.h"
#include "vsnet/world/distance_field.h"

namespace vsnet {
namespace {

VoxelGrid random_grid(std::mt19937& rng, int nx, int ny, int nz, double density, double vs = 0.1) {
  VoxelGrid g(Eigen::Vector3d(-0.3, 0.2, 0.0), Eigen::Vector3d(-0.3 + nx * vs, 0.2 + ny * vs, nz * vs), vs);
  std::bernoulli_distribution occ(density);
  for (auto& b : g.data()) b = occ(rng);
  return g;
}

TEST(VoxelGrid, DimsAndIndexing) {
  VoxelGrid g(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1.3), 0.02);
  EXPECT_EQ(g.dims(), Eigen::Vector3i(100, 100, 65));
  EXPECT_EQ(g.voxel_of(Eigen::Vector3d(-1, -1, 0)), Eigen::Vector3i(0, 0, 0));
  EXPECT_EQ(g.voxel_of(Eigen::Vector3d(0.0101, -0.999, 1.299)), Eigen::Vector3i(50, 0, 64));
  EXPECT_TRUE(g.centre(Eigen::Vector3i(0, 0, 0)).isApprox(Eigen::Vector3d(-0.99, -0.99, 0.01)));
  EXPECT_FALSE(g.inside(Eigen::Vector3i(100, 0, 0)));
  EXPECT_THROW(VoxelGrid(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 0.0), std::invalid_argument);
  EXPECT_THROW(VoxelGrid(Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero(), 0.1), std::invalid_argument);
}

// A table-top map's occupancy (650 kB) comes in 2 MB pages (one page fault
// in a fresh process, not ~160; large_buffer.h), free throughout, also when
// the memory of a dirtied grid is handed out again; grids below 256 kB stay
// on the heap.
TEST(VoxelGrid, LargeGridsAreFreeAndInHugePageBlocks) {
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  for (int round = 0; round < 3; ++round) {
    VoxelGrid g(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1.3), 0.02);
    ASSERT_EQ(g.data().size(), 650000u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(g.data().data()) % kHuge, 0u) << "round " << round;
    EXPECT_EQ(g.count_occupied(), 0) << "round " << round;
    for (auto& b : g.data()) b = 1;  // dirty it for the next round
    const VoxelGrid copy = g;
    EXPECT_EQ(copy.count_occupied(), 650000);
  }
  VoxelGrid small(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(1.0), 0.02);  // 125 kB
  EXPECT_EQ(small.count_occupied(), 0);
  small.set_occupied(3, 4, 5);
  EXPECT_EQ(small.count_occupied(), 1);
}

TEST(Edt, RandomGridsEqualBruteForce) {
  std::mt19937 rng(20240501);
  std::uniform_int_distribution<int> dim(1, 40);
  std::uniform_real_distribution<double> density(0.0005, 0.3);
  for (int trial = 0; trial < 60; ++trial) {
    // mostly small grids (brute force is cubic), some up to 40^3
    const bool big = trial % 10 == 0;
    const int nx = big ? 40 : dim(rng) / 2 + 1, ny = big ? 33 : dim(rng) / 2 + 1,
              nz = big ? 40 : dim(rng) / 2 + 1;
    VoxelGrid g = random_grid(rng, nx, ny, nz, big ? 0.002 : density(rng));
    g.set_floor_occupied(trial % 3 == 0);
    const auto expected = brute_force(g);
    const DistanceField f(g, 1 + trial % 3);
    ASSERT_EQ(f.squared_data(), expected) << "trial " << trial << " dims " << nx << "x" << ny << "x" << nz;
  }
}

TEST(Edt, AnisotropicBounds) {
  std::mt19937 rng(7);
  for (const Eigen::Vector3i d : {Eigen::Vector3i(40, 3, 1), Eigen::Vector3i(1, 37, 2),
                                  Eigen::Vector3i(2, 1, 40), Eigen::Vector3i(40, 40, 1),
                                  Eigen::Vector3i(1, 1, 40), Eigen::Vector3i(5, 40, 9)}) {
    for (bool floor : {false, true}) {
      VoxelGrid g = random_grid(rng, d.x(), d.y(), d.z(), 0.05);
      g.set_floor_occupied(floor);
      EXPECT_EQ(DistanceField(g).squared_data(), brute_force(g)) << d.transpose();
    }
  }
}

TEST(Edt, SingleOccupiedVoxel) {
  VoxelGrid g(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.7, 0.5), 0.1);
  g.set_occupied(3, 2, 1);
  const DistanceField f(g);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 10; ++i)
        EXPECT_EQ(f.squared_voxels(i, j, k), (i - 3) * (i - 3) + (j - 2) * (j - 2) + (k - 1) * (k - 1));
  EXPECT_NEAR(f.distance_at(Eigen::Vector3i(9, 6, 4)), 0.1 * std::sqrt(36 + 16 + 9), 1e-12);
}

TEST(Edt, EmptyMapIsFarEverywhere) {
  VoxelGrid g(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 1.0, 1.0), 0.1);
  const DistanceField f(g);
  for (std::int32_t v : f.squared_data()) EXPECT_EQ(v, DistanceField::kFar);
  const double far = f.distance(Eigen::Vector3d(0.5, 0.5, 0.5));
  EXPECT_TRUE(std::isfinite(far));
  EXPECT_GT(far, 1000.0);
  EXPECT_TRUE(f.gradient(Eigen::Vector3d(0.5, 0.5, 0.5)).isZero());
  // the floor alone: the height of the centre plus half a voxel
  g.set_floor_occupied(true);
  const DistanceField floor(g);
  EXPECT_EQ(floor.squared_voxels(4, 4, 0), 1);
  EXPECT_EQ(floor.squared_voxels(4, 4, 9), 100);
}

TEST(Edt, OccupancyAtTheBorder) {
  VoxelGrid g(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.9, 1.1, 1.3), 0.1);
  const Eigen::Vector3i d = g.dims();
  g.set_occupied(0, 0, 0);
  g.set_occupied(d.x() - 1, d.y() - 1, d.z() - 1);
  g.set_occupied(d.x() - 1, 0, 5);
  g.set_occupied(4, d.y() - 1, 0);
  EXPECT_EQ(DistanceField(g).squared_data(), brute_force(g));
  // a full face
  VoxelGrid face(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.9, 1.1, 1.3), 0.1);
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j) face.set_occupied(d.x() - 1, j, k);
  const DistanceField f(face);
  for (int i = 0; i < d.x(); ++i) EXPECT_EQ(f.squared_voxels(i, 3, 4), (d.x() - 1 - i) * (d.x() - 1 - i));
}

TEST(Edt, FullyOccupied) {
  VoxelGrid g(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, 0.5, 0.5), 0.1);
  for (auto& b : g.data()) b = 1;
  const DistanceField f(g);
  for (std::int32_t v : f.squared_data()) EXPECT_EQ(v, 0);
}

TEST(Edt, TrilinearDistanceAndGradient) {
  // a wall at x = 0 (voxel 0): distance grows linearly in x
  VoxelGrid g(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.5, 0.5), 0.1);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 5; ++j) g.set_occupied(0, j, k);
  const DistanceField f(g);
  // at voxel centres it is the transform itself
  EXPECT_NEAR(f.distance(Eigen::Vector3d(0.35, 0.25, 0.25)), 0.3, 1e-12);
  // between centres, linear in x; gradient +x
  EXPECT_NEAR(f.distance(Eigen::Vector3d(0.42, 0.13, 0.31)), 0.37, 1e-12);
  EXPECT_TRUE(f.gradient(Eigen::Vector3d(0.42, 0.13, 0.31)).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  // clamped outside: constant beyond the last centre
  EXPECT_NEAR(f.distance(Eigen::Vector3d(5.0, 0.25, 0.25)), 0.9, 1e-12);
  EXPECT_NEAR(f.gradient(Eigen::Vector3d(5.0, 0.25, 0.25)).x(), 0.0, 1e-12);
  // finite differences of the interpolant
  std::mt19937 rng(3);
  VoxelGrid r = random_grid(rng, 12, 9, 7, 0.05);
  const DistanceField fr(r);
  std::uniform_real_distribution<double> ux(-0.25, 0.85), uy(0.25, 1.05), uz(0.05, 0.65);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
    const Eigen::Vector3d grad = fr.gradient(p);
    for (int a = 0; a < 3; ++a) {
      const double h = 1e-6;
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[a] = h;
      const double fd = (fr.distance(p + e) - fr.distance(p - e)) / (2 * h);
      EXPECT_NEAR(grad[a], fd, 1e-5) << p.transpose() << " axis " << a;
    }
  }
}

// Long lines with few obstacles (deep stacks, long pops), rows shorter than
// the 16 lanes of the lockstep scan and partial last groups of columns.
TEST(Edt, LongSparseLinesEqualBruteForce) {
  std::mt19937 rng(99);
  for (const Eigen::Vector3i d : {Eigen::Vector3i(130, 121, 4), Eigen::Vector3i(203, 3, 3),
                                  Eigen::Vector3i(3, 200, 3), Eigen::Vector3i(17, 150, 2),
                                  Eigen::Vector3i(150, 17, 3), Eigen::Vector3i(33, 31, 120)}) {
    for (int variant = 0; variant < 4; ++variant) {
      VoxelGrid g = random_grid(rng, d.x(), d.y(), d.z(), variant < 2 ? 0.0002 : 0.003);
      if (g.count_occupied() == 0) g.set_occupied(d.x() / 3, d.y() - 1, d.z() / 2);
      g.set_floor_occupied(variant % 2 == 1);
      const auto expected = brute_force(g);
      EXPECT_EQ(DistanceField(g, 1).squared_data(), expected) << d.transpose() << " variant " << variant;
      EXPECT_EQ(DistanceField(g, 2).squared_data(), expected) << d.transpose() << " variant " << variant;
    }
  }
}

// Grids so long that the lockstep scan's float separator would not be exact
// (squared extent >= 2^24) go through the scalar scan: the same field.
TEST(Edt, LinesTooLongForTheFloatSeparatorEqualBruteForce) {
  std::mt19937 rng(5);
  for (const Eigen::Vector3i d : {Eigen::Vector3i(4200, 3, 2), Eigen::Vector3i(2, 4200, 3),
                                  Eigen::Vector3i(3, 2, 4200)}) {
    for (int variant = 0; variant < 2; ++variant) {
      VoxelGrid g = random_grid(rng, d.x(), d.y(), d.z(), 0.0005);
      if (g.count_occupied() == 0) g.set_occupied(d.x() / 3, d.y() / 2, d.z() / 2);
      g.set_floor_occupied(variant == 1);
      EXPECT_EQ(DistanceField(g).squared_data(), brute_force(g)) << d.transpose() << " variant " << variant;
    }
  }
}

// Obstacles in a few small boxes: most rows of a slab, whole slabs above
// the boxes and whole tiles of 16 columns hold no obstacle, which the passes
// skip (an empty slab is filled, a row of "none" in every lane of the
// lockstep scan is passed over), next to rows where only some lanes do. The
// z pass's groups of 64 columns run across the ends of y-rows (nx not a
// multiple of 16). Every kernel (ctest's .scalar / .avx2 runs), 1-3 threads.
TEST(Edt, ClusteredObstaclesWithEmptyRowsAndSlabsEqualBruteForce) {
  std::mt19937 rng(1931);
  for (const Eigen::Vector3i d : {Eigen::Vector3i(37, 23, 29), Eigen::Vector3i(70, 9, 40), Eigen::Vector3i(5, 80, 33),
                                  Eigen::Vector3i(100, 7, 20), Eigen::Vector3i(1, 1, 50), Eigen::Vector3i(64, 1, 30)}) {
    for (int variant = 0; variant < 6; ++variant) {
      VoxelGrid g = random_grid(rng, d.x(), d.y(), d.z(), 0.0);
      const int boxes = 1 + variant % 3;
      for (int b = 0; b < boxes; ++b) {
        // a box of up to 4 voxels a side, low in the grid (the slabs above stay empty)
        std::uniform_int_distribution<int> x(0, d.x() - 1), y(0, d.y() - 1), z(0, std::max(0, d.z() / 2 - 1)),
            side(1, 4);
        const int x0 = x(rng), y0 = y(rng), z0 = z(rng), sx = side(rng), sy = side(rng), sz = side(rng);
        for (int k = z0; k < std::min(d.z(), z0 + sz); ++k)
          for (int j = y0; j < std::min(d.y(), y0 + sy); ++j)
            for (int i = x0; i < std::min(d.x(), x0 + sx); ++i) g.set_occupied(i, j, k);
      }
      g.set_floor_occupied(variant >= 3);
      const auto expected = brute_force(g);
      for (int threads = 1; threads <= 3; ++threads)
        ASSERT_EQ(DistanceField(g, threads).squared_data(), expected)
            << d.transpose() << " variant " << variant << " threads " << threads;
    }
  }
}

TEST(Edt, ThreadsGiveTheSameField) {
  std::mt19937 rng(11);
  VoxelGrid g = random_grid(rng, 64, 50, 37, 0.01);
  g.set_floor_occupied(true);
  const auto one = DistanceField(g, 1).squared_data();
  EXPECT_EQ(DistanceField(g, 2).squared_data(), one);
  EXPECT_EQ(DistanceField(g, 5).squared_data(), one);
}

}  // namespace
}  // namespace vsnet
