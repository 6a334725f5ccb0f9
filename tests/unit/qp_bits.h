#pragma once
// A fingerprint of the dense QP solver's answers, bit for bit: a fixed
// sequence of problems of the controller's shape (qp_soft: [v; w; qdot;
// delta], [I6, -J] z = 0, a box on qdot, the damper rows with their shared
// slack and the unused rows 0 <= 1) and of random shapes with exact zeros
// and signed zeros in them, solved by one solver in turn (the warm start
// carries over). The FNV-1a hash covers every status, iteration count,
// solution and multiplier. A change of the solver's arithmetic that is not
// bit-identical changes it (tests/unit/test_qp.cpp).
#include <cstdint>
#include <cstring>
#include <random>

#include <Eigen/Core>

#include "vsnet/qp/dense_qp.h"

namespace vsnet::qp::bits {

struct BitHash {
  std::uint64_t h = 14695981039346656037ull;
  void add(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= (v >> (8 * i)) & 0xff;
      h *= 1099511628211ull;
    }
  }
  void add(double d) {
    std::uint64_t v;
    std::memcpy(&v, &d, sizeof v);
    add(v);
  }
  void add(const Eigen::VectorXd& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) add(v[i]);
  }
};

// The controller's problem: 7 joints, `rows` damper rows of which the first
// `used` are filled (random sparse rows over qdot, -1 on the slack), the
// others 0 <= 1.
inline DenseQp controller_shaped(std::mt19937& rng, int rows, int used) {
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  const int n = 14;
  DenseQp p(n, 6, rows);
  for (int k = 0; k < 3; ++k) {
    p.H(k, k) = 2.0;
    p.H(3 + k, 3 + k) = 2.0 * (1e-3 + pos(rng));
    p.f[k] = 0.3 * u(rng);
    p.f[3 + k] = 0.2 * u(rng);
  }
  for (int i = 0; i < 7; ++i) {
    p.H(6 + i, 6 + i) = 0.004 + (pos(rng) < 0.3 ? 20.0 : 0.0);
    p.f[6 + i] = pos(rng) < 0.5 ? 0.0 : 1e-2 * u(rng);
    const double mid = 0.5 * u(rng), half = 0.05 + 0.5 * pos(rng);
    p.lb[6 + i] = mid - half;
    p.ub[6 + i] = mid + half;
  }
  p.H(13, 13) = 2e4;
  p.f[13] = 1e4;
  p.lb[13] = 0.0;
  p.A_eq.leftCols<6>().setIdentity();
  for (int r = 0; r < 6; ++r)
    for (int i = 0; i < 7; ++i) {
      // a Jacobian's structure: zeros (a joint that cannot move the tool
      // along an axis), signed zeros, small and large entries
      const double c = pos(rng);
      p.A_eq(r, 6 + i) = c < 0.15 ? 0.0 : c < 0.2 ? -0.0 : -0.8 * u(rng);
    }
  for (int k = 0; k < used; ++k) {
    const int reach = 1 + static_cast<int>(7 * pos(rng));  // the joints before the link
    for (int i = 0; i < reach && i < 7; ++i) p.A_in(k, 6 + i) = 0.6 * u(rng);
    p.A_in(k, 13) = -1.0;
    p.b_in[k] = pos(rng) < 0.2 ? -0.05 * pos(rng) : 0.3 * pos(rng);
  }
  for (int k = used; k < rows; ++k) p.b_in[k] = 1.0;
  return p;
}

// A random feasible problem: constraints built around a random point x0
// (equalities through it, each bound present with `bound_fraction`,
// inequalities containing it, some of them tight), and a cost whose
// unconstrained minimum lies far outside. `with_zeros`: a quarter of the
// constraint entries exact zeros, some of them -0 (the sparse rows the
// solver skips).
inline DenseQp random_feasible(std::mt19937& rng, int n, int n_eq, int n_in, double bound_fraction,
                               bool with_zeros) {
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  DenseQp p(n, n_eq, n_in);
  const Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
  p.H = M * M.transpose() + (0.05 + pos(rng)) * Eigen::MatrixXd::Identity(n, n);
  p.f = Eigen::VectorXd::NullaryExpr(n, [&] { return 5.0 * u(rng); });
  const Eigen::VectorXd x0 = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  auto entry = [&] {
    if (!with_zeros) return u(rng);
    const double c = pos(rng);
    return c < 0.2 ? 0.0 : c < 0.25 ? -0.0 : u(rng);
  };
  p.A_eq = Eigen::MatrixXd::NullaryExpr(n_eq, n, entry);
  p.b_eq = p.A_eq * x0;
  for (int i = 0; i < n; ++i) {
    if (pos(rng) < bound_fraction) p.lb[i] = x0[i] - 0.5 * pos(rng);
    if (pos(rng) < bound_fraction) p.ub[i] = x0[i] + 0.5 * pos(rng);
  }
  p.A_in = Eigen::MatrixXd::NullaryExpr(n_in, n, entry);
  p.b_in = p.A_in * x0;
  for (int k = 0; k < n_in; ++k) p.b_in[k] += pos(rng) < 0.2 ? 0.0 : 0.3 * pos(rng);
  return p;
}

// A random problem (dense H) with a quarter of the constraint entries exact
// zeros, some of them -0.
inline DenseQp sparse_random(std::mt19937& rng, int n, int n_eq, int n_in) {
  return random_feasible(rng, n, n_eq, n_in, 0.5, true);
}

inline void add_answer(BitHash& hash, QpStatus status, const QpSolver& s) {
  hash.add(static_cast<std::uint64_t>(status));
  hash.add(static_cast<std::uint64_t>(s.iterations()));
  hash.add(s.x());
  hash.add(s.lambda_eq());
  hash.add(s.lambda_bound());
  hash.add(s.lambda_in());
  hash.add(s.objective());
}

/// The fingerprint over `count` problems of each kind.
inline std::uint64_t solver_fingerprint(int count) {
  std::mt19937 rng(2026);
  BitHash hash;
  QpSolver controller;
  for (int k = 0; k < count; ++k) {
    const DenseQp p = controller_shaped(rng, 32, static_cast<int>(rng() % 12));
    add_answer(hash, controller.solve(p), controller);
  }
  QpSolver general;
  for (int k = 0; k < count; ++k) {
    const int n = 2 + static_cast<int>(rng() % 12);
    const int n_eq = static_cast<int>(rng() % (n / 2 + 1));
    const int n_in = static_cast<int>(rng() % (2 * n));
    const DenseQp p = sparse_random(rng, n, n_eq, n_in);
    add_answer(hash, general.solve(p), general);
  }
  return hash.h;
}

}  // namespace vsnet::qp::bits
