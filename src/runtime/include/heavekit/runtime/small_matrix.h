#pragma once
// Fixed-size dense matrices in double for the runtime's design steps (observer_design.h,
// sea_model_fit.h): the few operations a Kalman design needs, no heap, no exceptions. Not
// for the per-sample path, which runs in the filter's own type on plain arrays.
#include <cmath>
#include <cstddef>
#include <utility>

namespace heavekit::runtime {

// On plain arrays, in any type (the per-sample path's helpers use it in T): the leading n×n
// block's lower triangle becomes L, a = L Lᵀ. False, with the block half overwritten, when it
// is not positive definite or not finite.
template <class T, std::size_t N>
bool cholesky_lower_in_place(T (&a)[N][N], int n) noexcept {
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < k; ++j) {
      T s = a[k][j];
      for (int i = 0; i < j; ++i) s -= a[k][i] * a[j][i];
      a[k][j] = s / a[j][j];
    }
    T d = a[k][k];
    for (int i = 0; i < k; ++i) d -= a[k][i] * a[k][i];
    if (!(d > T(0)) || !std::isfinite(d)) return false;
    a[k][k] = std::sqrt(d);
  }
  return true;
}

template <std::size_t R, std::size_t C>
struct Matrix {
  double a[R][C];
  double& operator()(std::size_t i, std::size_t j) noexcept { return a[i][j]; }
  double operator()(std::size_t i, std::size_t j) const noexcept { return a[i][j]; }
  static Matrix zero() noexcept {
    Matrix m;
    for (auto& row : m.a)
      for (double& v : row) v = 0.0;
    return m;
  }
  static Matrix identity() noexcept {
    Matrix m = zero();
    for (std::size_t i = 0; i < R && i < C; ++i) m.a[i][i] = 1.0;
    return m;
  }
};

template <std::size_t R, std::size_t K, std::size_t C>
Matrix<R, C> operator*(const Matrix<R, K>& x, const Matrix<K, C>& y) noexcept {
  Matrix<R, C> m = Matrix<R, C>::zero();
  for (std::size_t i = 0; i < R; ++i)
    for (std::size_t k = 0; k < K; ++k) {
      const double v = x.a[i][k];
      if (v == 0.0) continue;  // the sea models are block triangular: half the products are zero
      for (std::size_t j = 0; j < C; ++j) m.a[i][j] += v * y.a[k][j];
    }
  return m;
}

template <std::size_t R, std::size_t C>
Matrix<R, C> operator+(Matrix<R, C> x, const Matrix<R, C>& y) noexcept {
  for (std::size_t i = 0; i < R; ++i)
    for (std::size_t j = 0; j < C; ++j) x.a[i][j] += y.a[i][j];
  return x;
}

template <std::size_t R, std::size_t C>
Matrix<R, C> operator*(double s, Matrix<R, C> x) noexcept {
  for (auto& row : x.a)
    for (double& v : row) v *= s;
  return x;
}

template <std::size_t R, std::size_t C>
Matrix<C, R> transpose(const Matrix<R, C>& x) noexcept {
  Matrix<C, R> m;
  for (std::size_t i = 0; i < R; ++i)
    for (std::size_t j = 0; j < C; ++j) m.a[j][i] = x.a[i][j];
  return m;
}

template <std::size_t N>
void symmetrize(Matrix<N, N>& x) noexcept {
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = 0; j < i; ++j) x.a[i][j] = x.a[j][i] = 0.5 * (x.a[i][j] + x.a[j][i]);
}

template <std::size_t R, std::size_t C>
double max_abs(const Matrix<R, C>& x) noexcept {
  double m = 0.0;
  for (const auto& row : x.a)
    for (double v : row) m = std::fmax(m, std::fabs(v));
  return m;
}

template <std::size_t R, std::size_t C>
bool all_finite(const Matrix<R, C>& x) noexcept {
  for (const auto& row : x.a)
    for (double v : row)
      if (!std::isfinite(v)) return false;
  return true;
}

// X = A⁻¹ B by Gaussian elimination with partial pivoting, in place on copies. False when A
// is singular to working precision.
template <std::size_t N, std::size_t C>
bool solve(Matrix<N, N> A, Matrix<N, C>& B) noexcept {
  for (std::size_t k = 0; k < N; ++k) {
    std::size_t p = k;
    for (std::size_t i = k + 1; i < N; ++i)
      if (std::fabs(A.a[i][k]) > std::fabs(A.a[p][k])) p = i;
    if (!(std::fabs(A.a[p][k]) > 1e-300)) return false;
    if (p != k) {
      for (std::size_t j = 0; j < N; ++j) std::swap(A.a[k][j], A.a[p][j]);
      for (std::size_t j = 0; j < C; ++j) std::swap(B.a[k][j], B.a[p][j]);
    }
    const double inv = 1.0 / A.a[k][k];
    for (std::size_t i = k + 1; i < N; ++i) {
      const double f = A.a[i][k] * inv;
      if (f == 0.0) continue;
      for (std::size_t j = k; j < N; ++j) A.a[i][j] -= f * A.a[k][j];
      for (std::size_t j = 0; j < C; ++j) B.a[i][j] -= f * B.a[k][j];
    }
  }
  for (std::size_t k = N; k-- > 0;) {
    const double inv = 1.0 / A.a[k][k];
    for (std::size_t j = 0; j < C; ++j) {
      double s = B.a[k][j];
      for (std::size_t i = k + 1; i < N; ++i) s -= A.a[k][i] * B.a[i][j];
      B.a[k][j] = s * inv;
    }
  }
  return all_finite(B);
}

}  // namespace heavekit::runtime
