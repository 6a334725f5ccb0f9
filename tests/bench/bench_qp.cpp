// Per-tick solve of the controller's QP (thesis eq. 4.34: 13 variables, 6
// equalities, a box on the 7 joint velocities), alone and with 30 extra
// general inequalities, by vsnet's solver and by ALGLIB's minqp on the same
// problems in the same run. The problems are a 1 kHz sequence (the arm
// follows the solutions, the reference turns slowly), so the warm start sees
// what it sees in a run. Reported per solve: median and p99 [us], and the
// ratio ALGLIB median / vsnet median.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include <optimization.h>  // ALGLIB

#include "../unit/alglib_qp.h"

#include "vsnet/model/robot_model.h"
#include "vsnet/qp/dense_qp.h"

namespace vsnet::qp {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<DenseQp> tick_sequence(int ticks, int n_extra) {
  const RobotModel model = RobotModel::load_urdf(VSNET_SOURCE_DIR "/assets/robots/panda.urdf");
  const Frame tool{model.link_index("panda_hand_tcp"), Eigen::Isometry3d::Identity()};
  const auto& limits = model.limits();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  const double dt = 1e-3, gamma = 1.0, kappa = 0.5, mu = 0.002, eps = 0.95;
  Eigen::VectorXd q(7), prev = Eigen::VectorXd::Zero(7), prevprev = Eigen::VectorXd::Zero(7);
  q << 0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398;
  Eigen::MatrixXd extra = Eigen::MatrixXd::NullaryExpr(n_extra, 7, [&] { return u(rng); });
  std::vector<DenseQp> problems;
  QpSolver solver;
  for (int k = 0; k < ticks; ++k) {
    DenseQp p(13, 6, n_extra);
    const Jacobian J = model.jacobian(model.forward_kinematics(q), tool);
    p.H.diagonal() << Eigen::VectorXd::Constant(3, 2 * gamma),
        Eigen::VectorXd::Constant(3, 2 * kappa), Eigen::VectorXd::Constant(7, 2 * mu);
    const double a = 1e-3 * k;
    const Eigen::Vector3d v_ref = 0.15 * Eigen::Vector3d(std::cos(a), std::sin(a), 0.3 * std::sin(3 * a));
    const Eigen::Vector3d w_ref = 0.2 * Eigen::Vector3d(std::sin(a), 0, std::cos(a));
    p.f << -2 * gamma * v_ref, -2 * kappa * w_ref, Eigen::VectorXd::Zero(7);
    p.A_eq.leftCols<6>().setIdentity();
    p.A_eq.rightCols<7>() = -J;
    for (int i = 0; i < 7; ++i) {
      const auto& l = limits[i];
      const double c = 2 * prev[i] - prevprev[i];
      p.lb[6 + i] = std::max({(l.lower - q[i]) / dt, -eps * l.velocity,
                              prev[i] - dt * eps * l.acceleration, c - dt * dt * eps * l.jerk});
      p.ub[6 + i] = std::min({(l.upper - q[i]) / dt, eps * l.velocity,
                              prev[i] + dt * eps * l.acceleration, c + dt * dt * eps * l.jerk});
    }
    for (int r = 0; r < n_extra; ++r) {
      p.A_in.row(r).tail<7>() = extra.row(r);
      p.b_in[r] = extra.row(r).dot(prev) + 0.003 * extra.row(r).norm();
    }
    if (solver.solve(p) != QpStatus::Optimal) {
      // keep the sequence going on the box alone; such a tick is not benchmarked
      DenseQp box = p;
      box.A_in.resize(0, 13);
      box.b_in.resize(0);
      QpSolver fallback;
      if (fallback.solve(box) != QpStatus::Optimal) break;
      prevprev = prev;
      prev = fallback.x().tail<7>();
    } else {
      problems.push_back(p);
      prevprev = prev;
      prev = solver.x().tail<7>();
    }
    q += dt * prev;
  }
  return problems;
}

struct AlglibQp {
  alglib::minqpstate state;
  alglib::minqpreport rep;
  alglib::real_1d_array x;
  explicit AlglibQp(const DenseQp& p) {
    test::load_into_alglib(p, state);
    alglib::minqpsetalgodenseipm(state, 1e-10);
  }
  void solve() {
    alglib::minqpoptimize(state);
    alglib::minqpresults(state, x, rep);
  }
};

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * v.size()))];
}

void bench_sequence(benchmark::State& state) {
  const int n_extra = static_cast<int>(state.range(0));
  const std::vector<DenseQp> problems = tick_sequence(5000, n_extra);
  QpSolver solver;
  solver.reserve(13, 6, n_extra);
  std::vector<double> us;
  us.reserve(1 << 20);
  std::size_t k = 0;
  long failures = 0;
  for (auto _ : state) {
    const DenseQp& p = problems[k];
    const auto t0 = Clock::now();
    const QpStatus status = solver.solve(p);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(solver.x().data());
    failures += status != QpStatus::Optimal;
    if (us.size() < us.capacity()) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (++k == problems.size()) k = 0;
  }
  const double median = percentile(us, 0.5), p99 = percentile(us, 0.99);
  state.counters["median_us"] = median;
  state.counters["p99_us"] = p99;
  state.counters["problems"] = static_cast<double>(problems.size());
  state.counters["failures"] = static_cast<double>(failures);
  // the library's short calibration runs skip the slow oracle
  if (state.iterations() < 10000) return;

  // the same problems through ALGLIB (set-up excluded from the timing)
  std::vector<double> alglib_us;
  const std::size_t n_alglib = std::min<std::size_t>(problems.size(), 2000);
  for (std::size_t i = 0; i < n_alglib; ++i) {
    AlglibQp a(problems[i]);
    const auto t0 = Clock::now();
    a.solve();
    const auto t1 = Clock::now();
    alglib_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  const double alglib_median = percentile(alglib_us, 0.5);
  state.counters["alglib_median_us"] = alglib_median;
  state.counters["alglib_p99_us"] = percentile(alglib_us, 0.99);
  state.counters["ratio"] = alglib_median / median;
  std::printf("QP 13 vars, 6 eq, 7 boxed, %d inequalities: vsnet median %.2f us p99 %.2f us; "
              "ALGLIB dense IPM median %.2f us; ALGLIB / vsnet = %.1f\n",
              n_extra, median, p99, alglib_median, alglib_median / median);
}
BENCHMARK(bench_sequence)->Arg(0)->Arg(30)->ArgName("extra_inequalities")->MinTime(1.0);

}  // namespace
}  // namespace vsnet::qp
