#include "vsnet/qp/dense_qp.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vsnet::qp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool all_finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

bool zero_row(const Eigen::MatrixXd& m, int row) {
  for (Eigen::Index i = 0; i < m.cols(); ++i)
    if (m(row, i) != 0.0) return false;
  return true;
}

}  // namespace

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::Optimal: return "optimal";
    case QpStatus::Infeasible: return "infeasible";
    case QpStatus::IterationLimit: return "iteration_limit";
    case QpStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}

void DenseQp::resize(int n, int n_eq, int n_in) {
  H.setZero(n, n);
  f.setZero(n);
  A_eq.setZero(n_eq, n);
  b_eq.setZero(n_eq);
  lb.setConstant(n, -kInf);
  ub.setConstant(n, kInf);
  A_in.setZero(n_in, n);
  b_in.setZero(n_in);
}

void QpSolver::reserve(int n, int n_eq, int n_in) {
  if (n == n_ && n_eq == n_eq_ && n_in == n_in_) return;
  n_ = n;
  n_eq_ = n_eq;
  n_in_ = n_in;
  m_ = n_eq + 2 * n + n_in;
  J_.setZero(n, n);
  R_.setZero(n, n);
  x_.setZero(n);
  d_.setZero(n);
  w_.setZero(n);
  z_.setZero(n);
  r_.setZero(n + 1);
  u_.setZero(n + 1);
  lambda_eq_.setZero(n_eq);
  lambda_bound_.setZero(n);
  lambda_in_.setZero(n_in);
  norms_.setZero(m_);
  nz_index_.assign(n, 0);
  nz_value_.assign(n, 0.0);
  active_.assign(n + 1, -1);
  sign_.assign(n + 1, 1.0);
  is_active_.assign(m_, 0);
  warm_.assign(m_, -1);
  is_warm_.assign(m_, 0);
  live_.assign(m_, -1);
  live_count_ = 0;
  warm_count_ = 0;
  q_ = 0;
}

void QpSolver::clear_warm_start() {
  std::fill(is_warm_.begin(), is_warm_.end(), 0);
  warm_count_ = 0;
}

ConstraintId QpSolver::decode(int c) const {
  if (c < n_eq_) return {ConstraintId::Kind::Equality, c};
  c -= n_eq_;
  if (c < n_) return {ConstraintId::Kind::Lower, c};
  c -= n_;
  if (c < n_) return {ConstraintId::Kind::Upper, c};
  return {ConstraintId::Kind::Inequality, c - n_};
}

double QpSolver::slack(const DenseQp& p, int c) const {
  if (c < n_eq_) return p.A_eq.row(c).dot(x_) - p.b_eq[c];
  c -= n_eq_;
  if (c < n_) return x_[c] - p.lb[c];  // +inf when unbounded
  c -= n_;
  if (c < n_) return p.ub[c] - x_[c];
  c -= n_;
  // a zero coefficient's term is +-0, which leaves the sum as it is: skipping
  // it gives the same bits (the controller's damper rows are half zeros)
  double ax = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double a = p.A_in(c, i);
    if (a != 0.0) ax += a * x_[i];
  }
  return p.b_in[c] - ax;
}

double QpSolver::row_norm(const DenseQp& p, int c) const {
  if (c < n_eq_) return p.A_eq.row(c).norm();
  if (c < n_eq_ + 2 * n_) return 1.0;
  return p.A_in.row(c - n_eq_ - 2 * n_).norm();
}

// d_ = J' a over a's non-zero entries only, in ascending order: the terms
// left out are +-0, and adding +-0 to a sum that starts at +0 changes no bit.
void QpSolver::jt_times_row(const double* row, Eigen::Index stride, double sign) {
  const int n = n_;
  int nz = 0;
  for (int i = 0; i < n; ++i) {
    const double a = row[i * stride];
    if (a != 0.0) {
      nz_index_[nz] = i;
      nz_value_[nz++] = a;
    }
  }
  for (int j = 0; j < n; ++j) {
    const double* col = &J_(0, j);
    double s = 0.0;
    for (int k = 0; k < nz; ++k) s += col[nz_index_[k]] * nz_value_[k];
    d_[j] = sign * s;
  }
}

