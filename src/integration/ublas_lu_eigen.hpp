// odeint's Rosenbrock4 stepper hard-codes uBLAS matrices and calls ublas::lu_factorize and
// ublas::lu_substitute (one factorisation and six solves per step). uBLAS's generic
// expression-template LU costs ~8 instructions per flop: with the paper's FOPID (48 states)
// it was 80 % of a closed-loop run. These explicit specialisations for exactly the types
// odeint uses hand the work to Eigen's partial-pivoting LU, in place in the uBLAS storage.
// The permutation is kept in Eigen's form (P A = L U, P given by its indices); only these
// two functions read it, and odeint passes it from one to the other untouched.
// Include after <boost/numeric/ublas/lu.hpp> and before odeint's rosenbrock4.hpp, and only in
// src/integration/integrator.cpp: a second translation unit instantiating Rosenbrock4
// without these specialisations would break the one-definition rule (two conventions).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <boost/numeric/ublas/lu.hpp>
#include <boost/numeric/ublas/matrix.hpp>
#include <boost/numeric/ublas/vector.hpp>
#include <vector>

namespace boost {
namespace numeric {
namespace ublas {

namespace cdcr_lu {
using Mat = matrix<double>;  // row major, contiguous (unbounded_array)
using Perm = permutation_matrix<std::size_t>;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}  // namespace cdcr_lu

template <>
inline cdcr_lu::Mat::size_type lu_factorize<cdcr_lu::Mat, cdcr_lu::Perm>(cdcr_lu::Mat& m, cdcr_lu::Perm& pm) {
  const auto n = static_cast<Eigen::Index>(m.size1());
  Eigen::Map<cdcr_lu::RowMajor> a(&m.data()[0], n, n);
  Eigen::PartialPivLU<Eigen::Ref<cdcr_lu::RowMajor>> lu(a);  // in place: a holds L (unit lower) and U
  const auto& idx = lu.permutationP().indices();
  for (Eigen::Index i = 0; i < n; ++i) pm(static_cast<std::size_t>(i)) = static_cast<std::size_t>(idx[i]);
  for (Eigen::Index i = 0; i < n; ++i)  // uBLAS's contract: 0, or 1 + the first singular row
    if (a(i, i) == 0.0) return static_cast<cdcr_lu::Mat::size_type>(i + 1);
  return 0;
}

template <>
inline void lu_substitute<cdcr_lu::Mat, std::size_t, unbounded_array<std::size_t>, vector<double>>(
    const cdcr_lu::Mat& m, const permutation_matrix<std::size_t, unbounded_array<std::size_t>>& pm, vector<double>& mv) {
  const auto n = static_cast<Eigen::Index>(m.size1());
  Eigen::Map<const cdcr_lu::RowMajor> lu(&m.data()[0], n, n);
  Eigen::Map<Eigen::VectorXd> v(&mv.data()[0], n);
  thread_local std::vector<double> buffer;
  buffer.resize(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) buffer[pm(static_cast<std::size_t>(i))] = v[i];  // P v
  v = Eigen::Map<const Eigen::VectorXd>(buffer.data(), n);
  lu.triangularView<Eigen::UnitLower>().solveInPlace(v);
  lu.triangularView<Eigen::Upper>().solveInPlace(v);
}

}  // namespace ublas
}  // namespace numeric
}  // namespace boost
