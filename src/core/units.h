#pragma once
// THE NOISE CONVENTION, stated once for all of heavekit.
//
// White accelerometer noise n(t) is described by its two-sided spectral density in
// angular frequency, Snn(ω) = σn² (paper eq. 8), unit (m/s²)²·s = (m/s²)²/Hz. The
// variance of a filtered noise y = H n is
//     σy² = (1/2π) ∫_{-∞}^{∞} |H(iω)|² Snn dω = σn² · (1/π) ∫_0^∞ |H(iω)|² dω   (eq. 9).
// Conversions:
//   * data-sheet noise density d in µg/√Hz (one-sided, the usual data-sheet figure):
//       G(f) = (d·1e-6·g0)² (m/s²)²/Hz one-sided over f ≥ 0, and ∫_0^∞ G df = 2 ∫_0^∞ Snn df,
//       so σn² = (d·1e-6·g0)² / 2.
//   * per-sample variance σd² of white samples at rate fs (Hz): the sampled noise has a
//     flat two-sided density σd²/fs over |f| < fs/2, so σn² = σd² / fs = σd² · Ts.
#include <stdexcept>
#include <string>

namespace heavekit::units {

inline constexpr double standard_gravity_m_s2 = 9.80665;

inline double sigma2_from_density_ug_per_sqrt_hz(double density_ug_sqrt_hz) {
  if (!(density_ug_sqrt_hz >= 0.0))
    throw std::invalid_argument("noise density must be >= 0 µg/√Hz, got " + std::to_string(density_ug_sqrt_hz));
  const double one_sided_m_s2 = density_ug_sqrt_hz * 1e-6 * standard_gravity_m_s2;
  return one_sided_m_s2 * one_sided_m_s2 / 2.0;
}

inline double sigma2_from_per_sample_variance(double variance_m2_s4, double sample_rate_hz) {
  if (!(variance_m2_s4 >= 0.0))
    throw std::invalid_argument("per-sample variance must be >= 0, got " + std::to_string(variance_m2_s4));
  if (!(sample_rate_hz > 0.0))
    throw std::invalid_argument("sample rate must be > 0 Hz, got " + std::to_string(sample_rate_hz));
  return variance_m2_s4 / sample_rate_hz;
}

}  // namespace heavekit::units