void QpSolver::apply_jt(const DenseQp& p, int c, double sign) {
  const int n = n_;
  if (c < n_eq_) {
    jt_times_row(&p.A_eq(c, 0), p.A_eq.outerStride(), sign);
    return;
  }
  int k = c - n_eq_;
  if (k < n) {  // lower bound: normal e_k
    for (int j = 0; j < n; ++j) d_[j] = J_(k, j);
    return;
  }
  k -= n;
  if (k < n) {  // upper bound: normal -e_k
    for (int j = 0; j < n; ++j) d_[j] = -J_(k, j);
    return;
  }
  k -= n;  // general row: normal -a_k
  jt_times_row(&p.A_in(k, 0), p.A_in.outerStride(), -1.0);
}

bool QpSolver::factorize(const DenseQp& p) {
  const int n = n_;
  // a diagonal H (the controller's) needs no factorisation: J = diag(1 / sqrt(h))
  bool diagonal = true;
  for (int j = 0; j < n && diagonal; ++j)
    for (int i = j + 1; i < n; ++i)
      if (p.H(i, j) != 0.0) {
        diagonal = false;
        break;
      }
  if (diagonal) {
    J_.setZero();
    R_.setZero();
    for (int j = 0; j < n; ++j) {
      if (!(p.H(j, j) > 0.0)) return false;
      J_(j, j) = 1.0 / std::sqrt(p.H(j, j));
    }
    return true;
  }
  // Cholesky H = L L', L kept in R_'s storage for the moment
  Eigen::MatrixXd& L = R_;
  for (int j = 0; j < n; ++j) {
    double diag = p.H(j, j);
    for (int k = 0; k < j; ++k) diag -= L(j, k) * L(j, k);
    if (!(diag > 0.0)) return false;
    const double ljj = std::sqrt(diag);
    L(j, j) = ljj;
    for (int i = j + 1; i < n; ++i) {
      double s = p.H(i, j);
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s / ljj;
    }
  }
  // J = L^-T: column j of L^-1 is row j of J
  J_.setZero();
  for (int j = 0; j < n; ++j) {
    J_(j, j) = 1.0 / L(j, j);
    for (int i = j + 1; i < n; ++i) {
      double s = 0.0;
      for (int k = j; k < i; ++k) s -= L(i, k) * J_(j, k);
      J_(j, i) = s / L(i, i);
    }
  }
  R_.setZero();
  return true;
}

void QpSolver::compute_step(int q) {
  const int n = n_;
  // primal direction z = J2 d2, in the null space of the active normals
  for (int i = 0; i < n; ++i) z_[i] = 0.0;
  for (int j = q; j < n; ++j) {
    const double dj = d_[j];
    if (dj == 0.0) continue;
    for (int i = 0; i < n; ++i) z_[i] += J_(i, j) * dj;
  }
  // dual direction r = R^-1 d1
  for (int i = q - 1; i >= 0; --i) {
    double s = d_[i];
    for (int k = i + 1; k < q; ++k) s -= R_(i, k) * r_[k];
    r_[i] = s / R_(i, i);
  }
}

