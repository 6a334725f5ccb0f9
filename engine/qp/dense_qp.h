#pragma once
// A small dense convex QP solver for the per-tick motion controller:
//
//   min  1/2 x' H x + f' x
//   s.t. A_eq x  = b_eq          (n_eq rows)
//        lb <= x <= ub           (entries may be infinite: no bound)
//        A_in x <= b_in          (n_in rows)
//
// with H symmetric positive definite. The method is Goldfarb and Idnani's
// dual active-set method (Math. Programming 27, 1983): start from the
// unconstrained minimum, add the most violated constraint, take primal and
// dual steps that keep every active multiplier non-negative, dropping
// constraints when a multiplier would turn negative. The factorisation of
// the active set is kept as J = L^-T Q (H = L L') with R upper triangular,
// updated by a Householder reflection when a constraint comes and Givens
// rotations when one goes.
//
// After the first solve at a given size, solve() allocates nothing: every
// work array is sized by reserve() (or the first solve) and reused. The last
// active set warm-starts the next solve: its constraints are preferred when
// choosing which violated constraint to add, which on a slowly changing
// problem (a 1 kHz controller) reaches the same active set in fewer steps.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace vsnet::qp {

enum class QpStatus {
  Optimal,         // x satisfies the KKT conditions within the tolerances
  Infeasible,      // no x satisfies the constraints (a certificate was found)
  IterationLimit,  // max_iterations active-set changes without reaching optimality
  InvalidInput,    // sizes disagree, a non-finite entry, lb > ub, or H not positive definite
};
const char* to_string(QpStatus status);

/// The problem data; the caller owns it and may change it between solves.
struct DenseQp {
  Eigen::MatrixXd H;     // n x n, symmetric positive definite (only the lower triangle is read)
  Eigen::VectorXd f;     // n
  Eigen::MatrixXd A_eq;  // n_eq x n
  Eigen::VectorXd b_eq;  // n_eq
  Eigen::VectorXd lb;    // n, -inf for none
  Eigen::VectorXd ub;    // n, +inf for none
  Eigen::MatrixXd A_in;  // n_in x n
  Eigen::VectorXd b_in;  // n_in

  DenseQp() = default;
  DenseQp(int n, int n_eq, int n_in) { resize(n, n_eq, n_in); }
  /// Zeros everywhere, bounds infinite.
  void resize(int n, int n_eq, int n_in);
  int n() const { return static_cast<int>(f.size()); }
  int n_eq() const { return static_cast<int>(b_eq.size()); }
  int n_in() const { return static_cast<int>(b_in.size()); }
};

struct QpOptions {
  int max_iterations = 200;     // active-set changes (adds + drops) per solve
  double feasibility_tol = 1e-10;  // a constraint counts as violated below -tol (scaled by its row norm)
  double dependence_tol = 1e-12;   // |z| below this (relative) means "linearly dependent on the active set"
  bool warm_start = true;          // prefer last solve's active constraints
};

/// Identifies one constraint: equality k, the lower or upper bound of x_k, or
/// general inequality row k.
struct ConstraintId {
  enum class Kind : std::uint8_t { Equality, Lower, Upper, Inequality };
  Kind kind = Kind::Equality;
  int index = 0;
  bool operator==(const ConstraintId&) const = default;
};

class QpSolver {
 public:
  explicit QpSolver(QpOptions options = {}) : options_(options) {}

  /// Sizes every work array so that solves at (n, n_eq, n_in) never allocate.
  void reserve(int n, int n_eq, int n_in);
  /// Solves `problem`; the results below are valid until the next solve.
  QpStatus solve(const DenseQp& problem);
  /// Forgets the active set of the last solve.
  void clear_warm_start();

  const QpOptions& options() const { return options_; }
  QpOptions& options() { return options_; }

  /// The solution (the last iterate when not Optimal).
  const Eigen::VectorXd& x() const { return x_; }
  /// Multipliers in the convention
  ///   H x + f + A_eq' lambda_eq + lambda_bound + A_in' lambda_in = 0,
  /// lambda_bound_i < 0 at an active lower bound, > 0 at an active upper
  /// bound, lambda_in >= 0; zero for inactive constraints.
  const Eigen::VectorXd& lambda_eq() const { return lambda_eq_; }
  const Eigen::VectorXd& lambda_bound() const { return lambda_bound_; }
  const Eigen::VectorXd& lambda_in() const { return lambda_in_; }
  /// 1/2 x'Hx + f'x at x().
  double objective() const { return objective_; }
  /// Active-set changes of the last solve.
  int iterations() const { return iterations_; }
  /// The active constraints at the end of the last solve, in the order added.
  int active_count() const { return q_; }
  ConstraintId active(int i) const { return decode(active_[i]); }

 private:
  // Constraint numbering inside the solver: [0, n_eq) equalities,
  // [n_eq, n_eq + n) lower bounds, [n_eq + n, n_eq + 2n) upper bounds,
  // then the general inequalities. Every constraint is written n_p' x >= b_p.
  ConstraintId decode(int c) const;
  double slack(const DenseQp& p, int c) const;           // n_c' x - b_c (for an equality: signed)
  double row_norm(const DenseQp& p, int c) const;        // |n_c|
  void apply_jt(const DenseQp& p, int c, double sign);   // d_ = sign J' n_c
  void jt_times_row(const double* row, Eigen::Index stride, double sign);  // d_ = sign J' a
  double normal_dot(const DenseQp& p, int c, const double* v) const;  // n_c' v
  bool factorize(const DenseQp& p);
  bool add_constraint();           // Householder on d_, R gains a column
  void drop_constraint(int l);     // remove active position l
  void compute_step(int q);        // z_ = J2 d2, r_ = R^-1 d1
  int choose_violated(const DenseQp& p, double& s_out);
  void find_live(const DenseQp& p);
  void write_multipliers(const DenseQp& p);
  // solve()'s steps: x at H's unconstrained minimum (x = -H^-1 f = -J J' f),
  // and the active inequalities kept as the next solve's warm start
  void start_at_unconstrained_minimum(const DenseQp& p);
  void remember_active_set();
  // the equality constraints made active, in order; Infeasible when inconsistent
  QpStatus activate_equalities(const DenseQp& p);

  QpOptions options_;
  int n_ = -1, n_eq_ = -1, n_in_ = -1, m_ = 0;  // m_ = all constraints

  Eigen::MatrixXd J_;   // n x n, L^-T Q
  Eigen::MatrixXd R_;   // n x n, upper triangular in its first q_ columns
  Eigen::VectorXd x_, d_, z_, w_, r_, u_;  // u_: multipliers of the active set (+1 for the candidate)
  Eigen::VectorXd lambda_eq_, lambda_bound_, lambda_in_;
  Eigen::VectorXd norms_;  // |n_c| per constraint (the equalities' and the live ones')
  std::vector<int> nz_index_;     // scratch of jt_times_row: a row's non-zero entries
  std::vector<double> nz_value_;
  std::vector<int> active_;      // q_ constraint numbers
  std::vector<double> sign_;     // per active entry: the orientation of an equality (+1 / -1)
  std::vector<std::uint8_t> is_active_;  // per constraint
  std::vector<int> warm_;        // last solve's active constraints
  std::vector<std::uint8_t> is_warm_;
  // the constraints that can be violated this solve, ascending: not the
  // infinite bounds nor the zero rows with b >= 0 (a controller's unused rows)
  std::vector<int> live_;
  int live_count_ = 0;
  int warm_count_ = 0;
  int q_ = 0;
  int iterations_ = 0;
  double objective_ = 0.0;
};

}  // namespace vsnet::qp
