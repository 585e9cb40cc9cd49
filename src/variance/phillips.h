#pragma once
// Åström's recursive algorithm for the Phillips integral
//     I = (1/2πi) ∮ B(s) B(-s) / (A(s) A(-s)) ds = (1/2π) ∫ |B(iω)/A(iω)|² dω      (eq. 9)
// (K. J. Åström, Introduction to Stochastic Control Theory, 1970, ch. 5, sec. 5.3).
// It runs the Routh table of A alongside the reduction of B: with
//     α_k = a_0^k / a_1^k,  β_k = b_1^k / a_1^k,   I = Σ_k β_k² / (2 α_k),
// O(n²) operations, exact up to rounding. A positive pivot a_1^k at every step is the
// Routh-Hurwitz condition, so the same pass proves stability.
//
// Templated on the scalar so automatic differentiation (Eigen's AutoDiffScalar) gets
// exact gradients of noise variances with respect to filter parameters.
#include <cstddef>
#include <vector>

namespace heavekit {

enum class PhillipsStatus { ok, not_hurwitz, not_strictly_proper };

// a: denominator, degree n (n+1 coefficients, highest first, a[0] != 0).
// b: numerator of degree < n (at most n coefficients, highest first).
template <class T>
PhillipsStatus phillips_integral(std::vector<T> a, const std::vector<T>& b_in, T& integral) {
  integral = T(0);
  const std::size_t n = a.size() - 1;
  if (a.size() < 2 || b_in.size() > n) return PhillipsStatus::not_strictly_proper;
  if (a[0] < T(0))
    for (T& c : a) c = -c;  // A(s)A(-s) is unchanged by the sign of A.
  // b padded to n coefficients: b_1 .. b_n stored at b[0] .. b[n-1].
  std::vector<T> b(n, T(0));
  for (std::size_t i = 0; i < b_in.size(); ++i) b[n - b_in.size() + i] = b_in[i];

  for (std::size_t k = n; k >= 1; --k) {
    // Live polynomials: a[0..k] (degree k) and b[0..k-1] (degree k-1).
    if (!(a[1] > T(0))) return PhillipsStatus::not_hurwitz;
    const T alpha = a[0] / a[1];
    const T beta = b[0] / a[1];
    integral += beta * beta / (T(2) * alpha);
    // Routh step: a_i <- a_{i+1} (i even), a_{i+1} - α a_{i+2} (i odd).
    for (std::size_t i = 0; i < k; ++i) {
      const T next2 = (i + 2 <= k) ? a[i + 2] : T(0);
      a[i] = (i % 2 == 0) ? a[i + 1] : a[i + 1] - alpha * next2;
    }
    // b_i <- b_{i+1} (i odd), b_{i+1} - β a_{i+1} (i even), with the OLD a: the odd
    // entries of the old a are the even-index entries of the new one (a_i^{k-1} = a_{i+1}^k
    // for i even), so read them from there.
    for (std::size_t i = 1; i + 1 <= k; ++i) {
      // old a_{i+1} for i even equals new a_i (i even) -- stored at a[i].
      b[i - 1] = (i % 2 == 1) ? b[i] : b[i] - beta * a[i];
    }
    if (k == 1) break;
  }
  return PhillipsStatus::ok;
}

}  // namespace heavekit
