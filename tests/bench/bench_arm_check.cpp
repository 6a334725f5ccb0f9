// Whole-arm checking: forward kinematics of the capsules, one configuration
// against 10 primitives (a shelf of boxes, posts, balls), a 0.5 rad motion,
// and an OctoMap-sized world of boxes through the AABB tree.
// The kernel argument: 0 scalar, 1 AVX2, 2 AVX-512 (falling back to narrower
// ones on CPUs without them; the label says which ran).
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "vsnet/model/robot_model.h"
#include "vsnet/planning/arm_checker.h"

#include "../unit/panda_fixture.h"
#include "../unit/scene_fixture.h"
#include "bench_percentiles.h"

namespace {

using vsnet::Obstacle;
using vsnet::RobotModel;
using vsnet::Shape;
using vsnet::planning::ArmChecker;
using vsnet::planning::CheckerOptions;

const RobotModel& panda() {
  static const RobotModel model = panda_fixture::panda();
  return model;
}

using scene_fixture::at;

// A shelf in front of the robot (two sides, three boards, a back), two
// posts and two balls: 10 primitives of three types.
std::vector<Obstacle> ten_primitives() {
  std::vector<Obstacle> scene = scene_fixture::shelf({0.9, 0.2, 0.5, 0.9});
  auto add = [&](const std::string& name, const Shape& shape) { scene.push_back({name, {shape}}); };
  add("post_a", Shape::cylinder(0.04, 1.2, at(-0.4, 0.5, 0.6)));
  add("post_b", Shape::cylinder(0.04, 1.2, at(-0.4, -0.5, 0.6)));
  add("ball_a", Shape::sphere(0.08, at(0.2, 0.6, 1.0)));
  add("ball_b", Shape::sphere(0.08, at(0.2, -0.6, 0.3)));
  return scene;
}

const char* kernel_of(int arg) { return arg == 0 ? "scalar" : arg == 1 ? "avx2" : "avx512"; }

std::vector<Eigen::VectorXd> random_configurations(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) {
      const auto& l = panda().limits()[i];
      q[i] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
    }
    out.push_back(q);
  }
  return out;
}

ArmChecker make_checker(const std::vector<Obstacle>& scene, int kernel) {
  CheckerOptions options;
  options.kernel = kernel_of(kernel);
  return ArmChecker(panda(), Eigen::Isometry3d::Identity(), scene, options);
}

// The timed loop: config_free at 1 cm over 4096 random configurations
// (`seed`), as they come; returns how many were free.
long long time_config_free(benchmark::State& state, ArmChecker& checker, unsigned seed) {
  const auto qs = random_configurations(4096, seed);
  std::size_t k = 0;
  long long free = 0;
  for (auto _ : state) free += checker.config_free(qs[k++ & 4095], 0.01);
  return free;
}

// Random configurations as they come (about half collide: the early exits count).
void BM_ConfigFree10Primitives(benchmark::State& state) {
  ArmChecker checker = make_checker(ten_primitives(), static_cast<int>(state.range(0)));
  const long long free = time_config_free(state, checker, 1);
  state.SetLabel(std::string(checker.kernel_name()) + ", free " +
                 std::to_string(100 * free / std::max<long long>(1, state.iterations())) + " %");
}
BENCHMARK(BM_ConfigFree10Primitives)->Arg(0)->Arg(1)->Arg(2);

// Only configurations that are free: every capsule against every primitive.
void BM_ConfigFree10PrimitivesFreeOnly(benchmark::State& state) {
  ArmChecker checker = make_checker(ten_primitives(), static_cast<int>(state.range(0)));
  std::vector<Eigen::VectorXd> free;
  for (const auto& q : random_configurations(20000, 2))
    if (checker.config_free(q, 0.01) && free.size() < 4096) free.push_back(q);
  std::size_t k = 0;
  const long long exact_before = checker.stats().exact_calls;
  for (auto _ : state) benchmark::DoNotOptimize(checker.config_free(free[k++ % free.size()], 0.01));
  state.counters["exact_per_check"] =
      static_cast<double>(checker.stats().exact_calls - exact_before) / std::max<long long>(1, state.iterations());
  state.SetLabel(checker.kernel_name());
}
BENCHMARK(BM_ConfigFree10PrimitivesFreeOnly)->Arg(0)->Arg(1)->Arg(2);

