// Lyapunov method: the controllability Gramian P solves A P + P Aᵀ + B Bᵀ = 0 and
// σ² = C P Cᵀ. Solved by Bartels-Stewart on the complex Schur form A = U T Uᴴ, which is
// backward stable (a Kronecker-product solve is not, for widely spread poles).
#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/state_space.h"
#include "variance/lyapunov.h"
#include "variance/variance.h"

namespace heavekit {

// Solves A P + P Aᵀ + Q = 0 for Hurwitz A.
Eigen::MatrixXd solve_continuous_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  using Eigen::MatrixXcd;
  const Eigen::Index n = A.rows();
  Eigen::ComplexSchur<Eigen::MatrixXd> schur(A);
  const MatrixXcd& T = schur.matrixT();
  const MatrixXcd& U = schur.matrixU();
  // T X + X Tᴴ = F with F = -Uᴴ Q U, X = Uᴴ P U; column j of X needs columns k > j.
  MatrixXcd F = -(U.adjoint() * Q.cast<std::complex<double>>() * U);
  MatrixXcd X = MatrixXcd::Zero(n, n);
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    Eigen::VectorXcd rhs = F.col(j);
    for (Eigen::Index k = j + 1; k < n; ++k) rhs -= std::conj(T(j, k)) * X.col(k);
    MatrixXcd M = T;
    M.diagonal().array() += std::conj(T(j, j));
    X.col(j) = M.triangularView<Eigen::Upper>().solve(rhs);
  }
  const MatrixXcd P = U * X * U.adjoint();
  return 0.5 * (P.real() + P.real().transpose());
}

namespace detail {

VarianceResult variance_lyapunov(const TransferFunction& h) {
  const StateSpace ss = realize(h);
  const Eigen::MatrixXd P = solve_continuous_lyapunov(ss.A, ss.B * ss.B.transpose());
  VarianceResult r;
  r.status = VarianceStatus::ok;
  r.value = (ss.C * P * ss.C.transpose())(0, 0);
  return r;
}

}  // namespace detail
}  // namespace heavekit
