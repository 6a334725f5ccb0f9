// The dense QP solver against ALGLIB's minqp (an independent implementation,
// the oracle): random feasible problems of the controller's shapes and of
// random shapes agree to 1e-6, every solution satisfies the KKT conditions
// to 1e-9 with the multipliers the solver reports, infeasible problems are
// reported as infeasible, warm starts change nothing but the work, and a
// solve at a fixed size allocates nothing.
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

#include <optimization.h>  // ALGLIB

#include "alglib_qp.h"
#include "qp_bits.h"
#include "panda_suite.h"

#include "vsnet/model/robot_model.h"
#include "vsnet/qp/dense_qp.h"

// Counts heap allocations of the whole process while enabled: the test
// executable's malloc interposes the C library's for every shared library.
// Under AddressSanitizer (./scripts/test_sanitized) the sanitizer owns
// malloc (an interposed one crashes its start-up), and its allocator hook
// counts instead.
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace
#if defined(__SANITIZE_ADDRESS__)
// libasan's hook (sanitizer/allocator_interface.h, which g++ does not install)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void count_allocation(const volatile void*, std::size_t) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
void ignore_free(const volatile void*) {}
[[maybe_unused]] const int g_hook_installed =
    __sanitizer_install_malloc_and_free_hooks(count_allocation, ignore_free);
}  // namespace
#else
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_realloc(p, size);
}
#endif

namespace vsnet::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Residuals {
  double stationarity = 0, equality = 0, bounds = 0, inequality = 0, dual_sign = 0,
         complementarity = 0;
  double max() const {
    return std::max({stationarity, equality, bounds, inequality, dual_sign, complementarity});
  }
};

Residuals kkt(const DenseQp& p, const QpSolver& s) {
  const Eigen::VectorXd& x = s.x();
  Residuals r;
  Eigen::VectorXd grad = p.H.selfadjointView<Eigen::Lower>() * x + p.f + s.lambda_bound();
  if (p.n_eq() > 0) grad += p.A_eq.transpose() * s.lambda_eq();
  if (p.n_in() > 0) grad += p.A_in.transpose() * s.lambda_in();
  r.stationarity = grad.lpNorm<Eigen::Infinity>();
  if (p.n_eq() > 0) r.equality = (p.A_eq * x - p.b_eq).lpNorm<Eigen::Infinity>();
  for (int i = 0; i < p.n(); ++i) {
    r.bounds = std::max({r.bounds, p.lb[i] - x[i], x[i] - p.ub[i]});
    const double lam = s.lambda_bound()[i];
    // lower bound active: lam <= 0; upper: lam >= 0; each times its slack is zero
    if (lam < 0) r.complementarity = std::max(r.complementarity, -lam * (x[i] - p.lb[i]));
    if (lam > 0) r.complementarity = std::max(r.complementarity, lam * (p.ub[i] - x[i]));
  }
  for (int k = 0; k < p.n_in(); ++k) {
    const double slack = p.b_in[k] - p.A_in.row(k).dot(x);
    r.inequality = std::max(r.inequality, -slack);
    r.dual_sign = std::max(r.dual_sign, -s.lambda_in()[k]);
    r.complementarity = std::max(r.complementarity, std::abs(s.lambda_in()[k] * slack));
  }
  return r;
}

// ALGLIB's dense IPM, at a tight tolerance; false when it reports failure.
bool alglib_solve(const DenseQp& p, Eigen::VectorXd& x, int* termination = nullptr) {
  const int n = p.n();
  alglib::minqpstate state;
  alglib::minqpreport rep;
  test::load_into_alglib(p, state);
  alglib::minqpsetalgodenseipm(state, 1e-12);
  alglib::minqpoptimize(state);
  alglib::real_1d_array xs;
  alglib::minqpresults(state, xs, rep);
  if (termination != nullptr) *termination = static_cast<int>(rep.terminationtype);
  if (rep.terminationtype <= 0) return false;
  x.resize(n);
  for (int i = 0; i < n; ++i) x[i] = xs[i];
  return true;
}

