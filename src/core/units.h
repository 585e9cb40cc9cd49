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
//   * an Allan-deviation white-noise coefficient N (velocity random walk, read at τ = 1 s):
//       the Allan variance of white noise is σn²/τ, so σn² = N² with N in m/s/√s
//       (N in m/s/√h is 60 times that). Data sheets that equate N with the one-sided density d
//       overstate σn² by 2 against d²/2; the Allan figure is the measured one.
//
// THE DRIFT CONVENTION (laws/drift.h). The bias b(t) = Δb (turn-on, a step) + a random walk
// b' = w, w white with density qb, unit (m/s²)²/s: after t seconds the walk's variance is qb·t.
// Conversions:
//   * acceleration (rate) random walk K, the Allan +½ slope, σ_A(τ) = K √(τ/3): qb = K².
//   * bias instability B read at its averaging time τ_B (the Allan minimum): the random walk
//       that reaches σ_A = B at τ_B has qb = 3 B²/τ_B. A flicker floor is flatter than a walk,
//       so this overstates the wander beyond τ_B: conservative for design.
//   * in-run bias stability s (1σ) over an interval τ: qb = s²/τ.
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

inline double sigma2_from_allan_white_noise(double n_m_s_per_sqrt_s) {
  if (!(n_m_s_per_sqrt_s >= 0.0))
    throw std::invalid_argument("velocity random walk must be >= 0 m/s/√s, got " + std::to_string(n_m_s_per_sqrt_s));
  return n_m_s_per_sqrt_s * n_m_s_per_sqrt_s;
}

inline double bias_random_walk_from_instability(double instability_m_s2, double averaging_time_s) {
  if (!(instability_m_s2 >= 0.0))
    throw std::invalid_argument("bias instability must be >= 0 m/s², got " + std::to_string(instability_m_s2));
  if (!(averaging_time_s > 0.0))
    throw std::invalid_argument("bias instability averaging time must be > 0 s, got " + std::to_string(averaging_time_s));
  return 3.0 * instability_m_s2 * instability_m_s2 / averaging_time_s;
}

inline double bias_random_walk_from_stability(double stability_m_s2, double interval_s) {
  if (!(stability_m_s2 >= 0.0))
    throw std::invalid_argument("in-run bias stability must be >= 0 m/s², got " + std::to_string(stability_m_s2));
  if (!(interval_s > 0.0)) throw std::invalid_argument("in-run bias stability interval must be > 0 s, got " + std::to_string(interval_s));
  return stability_m_s2 * stability_m_s2 / interval_s;
}

}  // namespace heavekit::units
