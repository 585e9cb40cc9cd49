#pragma once
// The time-varying Kalman step on an observer design (observer_design.h), in double:
//     x⁻ = Φ x,  P⁻ = Φ P Φᵀ + Qd;   S = H P⁻ Hᵀ + R,  x = x⁻ + P⁻Hᵀ (u − H x⁻) / S,  P = P⁻ − P⁻HᵀH P⁻ / S
// on Φ's lower block-triangular pattern (row i reaches column (i | 1), the bias row only
// itself), P kept exactly symmetric (its upper triangle computed and mirrored). The
// observer family runs it from power-on, after a switch, a gap or a bias step
// (heave_observer.h); the other families' power-on estimate runs it too (power_on_estimate.h).
#include <cstddef>

#include "heavekit/runtime/observer_design.h"

namespace heavekit::runtime {

struct TimeVaryingKalman {
  static constexpr std::size_t n = ObserverDesign::states;
  using Square = ObserverDesign::Square;

  // One sample on `d`: x and P in place, `u` a measurement when `good` (else a prediction
  // only). Returns the innovation (0 when not good), its predicted variance S into
  // *innovation_var when given. `M`: workspace for Φ P.
  static double step(const ObserverDesign& d, const double (&h)[n], double (&x)[n], Square& P, double (&M)[n][n], double u,
                     bool good, double* innovation_var = nullptr) noexcept {
    double next[n], innovation = 0.0;
    for (std::size_t r = 0; r + 1 < n; r += 2) {  // a section's two rows at once (steady_kalman.h)
      double a = 0.0, b = 0.0;
      for (std::size_t j = 0; j < r + 2; ++j) a += d.Phi(r, j) * x[j], b += d.Phi(r + 1, j) * x[j];
      next[r] = a, next[r + 1] = b;
    }
    next[n - 1] = d.Phi(n - 1, n - 1) * x[n - 1];
    propagate_covariance(d, P, M);
    if (good) {
      double ph[n], hph = d.R;
      innovation = u;
      for (std::size_t i = 0; i < n; ++i) {
        ph[i] = 0.0;
        for (std::size_t j = 0; j < n; ++j) ph[i] += P(i, j) * h[j];
        innovation -= h[i] * next[i];
        hph += h[i] * ph[i];
      }
      if (innovation_var) *innovation_var = hph;
      for (std::size_t i = 0; i < n; ++i) next[i] += ph[i] / hph * innovation;
      for (std::size_t i = 0; i < n; ++i)  // P − PHᵀHP/S: exact for the optimal gain
        for (std::size_t j = i; j < n; ++j) P(i, j) = P(j, i) = P(i, j) - ph[i] * ph[j] / hph;
    }
    for (std::size_t i = 0; i < n; ++i) x[i] = next[i];
    return innovation;
  }

  // P ← Φ P Φᵀ + Qd on Φ's pattern, the upper triangle computed and mirrored: about a third
  // of the dense products (2.2 µs a sample before, on the host).
  static void propagate_covariance(const ObserverDesign& d, Square& P, double (&M)[n][n]) noexcept {
    for (std::size_t r = 0; r + 1 < n; r += 2)  // M = Φ P, a section's two rows at once
      for (std::size_t k = 0; k < n; ++k) {
        double a = 0.0, b = 0.0;
        for (std::size_t j = 0; j < r + 2; ++j) a += d.Phi(r, j) * P(j, k), b += d.Phi(r + 1, j) * P(j, k);
        M[r][k] = a, M[r + 1][k] = b;
      }
    for (std::size_t k = 0; k < n; ++k) M[n - 1][k] = d.Phi(n - 1, n - 1) * P(n - 1, k);
    for (std::size_t r = 0; r < n; r += 2)  // rows r and r + 1 of M Φᵀ + Qd together, k ≥ the row
      for (std::size_t k = r; k < n; ++k) {
        const std::size_t last = k + 1 < n ? (k | 1u) + 1 : n;
        const std::size_t first = k + 1 < n ? 0 : n - 1;
        const bool both = r + 1 < n && k > r;
        double a = d.Qd(r, k), b = both ? d.Qd(r + 1, k) : 0.0;
        for (std::size_t j = first; j < last; ++j) {
          a += M[r][j] * d.Phi(k, j);
          if (both) b += M[r + 1][j] * d.Phi(k, j);
        }
        P(r, k) = P(k, r) = a;
        if (both) P(r + 1, k) = P(k, r + 1) = b;
      }
  }
};

}  // namespace heavekit::runtime