bool QpSolver::add_constraint() {
  const int n = n_;
  const int q = q_;
  // One Householder reflection P folds d_[q+1..n) into d_[q]; the same
  // reflection of J's columns q..n keeps d = J' n_p (J2 <- J2 P, P = P').
  // Cheaper than a sweep of Givens rotations: one square root, column sweeps.
  double sigma = 0.0;
  for (int j = q + 1; j < n; ++j) sigma += d_[j] * d_[j];
  if (sigma > 0.0) {
    const double alpha = std::sqrt(d_[q] * d_[q] + sigma);
    const double vq = d_[q] >= 0.0 ? d_[q] + alpha : d_[q] - alpha;  // no cancellation
    const double beta = 2.0 / (vq * vq + sigma);
    double* v = z_.data();  // z_ is free once the step is taken
    v[q] = vq;
    for (int j = q + 1; j < n; ++j) v[j] = d_[j];
    double* w = w_.data();
    for (int i = 0; i < n; ++i) w[i] = 0.0;
    for (int j = q; j < n; ++j) {
      const double vj = v[j];
      const double* col = &J_(0, j);
      for (int i = 0; i < n; ++i) w[i] += col[i] * vj;
    }
    for (int j = q; j < n; ++j) {
      const double bv = beta * v[j];
      double* col = &J_(0, j);
      for (int i = 0; i < n; ++i) col[i] -= w[i] * bv;
    }
    d_[q] = d_[q] >= 0.0 ? -alpha : alpha;
    for (int j = q + 1; j < n; ++j) d_[j] = 0.0;
  }
  if (d_[q] == 0.0) return false;
  for (int i = 0; i <= q; ++i) R_(i, q) = d_[i];
  return true;
}

void QpSolver::drop_constraint(int l) {
  const int n = n_;
  const int q = q_;
  is_active_[active_[l]] = 0;
  // R loses column l; the columns after it shift left and leave a subdiagonal
  for (int k = l; k < q - 1; ++k) {
    for (int i = 0; i <= k + 1; ++i) R_(i, k) = R_(i, k + 1);
  }
  for (int i = 0; i < n; ++i) R_(i, q - 1) = 0.0;
  // restore the triangle with rotations of rows (k, k+1), mirrored on J's columns
  for (int k = l; k < q - 1; ++k) {
    const double a = R_(k, k), b = R_(k + 1, k);
    if (b == 0.0) continue;
    const double h = std::sqrt(a * a + b * b);  // well scaled: std::hypot's care costs more
    const double c = a / h, s = b / h;
    for (int col = k; col < q - 1; ++col) {
      const double x = R_(k, col), y = R_(k + 1, col);
      R_(k, col) = c * x + s * y;
      R_(k + 1, col) = -s * x + c * y;
    }
    R_(k + 1, k) = 0.0;
    for (int i = 0; i < n; ++i) {
      const double x = J_(i, k), y = J_(i, k + 1);
      J_(i, k) = c * x + s * y;
      J_(i, k + 1) = -s * x + c * y;
    }
  }
  // u_ also carries the candidate's multiplier at position q
  for (int k = l; k < q; ++k) {
    active_[k] = active_[k + 1];
    sign_[k] = sign_[k + 1];
    u_[k] = u_[k + 1];
  }
  q_ = q - 1;
}

void QpSolver::find_live(const DenseQp& p) {
  // what is left out has a slack of +inf (an infinite bound) or b >= 0 over a
  // zero row's norm 0 (+inf or NaN): never below -tol, never chosen. Skipping them is
  // the same choice in fewer steps.
  live_count_ = 0;
  for (int c = n_eq_; c < m_; ++c) {
    const int k = c - n_eq_;
    const bool inert = k < n_   ? p.lb[k] == -kInf
                       : k < 2 * n_ ? p.ub[k - n_] == kInf
                                     : p.b_in[k - 2 * n_] >= 0.0 && zero_row(p.A_in, k - 2 * n_);
    if (!inert) live_[live_count_++] = c;
  }
}

int QpSolver::choose_violated(const DenseQp& p, double& s_out) {
  const double tol = options_.feasibility_tol;
  int best = -1, best_warm = -1;
  double worst = -tol, worst_warm = -tol;
  for (int i = 0; i < live_count_; ++i) {
    const int c = live_[i];
    if (is_active_[c]) continue;
    const double s = slack(p, c);
    const double v = s / norms_[c];
    if (v < worst) {
      worst = v;
      best = c;
    }
    if (is_warm_[c] && v < worst_warm) {
      worst_warm = v;
      best_warm = c;
    }
  }
  const int chosen = (options_.warm_start && best_warm >= 0) ? best_warm : best;
  if (chosen >= 0) s_out = slack(p, chosen);
  return chosen;
}

