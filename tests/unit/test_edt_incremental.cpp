// The incremental distance field against the full transform and brute force:
// random voxel edits on random grids, and obstacles moved about a map.

#include <gtest/gtest.h>

#include <random>

#include "edt_oracle.h"
#include "vsnet/world/incremental_field.h"
#include "vsnet/world/moving_map.h"

namespace vsnet {
namespace {

VoxelGrid free_grid(int nx, int ny, int nz, bool floor) {
  const double vs = 0.1;
  VoxelGrid g(Eigen::Vector3d(0.3, -0.2, 0.0), Eigen::Vector3d(0.3 + nx * vs, -0.2 + ny * vs, nz * vs), vs);
  g.set_floor_occupied(floor);
  return g;
}

// One random edit of `field`'s occupancy: a box filled or emptied, a few
// voxels flipped, or (rarely) everything set or cleared.
void random_edit(std::mt19937& rng, IncrementalDistanceField& field) {
  const Eigen::Vector3i d = field.grid().dims();
  std::uniform_int_distribution<int> kind(0, 19);
  const int what = kind(rng);
  if (what == 0 || what == 1) {  // everything
    for (std::int64_t v = 0; v < field.grid().size(); ++v) field.set_occupied(v, what == 0 && v % 7 == 0);
    return;
  }
  if (what < 8) {  // a few voxels anywhere
    std::uniform_int_distribution<std::int64_t> any(0, field.grid().size() - 1);
    std::bernoulli_distribution on(0.5);
    for (int n = 0; n < 1 + what; ++n) field.set_occupied(any(rng), on(rng));
    return;
  }
  // a box of up to a third of each axis, set or cleared
  Eigen::Vector3i lo, hi;
  for (int a = 0; a < 3; ++a) {
    std::uniform_int_distribution<int> at(0, d[a] - 1), len(0, std::max(0, d[a] / 3));
    lo[a] = at(rng);
    hi[a] = std::min(d[a] - 1, lo[a] + len(rng));
  }
  const bool set = what % 2 == 0;
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) field.set_occupied(field.grid().index(i, j, k), set);
}

TEST(IncrementalField, StartsEqualToTheFullTransform) {
  std::mt19937 rng(1);
  VoxelGrid g = free_grid(23, 17, 11, true);
  std::bernoulli_distribution occ(0.02);
  for (auto& b : g.data()) b = occ(rng);
  const IncrementalDistanceField field(g);
  EXPECT_EQ(field.field().squared_data(), DistanceField(g).squared_data());
  EXPECT_EQ(field.field().squared_data(), brute_force(g));
}

TEST(IncrementalField, RandomEditsEqualFullTransformAndBruteForce) {
  std::mt19937 rng(20261216);
  std::uniform_int_distribution<int> small(1, 21);
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // small grids of any shape (a line, a plane, rows shorter than the
    // 16-lane scans), some larger ones that are sparse
    const bool big = trial % 8 == 0;
    const int nx = big ? 37 : small(rng), ny = big ? 29 : small(rng), nz = big ? 33 : small(rng);
    IncrementalDistanceField field(free_grid(nx, ny, nz, trial % 3 != 0));
    for (int round = 0; round < 25; ++round) {
      random_edit(rng, field);
      if (round % 4 == 3) random_edit(rng, field);  // two edits in one refresh
      field.refresh();
      const VoxelGrid now = field.grid();
      ASSERT_EQ(field.field().squared_data(), DistanceField(now).squared_data())
          << "trial " << trial << " round " << round << " dims " << nx << "x" << ny << "x" << nz;
      if (!big || round % 8 == 0) {
        ASSERT_EQ(field.field().squared_data(), brute_force(now)) << "trial " << trial << " round " << round;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 500);
}

TEST(IncrementalField, RefreshWithoutChangeDoesNothing) {
  VoxelGrid g = free_grid(20, 20, 20, true);
  g.set_occupied(4, 5, 6);
  IncrementalDistanceField field(g);
  field.set_occupied(g.index(4, 5, 6), true);  // already so
  const IncrementalDistanceField::Work work = field.refresh();
  EXPECT_EQ(work.slabs, 0);
  EXPECT_EQ(work.recomputed, 0);
  EXPECT_EQ(field.field().squared_data(), DistanceField(g).squared_data());
}

// With the ground under it, a voxel set near the floor changes the field
// only close by: far columns are not recomputed (and the result is exact).
TEST(IncrementalField, ALocalChangeRecomputesOnlyNearbyColumns) {
  VoxelGrid g = free_grid(60, 60, 30, true);
  IncrementalDistanceField field(g);
  field.set_occupied(g.index(10, 10, 2), true);
  const IncrementalDistanceField::Work work = field.refresh();
  EXPECT_EQ(work.slabs, 1);
  EXPECT_GT(work.recomputed, 0);
  // the voxel is nearer than the floor only within about 2 * sqrt(3 * 30)
  // voxels across: a small part of the 3600 columns
  EXPECT_LT(work.recomputed, 3600 / 4);
  EXPECT_EQ(field.field().squared_data(), brute_force(field.grid()));
}

// ---- obstacles moved about a map

Obstacle named(std::string name, std::vector<Shape> shapes) { return Obstacle{std::move(name), std::move(shapes), true}; }

Eigen::Isometry3d random_pose(std::mt19937& rng, const Eigen::Isometry3d& from, double step) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Isometry3d pose = from;
  pose.translation() += step * Eigen::Vector3d(n(rng), n(rng), n(rng));
  pose.rotate(Eigen::AngleAxisd(2.0 * step * n(rng), Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized()));
  return pose;
}

std::vector<Obstacle> placed(std::vector<Obstacle> obstacles, const std::vector<Eigen::Isometry3d>& poses) {
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    for (Shape& s : obstacles[i].shapes) s.pose = poses[i] * s.pose;
  return obstacles;
}

TEST(MovingObstacleMap, RandomMovesEqualTheFullMapAndTransform) {
  OccupancySpec spec;
  spec.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-0.3, -0.25, 0.0), Eigen::Vector3d(0.34, 0.3, 0.4));
  spec.voxel_size = 0.02;
  spec.robot_base = Eigen::Isometry3d::Identity();
  auto at = [](double x, double y, double z) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() = Eigen::Vector3d(x, y, z);
    return p;
  };
  std::vector<Obstacle> obstacles{
      {"table", {Shape::box(Eigen::Vector3d(0.2, 0.3, 0.1), at(0.15, 0.0, 0.05))}, false},
      named("ball", {Shape::sphere(0.05, at(-0.1, 0.1, 0.2))}),
      named("hand", {Shape::capsule(0.03, 0.1, at(0.1, -0.1, 0.25))}),
      named("arm", {Shape::cylinder(0.04, 0.2, at(0.0, 0.15, 0.3)), Shape::sphere(0.05, at(0.0, 0.15, 0.2))}),
      named("crate", {Shape::box(Eigen::Vector3d(0.08, 0.06, 0.1), at(0.2, 0.2, 0.15))})};
  MovingObstacleMap map(spec, obstacles, {1, 2, 3, 4});
  std::vector<Eigen::Isometry3d> poses(obstacles.size(), Eigen::Isometry3d::Identity());
  std::mt19937 rng(16);
  std::uniform_int_distribution<int> which(1, 4);
  std::bernoulli_distribution jump(0.1);
  for (int step = 0; step < 120; ++step) {
    // one to three obstacles move per frame: mostly a few cm, sometimes far
    // (out of the map, into another obstacle or the table)
    for (int n = 0; n < 1 + step % 3; ++n) {
      const int index = which(rng);
      poses[index] = random_pose(rng, poses[index], jump(rng) ? 0.2 : 0.02);
      map.move(index, poses[index]);
    }
    map.refresh();
    const VoxelGrid full = build_occupancy(spec, placed(obstacles, poses));
    ASSERT_EQ(map.grid().data(), full.data()) << "step " << step;
    ASSERT_EQ(map.field().squared_data(), DistanceField(full).squared_data()) << "step " << step;
    if (step % 10 == 0) ASSERT_EQ(map.field().squared_data(), brute_force(full)) << "step " << step;
  }
}