// The same without the self-collision pairs (what they cost).
void BM_ConfigFree10PrimitivesFreeOnlyNoSelf(benchmark::State& state) {
  CheckerOptions options;
  options.self_collision = false;
  ArmChecker checker(panda(), Eigen::Isometry3d::Identity(), ten_primitives(), options);
  ArmChecker reference = make_checker(ten_primitives(), 2);
  std::vector<Eigen::VectorXd> free;
  for (const auto& q : random_configurations(20000, 2))
    if (reference.config_free(q, 0.01) && free.size() < 4096) free.push_back(q);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(checker.config_free(free[k++ % free.size()], 0.01));
  state.SetLabel(checker.kernel_name());
}
BENCHMARK(BM_ConfigFree10PrimitivesFreeOnlyNoSelf);

void BM_Clearance10Primitives(benchmark::State& state) {
  ArmChecker checker = make_checker(ten_primitives(), static_cast<int>(state.range(0)));
  const auto qs = random_configurations(4096, 3);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(checker.clearance(qs[k++ & 4095]));
  state.SetLabel(checker.kernel_name());
}
BENCHMARK(BM_Clearance10Primitives)->Arg(0)->Arg(2);

// Free 0.5 rad edges (joint-space length) between free configurations.
void BM_MotionFree05Rad(benchmark::State& state) {
  ArmChecker checker = make_checker(ten_primitives(), static_cast<int>(state.range(0)));
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> edges;
  for (const auto& qa : random_configurations(40000, 5)) {
    if (edges.size() >= 512) break;
    Eigen::VectorXd dq(7);
    for (int i = 0; i < 7; ++i) dq[i] = g(rng);
    const Eigen::VectorXd qb = qa + 0.5 * dq.normalized();
    if (checker.config_free(qa, 0.01) && checker.motion_free(qa, qb, 0.01)) edges.emplace_back(qa, qb);
  }
  const long long before = checker.stats().configurations;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& e = edges[k++ % edges.size()];
    benchmark::DoNotOptimize(checker.motion_free(e.first, e.second, 0.01));
  }
  state.counters["configs_per_edge"] =
      static_cast<double>(checker.stats().configurations - before) / std::max<long long>(1, state.iterations());
  state.SetLabel(checker.kernel_name());
}
BENCHMARK(BM_MotionFree05Rad)->Arg(0)->Arg(2);

void BM_CapsuleForwardKinematics(benchmark::State& state) {
  vsnet::planning::ArmKinematics kin(panda(), Eigen::Isometry3d::Identity());
  vsnet::Poses poses(panda().links().size());
  std::vector<double> ends(6 * kin.capsule_count());
  const int n = kin.capsule_count();
  const vsnet::planning::CapsuleFrame frame{&ends[0], &ends[n], &ends[2 * n], &ends[3 * n], &ends[4 * n], &ends[5 * n]};
  const auto qs = random_configurations(4096, 6);
  std::size_t k = 0;
  for (auto _ : state) {
    kin.capsule_ends(qs[k++ & 4095].data(), poses, frame);
    benchmark::DoNotOptimize(ends.data());
  }
}
BENCHMARK(BM_CapsuleForwardKinematics);

// An OctoMap-like world: 4000 boxes of 2 cm in a slab beside the robot (the AABB tree).
void BM_ConfigFreeVoxelWorld(benchmark::State& state) {
  Obstacle voxels{"octomap", {}};
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 100; ++j)
      voxels.shapes.push_back(Shape::box({0.02, 0.02, 0.02}, at(0.3 + 0.02 * i, -1.0 + 0.02 * j, 0.1)));
  ArmChecker checker = make_checker({voxels}, 2);
  time_config_free(state, checker, 7);
}
BENCHMARK(BM_ConfigFreeVoxelWorld);

}  // namespace

namespace {
// What the robot costs without a world: kinematics, ground, the self pairs.
void BM_ConfigFreeNoObstacles(benchmark::State& state) {
  ArmChecker checker = make_checker({}, 2);
  time_config_free(state, checker, 8);
}
BENCHMARK(BM_ConfigFreeNoObstacles);
}  // namespace

#include "vsnet/planning/panda_ik.h"

namespace {
using vsnet::planning::JointVector7;
using vsnet::planning::PandaIk;

vsnet::Frame tcp() { return scene_fixture::hand_tcp(panda()); }

std::vector<Eigen::Isometry3d> reachable_poses(const PandaIk& ik) {
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& q : random_configurations(256, 9)) poses.push_back(ik.forward(JointVector7(q)));
  return poses;
}

