#pragma once
// σn² from a record of vertical acceleration alone, unbiased by the waves.
//
// The white noise is the flat floor of the acceleration spectrum (σn² = its two-sided density in
// the README's convention). Above the sea's band the spectrum is that floor plus what is left of
// the wave: nothing in a vessel's heave or a cut synthetic sea, a tail ~ω^-1 for an open-sea
// ω^-5 elevation spectrum. So the Welch spectrum (Hann, 50 % overlap, 31 segments or more; at least 15 of 256 samples) is
// reduced to log-spaced bands from 6 ωp (the record's heave peak) to 0.9 of Nyquist, each
// band's median taken (robust to structural vibration lines; bands more than a quarter lines are
// dropped) and corrected for the median's bias; top bands below a fifth of the bands'
// median are a sensor's anti-alias roll-off and are dropped; and the bands are fitted by
//     B(ω) = σn² + A ω^-m,   m ∈ {1, 2, 4, 8}, or A = 0,
// weighted least squares, the model chosen by Akaike's criterion. The uncertainty is the fit's
// standard error (scaled by its residual) combined with the spread over the plausible models.
//
// When it cannot work, it says so (`resolved` false) and gives an upper bound instead:
// - the wave tail lies above the noise up to Nyquist (a slowly sampled record, or an open-sea
//   tail over a quiet sensor): the floor does not show, and no estimator from the acceleration
//   alone can separate a flat noise from a tail it cannot see the end of;
// - the record is too short for 15 segments of 256 samples (2048 samples);
// - quantization dominates the floor (its step q gives q²/(12 fs)): the floor is then the
//   quantization's, which the designs should see, and the estimate says so (`quantization_m_s2`).
// A bias, its random walk (qb/ω², far below the band) and the turn-on offset do not reach it.
#include <string>
#include <vector>

namespace heavekit::sim {

struct NoiseEstimate {
  double sigma2_m2_s3 = 0.0;       // the estimate (or, when not resolved, the upper bound)
  double std_error_m2_s3 = 0.0;    // 1σ
  bool resolved = false;
  std::string method;              // how it was found, for the report
  std::string warning;             // empty, or why the figure is only a bound / what dominates
  double band_low_rad_s = 0.0, band_high_rad_s = 0.0;  // the bands fitted
  int bands = 0, line_bins = 0;    // bands used; bins rejected as vibration lines
  double tail_exponent = 0.0;      // m of the chosen model (0: a flat floor)
  double tail_share_at_top = 0.0;  // A ω^-m / B at the top band: how much the wave still shows there
  double heave_peak_rad_s = 0.0;   // the record's heave spectrum peak
  double roll_off_rad_s = 0.0;     // the lowest band dropped as a low-pass filter's roll-off (0: none)
  double quantization_m_s2 = 0.0;  // the step when the record is quantized, else 0
};

// acceleration_m_s2: the vertical acceleration (gravity in or out; its mean is removed).
NoiseEstimate estimate_noise(const std::vector<double>& acceleration_m_s2, double sample_rate_hz);

}  // namespace heavekit::sim
