#include "core/state_space.h"

#include <cmath>
#include <stdexcept>

namespace heavekit {
namespace {

// Parlett-Reinsch balancing with powers of two (exact scaling): T^-1 A T with T diagonal
// so that row and column norms are comparable.
Eigen::VectorXd balance(Eigen::MatrixXd& A) {
  const int n = static_cast<int>(A.rows());
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(n);
  bool converged = false;
  for (int sweep = 0; sweep < 100 && !converged; ++sweep) {
    converged = true;
    for (int i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs(A(j, i));
        r += std::abs(A(i, j));
      }
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0;
      const double s = c + r;
      while (c < r / 2.0) { c *= 2.0; r /= 2.0; f *= 2.0; }
      while (c >= r * 2.0) { c /= 2.0; r *= 2.0; f /= 2.0; }
      if ((c + r) < 0.95 * s) {
        converged = false;
        scale(i) *= f;
        A.row(i) /= f;
        A.col(i) *= f;
      }
    }
  }
  return scale;
}

}  // namespace

StateSpace realize(const TransferFunction& h) {
  if (!h.is_proper()) throw std::invalid_argument("state-space realization: transfer function is improper");
  const auto& den = h.denominator().coefficients();
  const int n = h.denominator().degree();
  const double a0 = den[0];
  // Numerator padded to n+1 coefficients, both normalized by a0.
  std::vector<double> num(static_cast<std::size_t>(n + 1), 0.0);
  const auto& b = h.numerator().coefficients();
  for (std::size_t i = 0; i < b.size(); ++i) num[num.size() - b.size() + i] = b[i] / a0;

  StateSpace ss;
  ss.D = num[0];
  ss.A = Eigen::MatrixXd::Zero(n, n);
  ss.B = Eigen::VectorXd::Zero(n);
  ss.C = Eigen::RowVectorXd::Zero(n);
  if (n == 0) return ss;
  for (int j = 0; j < n; ++j) ss.A(0, j) = -den[static_cast<std::size_t>(j + 1)] / a0;
  for (int i = 1; i < n; ++i) ss.A(i, i - 1) = 1.0;
  ss.B(0) = 1.0;
  for (int j = 0; j < n; ++j)
    ss.C(j) = num[static_cast<std::size_t>(j + 1)] - ss.D * den[static_cast<std::size_t>(j + 1)] / a0;

  // A -> T^-1 A T, B -> T^-1 B, C -> C T.
  const Eigen::VectorXd t = balance(ss.A);
  ss.B = ss.B.cwiseQuotient(t);
  ss.C = ss.C.cwiseProduct(t.transpose());
  return ss;
}

}  // namespace heavekit
