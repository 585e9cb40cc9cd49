#pragma once
// Real polynomials in s. Coefficients are stored HIGHEST POWER FIRST everywhere in
// heavekit (SciPy/MATLAB order): {1, 2, 3} is s^2 + 2 s + 3.
#include <complex>
#include <vector>

namespace heavekit {

// Coefficient-level operations, templated so the same code runs on double and on
// automatic-differentiation scalars (design/ uses Eigen's AutoDiffScalar).
template <class T>
std::vector<T> poly_multiply(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.empty() || b.empty()) return {};
  std::vector<T> out(a.size() + b.size() - 1, T(0));
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) out[i + j] += a[i] * b[j];
  return out;
}

// p(iω) as (real, imaginary) parts, without std::complex so AutoDiff scalars work.
template <class T>
void poly_eval_imag_axis(const std::vector<T>& p, const T& omega, T& re, T& im) {
  // Horner in complex arithmetic: acc = acc * (iω) + c.
  re = T(0);
  im = T(0);
  for (const T& c : p) {
    T new_re = -im * omega + c;
    T new_im = re * omega;
    re = new_re;
    im = new_im;
  }
}

class Polynomial {
 public:
  Polynomial() = default;
  explicit Polynomial(std::vector<double> coefficients_highest_first);

  // Leading zeros are stripped; the zero polynomial has degree -1 and no coefficients.
  int degree() const { return static_cast<int>(coefficients_.size()) - 1; }
  bool is_zero() const { return coefficients_.empty(); }
  const std::vector<double>& coefficients() const { return coefficients_; }
  double leading() const { return coefficients_.empty() ? 0.0 : coefficients_.front(); }

  std::complex<double> operator()(std::complex<double> s) const;
  Polynomial operator*(const Polynomial& other) const;
  Polynomial operator+(const Polynomial& other) const;
  Polynomial scaled(double factor) const;
  // p(-s), used in spectral factor identities.
  Polynomial reflected() const;
  // Roots as eigenvalues of the companion matrix (Eigen).
  std::vector<std::complex<double>> roots() const;

 private:
  std::vector<double> coefficients_;
};

}  // namespace heavekit