// A random feasible problem with dense constraints (qp_bits.h).
DenseQp random_problem(std::mt19937& rng, int n, int n_eq, int n_in, double bound_fraction) {
  return bits::random_feasible(rng, n, n_eq, n_in, bound_fraction, false);
}

// The controller's QP (thesis eq. 4.34): z = [v; w; qdot], H = 2 diag(gamma
// I3, kappa I3, mu I7), f = [-2 gamma v_ref; -2 kappa w_ref; g], [I6, -J] z =
// 0, a box on qdot from the Panda's limits around a random previous state,
// and optionally extra general inequalities on qdot that the previous
// command satisfies.
DenseQp thesis_problem(std::mt19937& rng, const RobotModel& model, int n_extra) {
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  const int n = 13;
  DenseQp p(n, 6, n_extra);
  const auto& limits = model.limits();
  Eigen::VectorXd q(7), prev(7), prevprev(7);
  for (int i = 0; i < 7; ++i) {
    q[i] = limits[i].lower + (limits[i].upper - limits[i].lower) * (0.05 + 0.9 * pos(rng));
    prev[i] = 0.5 * limits[i].velocity * u(rng);
    prevprev[i] = prev[i] - 0.5 * limits[i].acceleration * 1e-3 * u(rng);
  }
  const Poses poses = model.forward_kinematics(q);
  const Jacobian J = model.jacobian(poses, Frame{model.link_index("panda_hand_tcp"), Eigen::Isometry3d::Identity()});
  const double gamma = 1.0, kappa = pos(rng), mu = 0.002, dt = 1e-3;
  p.H.diagonal() << Eigen::VectorXd::Constant(3, 2 * gamma), Eigen::VectorXd::Constant(3, 2 * kappa),
      Eigen::VectorXd::Constant(7, 2 * mu);
  const Eigen::Vector3d v_ref = 0.15 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  const Eigen::Vector3d w_ref = 0.5 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  p.f << -2 * gamma * v_ref, -2 * kappa * w_ref, Eigen::VectorXd::NullaryExpr(7, [&] { return 1e-3 * u(rng); });
  p.A_eq.leftCols<6>().setIdentity();
  p.A_eq.rightCols<7>() = -J;
  for (int i = 0; i < 7; ++i) {
    const auto& l = limits[i];
    const double lo = std::max({(l.lower - q[i]) / dt, -l.velocity, prev[i] - dt * l.acceleration,
                                2 * prev[i] - prevprev[i] - dt * dt * l.jerk});
    const double hi = std::min({(l.upper - q[i]) / dt, l.velocity, prev[i] + dt * l.acceleration,
                                2 * prev[i] - prevprev[i] + dt * dt * l.jerk});
    p.lb[6 + i] = 0.95 * lo;
    p.ub[6 + i] = 0.95 * hi;
  }
  const Eigen::VectorXd inside = p.lb.tail<7>() + 0.5 * (p.ub.tail<7>() - p.lb.tail<7>());
  for (int k = 0; k < n_extra; ++k) {
    for (int i = 0; i < 7; ++i) p.A_in(k, 6 + i) = u(rng);
    p.b_in[k] = p.A_in.row(k).tail<7>().dot(inside) + 0.01 * pos(rng);
  }
  return p;
}

