#pragma once
// A DenseQp handed to ALGLIB's minqp, the independent oracle of the QP tests
// and the reference of the QP benchmark (test_qp.cpp, tests/bench/bench_qp.cpp).
#include <cmath>

#include <optimization.h>  // ALGLIB

#include "vsnet/qp/dense_qp.h"

namespace vsnet::test {

/// Creates `state` holding `p`: the cost from H's lower triangle (the one
/// vsnet's solver reads) and f, the bounds (an infinite one as ALGLIB's
/// infinity), the equalities and the inequalities as dense rows with
/// [b, b] and (-inf, b] ranges. The algorithm is left to the caller.
inline void load_into_alglib(const qp::DenseQp& p, alglib::minqpstate& state) {
  const int n = p.n();
  alglib::minqpcreate(n, state);
  alglib::real_2d_array H;
  H.setlength(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) H[i][j] = i >= j ? p.H(i, j) : p.H(j, i);
  alglib::real_1d_array f, lb, ub;
  f.setlength(n);
  lb.setlength(n);
  ub.setlength(n);
  for (int i = 0; i < n; ++i) {
    f[i] = p.f[i];
    lb[i] = std::isinf(p.lb[i]) ? alglib::fp_neginf : p.lb[i];
    ub[i] = std::isinf(p.ub[i]) ? alglib::fp_posinf : p.ub[i];
  }
  alglib::minqpsetquadraticterm(state, H);
  alglib::minqpsetlinearterm(state, f);
  alglib::minqpsetbc(state, lb, ub);
  const int m = p.n_eq() + p.n_in();
  if (m == 0) return;
  alglib::real_2d_array A;
  alglib::real_1d_array al, au;
  A.setlength(m, n);
  al.setlength(m);
  au.setlength(m);
  for (int k = 0; k < p.n_eq(); ++k) {
    for (int i = 0; i < n; ++i) A[k][i] = p.A_eq(k, i);
    al[k] = au[k] = p.b_eq[k];
  }
  for (int k = 0; k < p.n_in(); ++k) {
    for (int i = 0; i < n; ++i) A[p.n_eq() + k][i] = p.A_in(k, i);
    al[p.n_eq() + k] = alglib::fp_neginf;
    au[p.n_eq() + k] = p.b_in[k];
  }
  alglib::minqpsetlc2dense(state, A, al, au, m);
}

}  // namespace vsnet::test
