#pragma once
// Levinson's recursion: x = T⁻¹ y for the symmetric positive-definite Toeplitz matrix T with
// first column r, order n, in O(n²) and no storage beyond the forward vector f (n values,
// the caller's). Shared by the runtime's delayed output (delayed_heave.h) and the design
// side's FIR Wiener check (limit/wiener.cpp). False, with x not meaningful, when a pivot is
// not positive (T not positive definite, or rounding at the edge of it) or x is not finite.
//
// Row by row too (levinson_first, then levinson_row for k = 1 … n − 1): a controller spreads
// the solve over samples, one row at a time, and the row keeps no state of its own beyond k.
#include <cmath>
#include <cstddef>

namespace heavekit::runtime {

inline bool levinson_first(const double* r, const double* y, double* f, double* x) noexcept {
  if (!(r[0] > 0.0)) return false;
  f[0] = 1.0 / r[0];
  x[0] = y[0] / r[0];
  return true;
}

// Row k ≥ 1: f and x from order k to order k + 1.
inline bool levinson_row(const double* r, const double* y, double* f, double* x, std::size_t k) noexcept {
  double ef = 0.0, ex = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    ef += r[k - i] * f[i];
    ex += r[k - i] * x[i];
  }
  const double d = 1.0 - ef * ef;
  if (!(d > 0.0)) return false;
  const double inv_d = 1.0 / d;  // one divide a row: a software double divide is ~100 instructions
  f[k] = 0.0;
  for (std::size_t i = 0; 2 * i <= k; ++i) {  // [f; 0] − ef [0; reversed f], in place, in pairs
    const double a = f[i], b = f[k - i];
    f[i] = (a - ef * b) * inv_d;
    if (k - i != i) f[k - i] = (b - ef * a) * inv_d;
  }
  x[k] = 0.0;
  const double gain = y[k] - ex;
  for (std::size_t i = 0; i <= k; ++i) x[i] += gain * f[k - i];
  return true;
}

inline bool all_finite(const double* x, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}

inline bool levinson_solve(const double* r, const double* y, double* f, double* x, std::size_t n) noexcept {
  if (n == 0 || !levinson_first(r, y, f, x)) return false;
  for (std::size_t k = 1; k < n; ++k)
    if (!levinson_row(r, y, f, x, k)) return false;
  return all_finite(x, n);
}

}  // namespace heavekit::runtime
