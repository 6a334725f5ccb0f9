// The distance field of a moving world (issue 16): one hand-sized obstacle
// (a capsule of 4 cm radius, 12 cm long) moving 5 cm a camera frame on the
// default scenario's 2 cm workcell map (2 m x 2 m x 1.3 m: 100 x 100 x 65
// voxels, the ground, the base column, a box beside the path).
//   BM_FieldRebuild: what the runner did before, the whole map and its
//                    transform again (build_occupancy + DistanceField)
//   BM_FieldUpdate:  MovingObstacleMap::move + refresh (the voxels the hand
//                    left or entered, the slabs and columns that can change)
// Each iteration moves the hand one frame along a reach in and out, at the
// height of the dynamic scenes' hand (0.42 m) or low over the table (0.2 m),
// the second argument in cm. The counters say how much was recomputed.

#include <benchmark/benchmark.h>

#include "vsnet/world/moving_map.h"

namespace {

using namespace vsnet;

struct Workcell {
  OccupancySpec spec;
  std::vector<Obstacle> obstacles;
  explicit Workcell(double hand_height) {
    spec.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1.3));
    spec.voxel_size = 0.02;
    spec.robot_base = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d box = Eigen::Isometry3d::Identity(), hand = Eigen::Isometry3d::Identity();
    box.translation() = Eigen::Vector3d(0.45, 0.35, 0.15);
    hand.translation() = Eigen::Vector3d(0.95, -0.25, hand_height);
    hand.rotate(Eigen::AngleAxisd(1.5708, Eigen::Vector3d::UnitY()));  // along x, as in hand_enters_path
    obstacles.push_back({"side_box", {Shape::box(Eigen::Vector3d(0.2, 0.2, 0.3), box)}, false});
    obstacles.push_back({"hand", {Shape::capsule(0.04, 0.12, hand)}, true});
  }
};

// The hand's displacement at frame n: 5 cm a frame, 8 frames in, 8 back.
Eigen::Isometry3d frame_pose(long long n) {
  const long long phase = n % 16;
  const double reach = 0.05 * static_cast<double>(phase <= 8 ? phase : 16 - phase);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(-reach, 0.0, 0.0);
  return pose;
}

void BM_FieldRebuild(benchmark::State& state) {
  const Workcell cell(0.01 * static_cast<double>(state.range(0)));
  long long n = 0;
  for (auto _ : state) {
    std::vector<Obstacle> placed = cell.obstacles;
    state.PauseTiming();
    for (Shape& s : placed[1].shapes) s.pose = frame_pose(++n) * s.pose;
    state.ResumeTiming();
    const DistanceField field(build_occupancy(cell.spec, placed));
    benchmark::DoNotOptimize(field.squared_data().data());
  }
}
BENCHMARK(BM_FieldRebuild)->Arg(42)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_FieldUpdate(benchmark::State& state) {
  const Workcell cell(0.01 * static_cast<double>(state.range(0)));
  MovingObstacleMap map(cell.spec, cell.obstacles, {1});
  long long n = 0;
  double slabs = 0, recomputed = 0;
  for (auto _ : state) {
    map.move(1, frame_pose(++n));
    const IncrementalDistanceField::Work work = map.refresh();
    slabs += work.slabs;
    recomputed += static_cast<double>(work.recomputed);
    benchmark::DoNotOptimize(map.field().squared_data().data());
  }
  state.counters["slabs"] = benchmark::Counter(slabs, benchmark::Counter::kAvgIterations);
  state.counters["columns"] = benchmark::Counter(recomputed, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_FieldUpdate)->Arg(42)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace
