#pragma once
// The observer's steady filter in the filter's type T (float on a controller), its gains
// apart from its state (iir1's habit):
//     x⁻ = Φ x;   ν = a − H x⁻;   x = x⁻ + K ν;   heave Cp x, rate Cv x,
// with Φ lower block triangular (observer_design.h): the products outside the pattern are
// skipped, and the eigenvalues stay the sections' own when Φ is rounded to float.
#include <cstddef>

#include "heavekit/runtime/observer_design.h"

namespace heavekit::runtime {

template <class T, std::size_t n>
struct SteadyKalman {
  T phi[n][n] = {}, k[n] = {}, h[n] = {}, cp[n] = {}, cv[n] = {};
  void set(const ObserverDesign& d) noexcept {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) phi[i][j] = T(d.Phi(i, j));
      k[i] = T(d.K(i, 0)), h[i] = T(d.H(0, i)), cp[i] = T(d.Cp(0, i)), cv[i] = T(d.Cv(0, i));
    }
  }
  // Φ is lower block triangular (observer_design.h): section k's two rows reach columns
  // ≤ 2k + 1, the bias row only itself: 85 of the 169 products. The two rows of a section
  // are summed together, each x[j] loaded once (a tenth less time than row by row, measured;
  // each sum in the same order, so the same bits).
  T step(T (&x)[n], T u, bool good) const noexcept {  // returns the innovation (0 when not good)
    static_assert(n % 2 == 1, "SteadyKalman: sections of two rows, and the bias last");
    T next[n];
    for (std::size_t r = 0; r + 1 < n; r += 2) {
      T a = T(0), b = T(0);
      for (std::size_t j = 0; j < r + 2; ++j) a += phi[r][j] * x[j], b += phi[r + 1][j] * x[j];
      next[r] = a, next[r + 1] = b;
    }
    next[n - 1] = phi[n - 1][n - 1] * x[n - 1];
    T innovation = T(0);
    if (good) {
      innovation = u;
      for (std::size_t i = 0; i < n; ++i) innovation -= h[i] * next[i];
      for (std::size_t i = 0; i < n; ++i) next[i] += k[i] * innovation;
    }
    for (std::size_t i = 0; i < n; ++i) x[i] = next[i];
    return innovation;
  }
  T heave(const T (&x)[n]) const noexcept {
    T p = T(0);
    for (std::size_t i = 0; i < n; ++i) p += cp[i] * x[i];
    return p;
  }
  T rate(const T (&x)[n]) const noexcept {
    T v = T(0);
    for (std::size_t i = 0; i < n; ++i) v += cv[i] * x[i];
    return v;
  }
};

}  // namespace heavekit::runtime