class QpTest : public test::PandaSuite {
 protected:
  // Solves with ours and ALGLIB's, checks agreement and KKT; returns our status.
  void check_against_alglib(const DenseQp& p, QpSolver& solver, const std::string& what) {
    SCOPED_TRACE(what);
    const QpStatus status = solver.solve(p);
    ASSERT_EQ(status, QpStatus::Optimal);
    const Residuals r = kkt(p, solver);
    EXPECT_LE(r.stationarity, 1e-9);
    EXPECT_LE(r.equality, 1e-9);
    EXPECT_LE(r.bounds, 1e-9);
    EXPECT_LE(r.inequality, 1e-9);
    EXPECT_LE(r.dual_sign, 1e-9);
    EXPECT_LE(r.complementarity, 1e-9);
    worst_kkt_ = std::max(worst_kkt_, r.max());
    Eigen::VectorXd x_ref;
    ASSERT_TRUE(alglib_solve(p, x_ref));
    const double diff = (solver.x() - x_ref).lpNorm<Eigen::Infinity>();
    EXPECT_LE(diff, 1e-6 * std::max(1.0, x_ref.lpNorm<Eigen::Infinity>()));
    worst_diff_ = std::max(worst_diff_, diff);
    ++solved_;
  }

  double worst_kkt_ = 0, worst_diff_ = 0;
  int solved_ = 0;
};

TEST_F(QpTest, UnconstrainedAndSimpleBounds) {
  DenseQp p(2, 0, 0);
  p.H << 2, 0, 0, 2;
  p.f << -2, -4;  // minimum at (1, 2)
  QpSolver solver;
  ASSERT_EQ(solver.solve(p), QpStatus::Optimal);
  EXPECT_TRUE(solver.x().isApprox(Eigen::Vector2d(1, 2), 1e-14));
  p.ub << 0.5, kInf;
  ASSERT_EQ(solver.solve(p), QpStatus::Optimal);
  EXPECT_TRUE(solver.x().isApprox(Eigen::Vector2d(0.5, 2), 1e-14));
  EXPECT_NEAR(solver.lambda_bound()[0], 1.0, 1e-14);  // -(2 * 0.5 - 2)
  EXPECT_EQ(solver.active_count(), 1);
  EXPECT_EQ(solver.active(0), (ConstraintId{ConstraintId::Kind::Upper, 0}));
}

TEST_F(QpTest, AgreesWithAlglibOnThesisShapedProblems) {
  std::mt19937 rng(11);
  QpSolver solver;
  for (int trial = 0; trial < 1000; ++trial) {
    const DenseQp p = thesis_problem(rng, *model_, trial % 2 == 0 ? 0 : 30);
    check_against_alglib(p, solver, "thesis problem " + std::to_string(trial));
  }
  std::printf("thesis shapes: %d solved, worst |x - x_alglib| %.2e, worst KKT residual %.2e\n",
              solved_, worst_diff_, worst_kkt_);
}

TEST_F(QpTest, AgreesWithAlglibOnRandomProblems) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> size(1, 20);
  std::uniform_real_distribution<double> pos(0, 1);
  QpSolver solver;
  for (int trial = 0; trial < 1500; ++trial) {
    const int n = size(rng);
    const int n_eq = std::uniform_int_distribution<int>(0, n / 2)(rng);
    const int n_in = std::uniform_int_distribution<int>(0, 30)(rng);
    const DenseQp p = random_problem(rng, n, n_eq, n_in, pos(rng));
    check_against_alglib(p, solver, "random problem " + std::to_string(trial) + " n=" +
                                        std::to_string(n) + " n_eq=" + std::to_string(n_eq) +
                                        " n_in=" + std::to_string(n_in));
  }
  std::printf("random shapes: %d solved, worst |x - x_alglib| %.2e, worst KKT residual %.2e\n",
              solved_, worst_diff_, worst_kkt_);
}

