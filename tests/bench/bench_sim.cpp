// One 1 kHz tick (Bullet step + contact, clearance and limit monitors) among
// 10 obstacles, and FK + tool Jacobian.

#include <benchmark/benchmark.h>

#include <cmath>

#include "vsnet/model/robot_model.h"
#include "vsnet/sim/monitors.h"
#include "vsnet/sim/sim_world.h"

#include "../unit/panda_fixture.h"

namespace {

using namespace vsnet;
using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

using panda_fixture::panda;
using panda_fixture::ready;

Isometry3d at(double x, double y, double z) {
  Isometry3d T = Isometry3d::Identity();
  T.translation() = Vector3d(x, y, z);
  return T;
}

// Ten obstacles around the arm, none touching it at the ready pose.
std::vector<Obstacle> ten_obstacles() {
  return {
      {"table", {Shape::box(Vector3d(0.6, 1.0, 0.04), at(0.6, 0.0, 0.1))}},
      {"wall_left", {Shape::box(Vector3d(1.0, 0.04, 1.0), at(0.3, 0.55, 0.5))}},
      {"wall_right", {Shape::box(Vector3d(1.0, 0.04, 1.0), at(0.3, -0.55, 0.5))}},
      {"shelf", {Shape::box(Vector3d(0.3, 0.3, 0.02), at(0.55, 0.25, 0.75))}},
      {"pole_a", {Shape::cylinder(0.03, 1.0, at(0.45, 0.3, 0.5))}},
      {"pole_b", {Shape::cylinder(0.03, 1.0, at(0.45, -0.3, 0.5))}},
      {"pipe", {Shape::cylinder(0.05, 0.6, at(-0.35, 0.0, 0.6))}},
      {"ball_a", {Shape::sphere(0.08, at(0.4, -0.2, 0.8))}},
      {"ball_b", {Shape::sphere(0.06, at(0.7, 0.1, 0.4))}},
      {"ball_c", {Shape::sphere(0.05, at(-0.3, 0.3, 0.3))}},
  };
}

void tick(benchmark::State& state, SimOptions options) {
  const RobotModel model = panda();
  const std::vector<Obstacle> obstacles = ten_obstacles();
  SimWorld sim(model, Isometry3d::Identity(), obstacles, options);
  ContactMonitor contacts(sim);
  ClearanceMonitor clearance(model, Isometry3d::Identity(), obstacles);
  LimitMonitor limits(model.limits(), sim.dt());
  const VectorXd q0 = ready();
  sim.reset(q0);
  if (!contacts.check_configuration(q0).empty()) state.SkipWithError("obstacles touch the arm");
  Poses poses;
  VectorXd cmd(7);
  long k = 0;
  double min_clearance = 1e9;
  for (auto _ : state) {
    // a slow sway about the ready pose, reset every 2 s so it stays there
    if (k == 2000) {
      state.PauseTiming();
      sim.reset(q0);
      k = 0;
      state.ResumeTiming();
    }
    const double t = k * sim.dt();
    for (int j = 0; j < 7; ++j) cmd[j] = 0.1 * std::sin(2 * M_PI * 0.5 * t + j);
    limits.update(t, sim.q(), cmd);
    sim.step(cmd);
    benchmark::DoNotOptimize(contacts.update(t).size());
    model.forward_kinematics(sim.q(), poses);
    min_clearance = std::min(min_clearance, clearance.update(poses).distance);
    ++k;
  }
  state.counters["min_clearance_m"] = min_clearance;
}

void bare_step(benchmark::State& state, SimOptions options) {
  const RobotModel model = panda();
  SimWorld sim(model, Isometry3d::Identity(), {}, options);
  sim.reset(ready());
  const VectorXd cmd = VectorXd::Zero(7);
  for (auto _ : state) sim.step(cmd);
}

SimOptions mlcp() { return SimOptions{}; }
// Bullet's full step: the idle work SimOptions::skip_idle_work leaves out, done
SimOptions mlcp_full_bullet() {
  SimOptions o;
  o.skip_idle_work = false;
  return o;
}
SimOptions pgs(int iterations) {
  SimOptions o;
  o.solver = SimOptions::Solver::GaussSeidel;
  o.solver_iterations = iterations;
  return o;
}

BENCHMARK_CAPTURE(tick, mlcp_10_obstacles, mlcp())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(tick, pgs50_10_obstacles, pgs(50))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bare_step, mlcp, mlcp())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bare_step, mlcp_full_bullet, mlcp_full_bullet())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bare_step, pgs10, pgs(10))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bare_step, pgs50, pgs(50))->Unit(benchmark::kMicrosecond);

void monitors_only(benchmark::State& state) {
  const RobotModel model = panda();
  const std::vector<Obstacle> obstacles = ten_obstacles();
  SimWorld sim(model, Isometry3d::Identity(), obstacles);
  ContactMonitor contacts(sim);
  ClearanceMonitor clearance(model, Isometry3d::Identity(), obstacles);
  LimitMonitor limits(model.limits(), sim.dt());
  sim.reset(ready());
  Poses poses;
  model.forward_kinematics(sim.q(), poses);
  const VectorXd cmd = VectorXd::Zero(7);
  for (auto _ : state) {
    limits.update(0.0, sim.q(), cmd);
    benchmark::DoNotOptimize(contacts.update(0.0).size());
    benchmark::DoNotOptimize(clearance.update(poses).distance);
  }
}
BENCHMARK(monitors_only)->Unit(benchmark::kMicrosecond);

void fk_and_tool_jacobian(benchmark::State& state) {
  const RobotModel model = panda();
  const Frame tool{model.link_index("panda_hand_tcp"), Isometry3d::Identity()};
  Poses poses;
  Jacobian J;
  VectorXd q = ready();
  for (auto _ : state) {
    q[0] += 1e-9;  // a new configuration each time
    model.forward_kinematics(q, poses);
    model.jacobian(poses, tool.link, tool.offset.translation(), J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(fk_and_tool_jacobian);

}  // namespace

namespace {

// Clearance and contacts in a voxel world: a 2 cm shelf-like map of ~6000
// boxes in front of the arm.
void voxel_world(benchmark::State& state) {
  const RobotModel model = panda();
  Obstacle scan{"scan", {}};
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 5; ++k) {
        const bool board = k == 0 || i == 0;  // a back wall and shelf boards
        if (!board && (j % 10) != 0) continue;
        scan.shapes.push_back(Shape::box(Vector3d::Constant(0.02),
                                         at(0.75 + 0.02 * k, -0.4 + 0.02 * j, 0.2 + 0.02 * i)));
      }
  const std::vector<Obstacle> obstacles{scan};
  SimWorld sim(model, Isometry3d::Identity(), obstacles);
  ContactMonitor contacts(sim);
  ClearanceMonitor clearance(model, Isometry3d::Identity(), obstacles);
  sim.reset(ready());
  Poses poses;
  VectorXd cmd(7);
  long k = 0;
  for (auto _ : state) {
    if (k == 2000) {
      state.PauseTiming();
      sim.reset(ready());
      k = 0;
      state.ResumeTiming();
    }
    for (int j = 0; j < 7; ++j) cmd[j] = 0.1 * std::sin(M_PI * k * 1e-3 + j);
    sim.step(cmd);
    benchmark::DoNotOptimize(contacts.update(0.0).size());
    model.forward_kinematics(sim.q(), poses);
    benchmark::DoNotOptimize(clearance.update(poses).distance);
    ++k;
  }
  state.counters["voxels"] = static_cast<double>(scan.shapes.size());
}
BENCHMARK(voxel_world)->Unit(benchmark::kMicrosecond);

}  // namespace