void QpSolver::write_multipliers(const DenseQp& p) {
  lambda_eq_.setZero();
  lambda_bound_.setZero();
  lambda_in_.setZero();
  for (int j = 0; j < q_; ++j) {
    const ConstraintId id = decode(active_[j]);
    switch (id.kind) {
      case ConstraintId::Kind::Equality: lambda_eq_[id.index] = -sign_[j] * u_[j]; break;
      case ConstraintId::Kind::Lower: lambda_bound_[id.index] = -u_[j]; break;
      case ConstraintId::Kind::Upper: lambda_bound_[id.index] = u_[j]; break;
      case ConstraintId::Kind::Inequality: lambda_in_[id.index] = u_[j]; break;
    }
  }
  // from the lower triangle only
  double obj = 0.0;
  for (int j = 0; j < n_; ++j) {
    double hx = 0.5 * p.H(j, j) * x_[j];
    for (int i = j + 1; i < n_; ++i) hx += p.H(i, j) * x_[i];
    obj += x_[j] * (hx + p.f[j]);
  }
  objective_ = obj;
}

// Sizes agree, every number is finite, and each bound pair is an interval
// that is not empty or infinite on the wrong side.
static bool well_formed(const DenseQp& p) {
  const int n = p.n(), n_eq = p.n_eq(), n_in = p.n_in();
  if (n <= 0 || p.H.rows() != n || p.H.cols() != n || p.A_eq.rows() != n_eq ||
      (n_eq > 0 && p.A_eq.cols() != n) || p.lb.size() != n || p.ub.size() != n ||
      p.A_in.rows() != n_in || (n_in > 0 && p.A_in.cols() != n)) {
    return false;
  }
  if (!all_finite(p.H) || !p.f.allFinite() || !all_finite(p.A_eq) || !p.b_eq.allFinite() ||
      !all_finite(p.A_in) || !p.b_in.allFinite()) {
    return false;
  }
  for (int i = 0; i < n; ++i) {
    if (std::isnan(p.lb[i]) || std::isnan(p.ub[i]) || p.lb[i] > p.ub[i] || p.lb[i] == kInf ||
        p.ub[i] == -kInf) {
      return false;
    }
  }
  return true;
}

void QpSolver::start_at_unconstrained_minimum(const DenseQp& p) {
  const int n = p.n();
  for (int j = 0; j < n; ++j) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += J_(i, j) * p.f[i];
    d_[j] = s;
  }
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int j = 0; j < n; ++j) s += J_(i, j) * d_[j];
    x_[i] = -s;
  }
}

void QpSolver::remember_active_set() {
  std::fill(is_warm_.begin(), is_warm_.end(), 0);
  warm_count_ = 0;
  for (int j = 0; j < q_; ++j) {
    if (active_[j] >= n_eq_) {
      warm_[warm_count_++] = active_[j];
      is_warm_[active_[j]] = 1;
    }
  }
}

