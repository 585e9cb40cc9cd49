#pragma once
// The observer's steady filter in the filter's type T (float on a controller), its gains
// apart from its state (iir1's habit):
//     x⁻ = Φ x;   ν = a − H x⁻;   x = x⁻ + K ν;   heave Cp x, rate Cv x,
// with Φ lower block triangular (observer_design.h): the products outside the pattern are
// skipped (by groups of rows, below), and the eigenvalues stay the sections' own when Φ is
// rounded to float.
#include <cstddef>
#include <utility>

#include "heavekit/runtime/observer_design.h"

namespace heavekit::runtime {

template <class T, std::size_t n>
struct SteadyKalman {
  static constexpr std::size_t sea_states = n - 1;  // the bias last
  // Φ x is summed over groups of `lanes` rows, each group over the columns its rows reach.
  // Where the target has 16-byte vectors, four rows: one register of floats, two of doubles
  // (measured on the 2-core host, BM_ObserverStep: 4 beat 2, 6 and 12 rows in both types;
  // double 74.5 → 71 ns at 4). Else a section (two rows), where the groups are the pattern
  // itself: 85 of the 169 products.
#if defined(__SSE2__) || defined(__ARM_NEON) || defined(__ALTIVEC__)
  static constexpr std::size_t lanes = 4;
#else
  static constexpr std::size_t lanes = 2;
#endif
  static_assert(n % 2 == 1 && sea_states % lanes == 0, "SteadyKalman: sections of two rows, and the bias last");
  T phi_by_column[n][n] = {}, k[n] = {}, h[n] = {}, cp[n] = {}, cv[n] = {};  // column j is Φ(·, j)
  void set(const ObserverDesign& d) noexcept {
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t i = 0; i < n; ++i) phi_by_column[j][i] = T(d.Phi(i, j));
      k[j] = T(d.K(j, 0)), h[j] = T(d.H(0, j)), cp[j] = T(d.Cp(0, j)), cv[j] = T(d.Cv(0, j));
    }
  }
  T phi(std::size_t i, std::size_t j) const noexcept { return phi_by_column[j][i]; }
  T step(T (&x)[n], T u, bool good) const noexcept {  // returns the innovation (0 when not good)
    T next[n];
    row_groups(x, next, std::make_index_sequence<sea_states / lanes>());
    next[n - 1] = phi_by_column[n - 1][n - 1] * x[n - 1];
    if (!good) {
      for (std::size_t i = 0; i < n; ++i) x[i] = next[i];
      return T(0);
    }
    T innovation = u;
    for (std::size_t i = 0; i < n; ++i) innovation -= h[i] * next[i];
    for (std::size_t i = 0; i < n; ++i) x[i] = next[i] + k[i] * innovation;
    return innovation;
  }

 private:
  // Rows g … g + lanes − 1 of Φ x reach columns ≤ g + lanes − 1 (Φ is lower block triangular
  // by sections of two rows). Each row's sum runs over its columns in ascending order, as a
  // row-by-row loop's would (the products beyond a row's section are the pattern's zeros,
  // and adding one leaves a sum as it is): the same bits. The columns are written out, not
  // looped: GCC's loop vectorizer took such a loop across its columns, with shuffles, at
  // twice the time of the scalar loop; written out, a column of a group is one vector product
  // and sum (BM_ObserverStep<float> 74 → 60–63 ns on the 2-core host, 2026-12-22).
  template <std::size_t... group>
  void row_groups(const T (&x)[n], T (&next)[n], std::index_sequence<group...>) const noexcept {
    (row_group<lanes * group>(x, next, std::make_index_sequence<lanes * group + lanes>()), ...);
  }
  template <std::size_t g, std::size_t... column>
  void row_group(const T (&x)[n], T (&next)[n], std::index_sequence<column...>) const noexcept {
    T sum[lanes] = {};
    ((add_column(sum, phi_by_column[column] + g, x[column])), ...);
    for (std::size_t l = 0; l < lanes; ++l) next[g + l] = sum[l];
  }
  static void add_column(T (&sum)[lanes], const T* column, T x) noexcept {
    for (std::size_t l = 0; l < lanes; ++l) sum[l] += column[l] * x;
  }

 public:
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