TEST_F(QpTest, InfeasibleProblemsAreReportedInfeasible) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  QpSolver solver;
  int alglib_agrees = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 12;
    DenseQp p = random_problem(rng, n, std::min(2, n - 1), 10, 0.5);
    switch (trial % 4) {
      case 0: {  // two opposite half-spaces with a gap
        p.A_in.row(0) = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
        p.A_in.row(1) = -p.A_in.row(0);
        p.b_in[0] = u(rng);
        p.b_in[1] = -p.b_in[0] - 0.1 - pos(rng);  // a'x <= b0 and a'x >= -b1 > b0
        break;
      }
      case 1: {  // an equality outside the box
        p.lb.setConstant(-1);
        p.ub.setConstant(1);
        p.A_eq.row(0).setConstant(1.0);
        p.b_eq[0] = n + 0.5 + pos(rng);
        break;
      }
      case 2: {  // inconsistent equalities: the same row, two right-hand sides
        p.A_eq.row(1) = p.A_eq.row(0);
        p.b_eq[1] = p.b_eq[0] + 0.1 + pos(rng);
        break;
      }
      case 3: {  // inequalities that together cut off the whole box
        p.lb.setConstant(-1);
        p.ub.setConstant(1);
        p.A_eq.setZero(0, n);
        p.b_eq.resize(0);
        p.A_in.row(0).setConstant(1.0);
        p.b_in[0] = -n - 0.1 - pos(rng);  // sum x <= -n - 0.1 below the box
        break;
      }
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_EQ(solver.solve(p), QpStatus::Infeasible);
    Eigen::VectorXd x;
    int termination = 0;
    if (!alglib_solve(p, x, &termination)) ++alglib_agrees;
  }
  std::printf("infeasible: ALGLIB also failed on %d of 300\n", alglib_agrees);
}

TEST_F(QpTest, WarmStartGivesTheSameSolutionWithLessWork) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  QpSolver warm, cold(QpOptions{.warm_start = false});
  DenseQp p = random_problem(rng, 13, 6, 30, 1.0);
  long warm_iterations = 0, cold_iterations = 0;
  for (int k = 0; k < 500; ++k) {
    // a slowly drifting cost, as the controller sees tick to tick
    p.f += 0.01 * Eigen::VectorXd::NullaryExpr(13, [&] { return u(rng); });
    ASSERT_EQ(warm.solve(p), QpStatus::Optimal);
    ASSERT_EQ(cold.solve(p), QpStatus::Optimal);
    EXPECT_LE((warm.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-9);
    warm_iterations += warm.iterations();
    cold_iterations += cold.iterations();
  }
  std::printf("iterations over 500 drifting solves: warm %ld, cold %ld\n", warm_iterations,
              cold_iterations);
  EXPECT_LE(warm_iterations, cold_iterations);
}

// The controller keeps its unused damper rows as 0 <= 1 (no reallocation);
// the solver skips them, and the infinite bounds, when it looks for a
// violated constraint (issue 19). The solve is the same bit for bit as
// without those rows, and a zero row that cannot hold (0 <= -1) still
// makes the problem infeasible.
TEST_F(QpTest, UnusedZeroRowsChangeNothing) {
  std::mt19937 rng(19);
  for (int k = 0; k < 100; ++k) {
    const DenseQp p = thesis_problem(rng, *model_, 12);
    DenseQp padded(p.n(), p.n_eq(), 32);
    padded.H = p.H;
    padded.f = p.f;
    padded.A_eq = p.A_eq;
    padded.b_eq = p.b_eq;
    padded.lb = p.lb;
    padded.ub = p.ub;
    padded.A_in.topRows(12) = p.A_in;
    padded.b_in.head(12) = p.b_in;
    padded.b_in.tail(20).setOnes();
    QpSolver a, b;
    ASSERT_EQ(a.solve(p), QpStatus::Optimal) << k;
    ASSERT_EQ(b.solve(padded), QpStatus::Optimal) << k;
    EXPECT_EQ(a.iterations(), b.iterations()) << k;
    for (int i = 0; i < p.n(); ++i) EXPECT_EQ(a.x()[i], b.x()[i]) << k;
    for (int r = 0; r < 12; ++r) EXPECT_EQ(a.lambda_in()[r], b.lambda_in()[r]) << k;
    EXPECT_EQ(b.lambda_in().tail(20).cwiseAbs().maxCoeff(), 0.0) << k;
    padded.b_in[31] = -1.0;
    EXPECT_EQ(b.solve(padded), QpStatus::Infeasible) << k;
  }
}