QpStatus QpSolver::activate_equalities(const DenseQp& p) {
  const int n = p.n(), n_eq = p.n_eq();
  const double dep_tol = options_.dependence_tol;
  for (int k = 0; k < n_eq; ++k) {
    const double raw = slack(p, k);
    const double sign = raw > 0.0 ? -1.0 : 1.0;  // orient so that the slack is <= 0
    const double s = sign * raw;
    apply_jt(p, k, sign);
    compute_step(q_);
    double d2 = 0.0, dn = 0.0;
    for (int j = 0; j < n; ++j) dn += d_[j] * d_[j];
    for (int j = q_; j < n; ++j) d2 += d_[j] * d_[j];  // = n' z
    if (d2 <= dep_tol * dep_tol * std::max(dn, 1.0) || q_ >= n) {
      // dependent on the equalities already active: consistent or not
      if (std::abs(s) > options_.feasibility_tol * std::max(1.0, norms_[k])) {
        return QpStatus::Infeasible;
      }
      continue;
    }
    const double t = -s / d2;
    for (int i = 0; i < n; ++i) x_[i] += t * z_[i];
    for (int j = 0; j < q_; ++j) u_[j] -= t * r_[j];
    u_[q_] = t;
    if (!add_constraint()) return QpStatus::Infeasible;
    active_[q_] = k;
    sign_[q_] = sign;
    is_active_[k] = 1;
    ++q_;
  }

  return QpStatus::Optimal;
}

QpStatus QpSolver::solve(const DenseQp& p) {
  const int n = p.n(), n_eq = p.n_eq(), n_in = p.n_in();
  iterations_ = 0;
  if (!well_formed(p)) return QpStatus::InvalidInput;
  if (n != n_ || n_eq != n_eq_ || n_in != n_in_) reserve(n, n_eq, n_in);
  q_ = 0;
  std::fill(is_active_.begin(), is_active_.end(), 0);
  if (!factorize(p)) return QpStatus::InvalidInput;
  find_live(p);
  // only the equalities' norms and the live constraints' are ever read
  for (int c = 0; c < n_eq_; ++c) norms_[c] = row_norm(p, c);
  for (int i = 0; i < live_count_; ++i) norms_[live_[i]] = row_norm(p, live_[i]);

  start_at_unconstrained_minimum(p);

  const double dep_tol = options_.dependence_tol;
  // Equalities first, each with a full step: they are never dropped, and their
  // multipliers may take either sign.
  QpStatus status = activate_equalities(p);

  while (status == QpStatus::Optimal) {
    double s = 0.0;
    const int p_id = choose_violated(p, s);
    if (p_id < 0) break;
    u_[q_] = 0.0;
    bool added = false;
    while (!added) {
      if (++iterations_ > options_.max_iterations) {
        status = QpStatus::IterationLimit;
        break;
      }
      apply_jt(p, p_id, 1.0);
      compute_step(q_);
      double d2 = 0.0, dn = 0.0;
      for (int j = 0; j < n; ++j) dn += d_[j] * d_[j];
      for (int j = q_; j < n; ++j) d2 += d_[j] * d_[j];
      const bool dependent = q_ >= n || d2 <= dep_tol * dep_tol * std::max(dn, 1.0);
      const double t1 = dependent ? kInf : -s / d2;
      // largest dual step keeping the active inequalities' multipliers >= 0
      double t2 = kInf;
      int l = -1;
      for (int j = 0; j < q_; ++j) {
        if (active_[j] < n_eq_ || r_[j] <= 0.0) continue;
        const double ratio = u_[j] / r_[j];
        if (ratio < t2) {
          t2 = ratio;
          l = j;
        }
      }
      const double t = std::min(t1, t2);
      if (t == kInf) {
        status = QpStatus::Infeasible;  // no dual step bounds the candidate: no feasible x
        break;
      }
      for (int j = 0; j < q_; ++j) u_[j] -= t * r_[j];
      u_[q_] += t;
      if (!dependent) {
        for (int i = 0; i < n; ++i) x_[i] += t * z_[i];
        s += t * d2;
      }
      if (!dependent && t1 <= t2) {
        if (!add_constraint()) {
          status = QpStatus::Infeasible;
          break;
        }
        active_[q_] = p_id;
        sign_[q_] = 1.0;
        is_active_[p_id] = 1;
        ++q_;
        added = true;
      } else {
        drop_constraint(l);
      }
    }
  }

  write_multipliers(p);
  if (status == QpStatus::Optimal) remember_active_set();
  return status;
}

}  // namespace vsnet::qp