// A tool pose, q7 swept over 32 values: every solution (about 30-60 each).
void BM_PandaIkSweep32(benchmark::State& state) {
  const PandaIk ik(panda(), Eigen::Isometry3d::Identity(), tcp());
  const auto poses = reachable_poses(ik);
  std::size_t k = 0, solutions = 0;
  for (auto _ : state) solutions += ik.solve(poses[k++ & 255]).size();
  state.counters["solutions"] = static_cast<double>(solutions) / std::max<std::size_t>(1, k);
}
BENCHMARK(BM_PandaIkSweep32);

// One q7: up to 8 candidates, verified.
void BM_PandaIkOneQ7(benchmark::State& state) {
  const PandaIk ik(panda(), Eigen::Isometry3d::Identity(), tcp());
  const auto poses = reachable_poses(ik);
  std::vector<JointVector7> out;
  std::size_t k = 0;
  for (auto _ : state) {
    out.clear();
    ik.solve_with_q7(poses[k++ & 255], 0.3, {}, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_PandaIkOneQ7);
}  // namespace

#include <algorithm>
#include <chrono>

#include "vsnet/planning/arm_world_query.h"
#include "vsnet/planning/rrt_connect.h"

namespace {
using vsnet::planning::ArmWorldQuery;
using vsnet::planning::RrtConnect;
using vsnet::planning::RrtOptions;
using vsnet::planning::RrtResult;

// Plan from the ready pose (or the other compartment) to the free IK goals of
// a horizontal tool pose in a compartment; a new seed every iteration; the
// median of planning + simplification over the iterations, and the success rate.
void BM_RrtConnectShelf(benchmark::State& state) {
  const std::vector<Obstacle> scene = scene_fixture::planner_shelf();  // test_rrt_connect's
  ArmChecker checker = make_checker(scene, 2);
  const PandaIk ik(panda(), Eigen::Isometry3d::Identity(), tcp());
  const double margin = 0.005;
  auto goals_at = [&](double x, double y, double z) {
    std::vector<Eigen::VectorXd> goals;
    for (const JointVector7& q : ik.solve(scene_fixture::facing_shelf(Eigen::Vector3d(x, y, z))))
      if (checker.config_free(Eigen::VectorXd(q), margin)) goals.emplace_back(q);
    return goals;
  };
  const auto lower = goals_at(0.6, 0.0, 0.47), upper = goals_at(0.55, 0.1, 0.85);
  const Eigen::VectorXd ready = panda_fixture::ready();
  // problem 0: ready -> lower compartment; 1: ready -> upper; 2: lower -> upper (board in between)
  const int problem = static_cast<int>(state.range(0));
  const Eigen::VectorXd start = problem == 2 ? lower.front() : ready;
  const auto& goals = problem == 0 ? lower : upper;
  ArmWorldQuery planner_world(checker);
  RrtConnect planner(planner_world, panda().limits());
  std::vector<double> times_us;
  long long solved = 0, iterations = 0, edges = 0, motions = 0;
  double planning_us = 0.0, length = 0.0;
  unsigned long long seed = 0;
  for (auto _ : state) {
    RrtOptions options;
    options.margin = margin;
    options.seed = ++seed;
    options.shortcut_attempts = static_cast<int>(state.range(1));
    const auto t0 = std::chrono::steady_clock::now();
    const RrtResult result = planner.plan(start, goals, options);
    times_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    solved += result.status == RrtResult::Status::Solved;
    planning_us += 1e6 * result.planning_seconds;
    length += result.length_rad;
    iterations += result.iterations;
    edges += static_cast<long long>(result.path.size()) - 1;
  }
  bench::set_percentile_counters(state, times_us);
  const double n = static_cast<double>(times_us.size());
  state.counters["solved_pct"] = 100.0 * solved / n;
  state.counters["iterations"] = iterations / n;
  state.counters["edges"] = edges / n;
  state.counters["length_rad"] = length / n;
  state.counters["mean_tree_us"] = planning_us / n;  // until the trees connect
  state.counters["motion_checks"] = static_cast<double>(checker.stats().motion_checks) / n;
  state.SetLabel(std::to_string(goals.size()) + " goal configurations");
}
BENCHMARK(BM_RrtConnectShelf)->ArgsProduct({{0, 1, 2}, {0, 60}})->Iterations(201)->Unit(benchmark::kMicrosecond);
}  // namespace