TEST(MovingObstacleMap, AHandMovingAcrossTheWorkcell) {
  // the default scenario's map: 2 m x 2 m x 1.3 m at 2 cm, the ground, the
  // base column, a box beside the path; a hand (capsule of 4 cm radius)
  // reaches in by 5 cm a frame and back
  OccupancySpec spec;
  spec.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1.3));
  spec.robot_base = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d box = Eigen::Isometry3d::Identity(), hand = Eigen::Isometry3d::Identity();
  box.translation() = Eigen::Vector3d(0.45, 0.35, 0.15);
  hand.translation() = Eigen::Vector3d(0.95, -0.25, 0.42);
  hand.rotate(Eigen::AngleAxisd(1.5708, Eigen::Vector3d::UnitY()));
  const std::vector<Obstacle> obstacles{{"side_box", {Shape::box(Eigen::Vector3d(0.2, 0.2, 0.3), box)}, false},
                                        named("hand", {Shape::capsule(0.04, 0.12, hand)})};
  MovingObstacleMap map(spec, obstacles, {1});
  std::vector<Eigen::Isometry3d> poses(2, Eigen::Isometry3d::Identity());
  for (int frame = 1; frame <= 16; ++frame) {
    const double reach = 0.05 * (frame <= 8 ? frame : 16 - frame);
    poses[1].translation() = Eigen::Vector3d(-reach, 0.0, 0.01 * (frame % 3));
    map.move(1, poses[1]);
    const IncrementalDistanceField::Work work = map.refresh();
    EXPECT_GT(work.slabs, 0);
    const VoxelGrid full = build_occupancy(spec, placed(obstacles, poses));
    ASSERT_EQ(map.grid().data(), full.data()) << "frame " << frame;
    ASSERT_EQ(map.field().squared_data(), DistanceField(full).squared_data()) << "frame " << frame;
  }
}

TEST(MovingObstacleMap, RefusesAnObstacleThatDoesNotMove) {
  OccupancySpec spec;
  spec.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.2, 0.2, 0.2));
  const std::vector<Obstacle> obstacles{{"a", {Shape::sphere(0.03)}, false}, named("b", {Shape::sphere(0.03)})};
  MovingObstacleMap map(spec, obstacles, {1});
  EXPECT_THROW(map.move(0, Eigen::Isometry3d::Identity()), std::invalid_argument);
  EXPECT_THROW(MovingObstacleMap(spec, obstacles, {2}), std::invalid_argument);
}

}  // namespace
}  // namespace vsnet