TEST_F(QpTest, SolvesAtAFixedSizeAllocateNothing) {
  std::mt19937 rng(9);
  std::vector<DenseQp> problems;
  for (int k = 0; k < 50; ++k) problems.push_back(thesis_problem(rng, *model_, k % 2 ? 30 : 0));
  QpSolver solver;
  solver.reserve(13, 6, 30);
  ASSERT_EQ(solver.solve(problems[1]), QpStatus::Optimal);
  long allocations = 0;
  for (const DenseQp& p : problems) {
    if (p.n_in() != 30) continue;
    g_allocations = 0;
    g_count_allocations = true;
    const QpStatus status = solver.solve(p);
    g_count_allocations = false;
    allocations += g_allocations;
    EXPECT_EQ(status, QpStatus::Optimal);
  }
  EXPECT_EQ(allocations, 0);
}

TEST_F(QpTest, BadInputIsRefused) {
  QpSolver solver;
  DenseQp p(3, 1, 1);
  p.H.setIdentity();
  EXPECT_EQ(solver.solve(p), QpStatus::Optimal);
  p.H(2, 2) = -1;  // not positive definite
  EXPECT_EQ(solver.solve(p), QpStatus::InvalidInput);
  p.H(2, 2) = 1;
  p.f[0] = std::nan("");
  EXPECT_EQ(solver.solve(p), QpStatus::InvalidInput);
  p.f[0] = 0;
  p.lb[1] = 1;
  p.ub[1] = 0;
  EXPECT_EQ(solver.solve(p), QpStatus::InvalidInput);
  p.lb[1] = -kInf;
  p.b_in.resize(2);
  EXPECT_EQ(solver.solve(p), QpStatus::InvalidInput);
}

TEST_F(QpTest, RedundantEqualitiesAndEqualBoundsAreHandled) {
  DenseQp p(3, 2, 0);
  p.H.setIdentity();
  p.f << 1, 1, 1;
  p.A_eq << 1, 1, 0, 2, 2, 0;  // the second is twice the first
  p.b_eq << 1, 2;
  p.lb[2] = p.ub[2] = 0.25;  // a fixed variable
  QpSolver solver;
  ASSERT_EQ(solver.solve(p), QpStatus::Optimal);
  EXPECT_NEAR(solver.x()[0] + solver.x()[1], 1.0, 1e-14);
  EXPECT_NEAR(solver.x()[2], 0.25, 1e-14);
  EXPECT_LE(kkt(p, solver).max(), 1e-12);
}

TEST_F(QpTest, IterationLimitIsReported) {
  std::mt19937 rng(1);
  const DenseQp p = random_problem(rng, 10, 0, 30, 1.0);
  QpSolver solver(QpOptions{.max_iterations = 1});
  QpSolver full;
  ASSERT_EQ(full.solve(p), QpStatus::Optimal);
  ASSERT_GT(full.iterations(), 1);
  EXPECT_EQ(solver.solve(p), QpStatus::IterationLimit);
}

// The solver's answers on 3000 controller-shaped and 3000 sparse random
// problems (qp_bits.h), bit for bit those of the solver at 58100ac, before
// the products over a row's non-zero entries and the norms of the live
// constraints only: both leave out terms that are exact zeros, which must
// change no bit. The same at -O0, -O1 with the sanitizers and -O3 (no FMA:
// the build does not target it). A deliberate change of the arithmetic
// changes the fingerprint: check the answers against ALGLIB and the KKT
// tests above, then record the new value here with the reason.
TEST(QpFingerprint, AnswersBitIdenticalToTheDenseProducts) {
  const std::uint64_t fingerprint = bits::solver_fingerprint(3000);
  std::printf("QP answer fingerprint: %016llx\n", static_cast<unsigned long long>(fingerprint));
  EXPECT_EQ(fingerprint, 0x38728b11e1f3b7d4ull);
}

}  // namespace
}  // namespace vsnet::qp
