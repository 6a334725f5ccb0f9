// qp_soft with whole-arm velocity dampers (issue 9): one control tick as the
// engine runs it for a damper controller, the proximity query (the Panda's
// 13 capsules against 10 obstacles, exact, closed forms) plus the
// controller's update, with about 10 and about 30 pairs inside d_i = 0.3 m.
// Target: <= 10 us median. Also the query alone, the brute force it
// replaces, and qp_soft without dampers for reference.
//   build-arm/bench/bench_damper --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>

#include <benchmark/benchmark.h>

#include "../unit/stage_harness.h"

#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/sim/proximity.h"

namespace vsnet {
namespace {

const RobotModel& panda() {
  static const RobotModel model = RobotModel::load_urdf(VSNET_SOURCE_DIR "/assets/robots/panda.urdf");
  return model;
}

std::string plugin_dir() {
  // the bench runs from <build>/bench; the plugins are in <build>/plugins
  return (std::filesystem::canonical("/proc/self/exe").parent_path().parent_path() / "plugins").string();
}

// Ten obstacles (boxes, spheres, cylinders, capsules) around the arm at q0,
// from the first seed whose active pair count is nearest `target`.
std::vector<Obstacle> scene(int target, const Eigen::VectorXd& q0) {
  const Poses poses = panda().forward_kinematics(q0);
  std::vector<Obstacle> best;
  int best_gap = 1 << 30;
  for (unsigned seed = 1; seed < 400; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> x(-0.1, 0.8), y(-0.5, 0.5), z(0.1, 1.0), size(0.03, 0.12);
    std::vector<Obstacle> obs;
    for (int k = 0; k < 10; ++k) {
      const Eigen::Isometry3d pose(Eigen::Translation3d(x(rng), y(rng), z(rng)));
      Obstacle o;
      o.name = "o" + std::to_string(k);
      switch (k % 4) {
        case 0: o.shapes.push_back(Shape::box(Eigen::Vector3d(size(rng), size(rng), size(rng)), pose)); break;
        case 1: o.shapes.push_back(Shape::sphere(size(rng), pose)); break;
        case 2: o.shapes.push_back(Shape::cylinder(0.5 * size(rng), 3 * size(rng), pose)); break;
        case 3: o.shapes.push_back(Shape::capsule(0.5 * size(rng), 2 * size(rng), pose)); break;
      }
      obs.push_back(std::move(o));
    }
    ProximityQuery q(panda(), Eigen::Isometry3d::Identity(), obs, true);
    std::vector<ProximityPair> pairs;
    q.update(poses, pairs);
    int active = 0, touching = 0;
    for (const ProximityPair& p : pairs) {
      active += p.distance < 0.3;
      touching += p.distance < 0.06;
    }
    if (touching > 0) continue;  // a scene the arm is in contact with is not a tick to time
    if (std::abs(active - target) < best_gap) {
      best_gap = std::abs(active - target);
      best = obs;
    }
  }
  return best;
}

void tick(benchmark::State& st, int target, bool dampers, bool query_only, bool brute) {
  const RobotModel& model = panda();
  Eigen::VectorXd q0(7);
  q0 << 0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785;
  const std::vector<Obstacle> obstacles = scene(target, q0);
  ProximityQuery query(model, Eigen::Isometry3d::Identity(), obstacles, true);
  PluginRegistry registry({plugin_dir()});
  auto qp = registry.create_controller(
      "qp_soft", registry.make_params(PluginKind::Controller, "qp_soft",
                                      {{"collision_avoidance", dampers ? "velocity_damper" : "none"}}));
  // as the runner does: pairs only within the controller's own cutoff (d_i)
  if (dampers) query.set_cutoff(qp->proximity_cutoff());
  RobotState state;
  state.q = q0;
  state.dq_cmd_prev = Eigen::VectorXd::Zero(7);
  state.dq_cmd_prevprev = Eigen::VectorXd::Zero(7);
  Reference ref;
  ref.v_ref = Eigen::Vector3d(0.1, -0.05, -0.08);
  ref.w_ref = Eigen::Vector3d(0.0, 0.0, 0.1);
  ref.progress = 0.4;
  Poses poses;
  Jacobian J;
  std::vector<ProximityPair> pairs;
  pairs.reserve(200);
  Eigen::VectorXd dq(7);
  const int tool = model.link_index("panda_hand_tcp");
  long long ticks = 0, active = 0;
  for (auto _ : st) {
    // the configuration drifts as in a run, so no two ticks are the same problem
    state.q = q0 + 0.02 * std::sin(1e-3 * static_cast<double>(ticks)) * Eigen::VectorXd::Ones(7);
    model.forward_kinematics(state.q, poses);
    model.jacobian(poses, tool, Eigen::Vector3d::Zero(), J);
    if (dampers) {
      if (brute) query.update_brute_force(poses, pairs);
      else query.update(poses, pairs);
    }
    if (!query_only) {
      test::control(*qp, state, ref, J, model.limits(), 0.001, dq, dampers ? &pairs : nullptr);
      state.dq_cmd_prevprev = state.dq_cmd_prev;
      state.dq_cmd_prev = dq;
    }
    benchmark::DoNotOptimize(dq.data());
    for (const ProximityPair& p : pairs) active += p.distance < 0.3;
    ++ticks;
  }
  st.counters["pairs_in_d_i"] = static_cast<double>(active) / static_cast<double>(std::max(1LL, ticks));
}

void BM_DamperTick10(benchmark::State& st) { tick(st, 10, true, false, false); }
void BM_DamperTick30(benchmark::State& st) { tick(st, 30, true, false, false); }
void BM_ProximityOnly10(benchmark::State& st) { tick(st, 10, true, true, false); }
void BM_ProximityOnly30(benchmark::State& st) { tick(st, 30, true, true, false); }
void BM_ProximityBruteForce30(benchmark::State& st) { tick(st, 30, true, true, true); }
void BM_ThesisQpNoDampers(benchmark::State& st) { tick(st, 10, false, false, false); }
BENCHMARK(BM_DamperTick10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DamperTick30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ProximityOnly10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ProximityOnly30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ProximityBruteForce30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ThesisQpNoDampers)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace vsnet
