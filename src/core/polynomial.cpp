#include "core/polynomial.h"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace heavekit {

Polynomial::Polynomial(std::vector<double> c) : coefficients_(std::move(c)) {
  auto first_nonzero = std::find_if(coefficients_.begin(), coefficients_.end(),
                                    [](double x) { return x != 0.0; });
  coefficients_.erase(coefficients_.begin(), first_nonzero);
}

std::complex<double> Polynomial::operator()(std::complex<double> s) const {
  std::complex<double> acc = 0.0;
  for (double c : coefficients_) acc = acc * s + c;
  return acc;
}

Polynomial Polynomial::operator*(const Polynomial& other) const {
  return Polynomial(poly_multiply(coefficients_, other.coefficients_));
}

Polynomial Polynomial::operator+(const Polynomial& other) const {
  const std::size_t n = std::max(coefficients_.size(), other.coefficients_.size());
  std::vector<double> out(n, 0.0);
  // Align on the constant term (the end of the highest-first arrays).
  for (std::size_t i = 0; i < coefficients_.size(); ++i)
    out[n - coefficients_.size() + i] += coefficients_[i];
  for (std::size_t i = 0; i < other.coefficients_.size(); ++i)
    out[n - other.coefficients_.size() + i] += other.coefficients_[i];
  return Polynomial(std::move(out));
}

Polynomial Polynomial::scaled(double factor) const {
  std::vector<double> out = coefficients_;
  for (double& c : out) c *= factor;
  return Polynomial(std::move(out));
}

Polynomial Polynomial::reflected() const {
  std::vector<double> out = coefficients_;
  const int n = degree();
  for (int i = 0; i <= n; ++i)
    if ((n - i) % 2 == 1) out[static_cast<std::size_t>(i)] = -out[static_cast<std::size_t>(i)];
  return Polynomial(std::move(out));
}

std::vector<std::complex<double>> Polynomial::roots() const {
  const int n = degree();
  if (n < 1) return {};
  // Trailing zero coefficients are roots at the origin: peel them off exactly.
  std::vector<std::complex<double>> result;
  std::size_t size = coefficients_.size();
  while (size > 1 && coefficients_[size - 1] == 0.0) {
    result.emplace_back(0.0, 0.0);
    --size;
  }
  const int m = static_cast<int>(size) - 1;
  if (m >= 1) {
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(m, m);
    for (int j = 0; j < m; ++j)
      companion(0, j) = -coefficients_[static_cast<std::size_t>(j + 1)] / coefficients_[0];
    for (int i = 1; i < m; ++i) companion(i, i - 1) = 1.0;
    Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, false);
    const auto& values = solver.eigenvalues();
    for (int i = 0; i < m; ++i) result.push_back(values[i]);
  }
  return result;
}

}  // namespace heavekit
