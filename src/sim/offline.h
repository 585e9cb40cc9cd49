#pragma once
// A non-causal yardstick for replayed records: the heave a zero-phase double integration
// of the whole record gives, X(ω) = −A(ω)/ω² inside [lo, hi] and 0 outside (FFT of the
// whole record). It has no phase error and unit gain in the band, so its error against a
// recorded reference measures how far sensor and reference disagree. Not a lower bound:
// a filter whose gain happens to offset a sensor's scale error can come below it.
#include <vector>

#include "limit/wiener.h"

namespace heavekit::sim {

std::vector<double> zero_phase_heave(const std::vector<double>& acceleration_m_s2, double sample_rate_hz, double omega_lo_rad_s,
                                     double omega_hi_rad_s);

// The peak of the heave spectrum |A(ω)|²/ω⁴ of a record above omega_min_rad_s (its whole
// periodogram up to 2^20 samples, averaged Hann segments of that length beyond).
double dominant_frequency(const std::vector<double>& acceleration_m_s2, double sample_rate_hz, double omega_min_rad_s);

// The one-sided heave spectrum of a record [m²·s/rad] by Welch's method (Hann windows of
// the largest power of two that fits eight times, 50 % overlap), as a piecewise-linear
// function of ω, and the band holding all but 1e-4 of its variance at each end, above 0.2 × its peak
// frequency and below 8 × it (what lies outside is the reference's own drift and noise).
struct RecordSpectrum {
  std::vector<double> omega_rad_s, density_m2_s;
  double band_low_rad_s = 0.0, band_high_rad_s = 0.0, peak_rad_s = 0.0;
};
RecordSpectrum welch_heave_spectrum(const std::vector<double>& heave_m, double sample_rate_hz);

// The causal limit's inputs for a record: its reference's Welch spectrum over that band,
// the σn² the designs assume, an unknown constant bias.
limit::LimitOptions limit_options_from_reference(const RecordSpectrum& spectrum, double sigma2);

// RMS of estimate − (reference − its mean) over [begin, end).
double rms_difference(const std::vector<double>& estimate, const std::vector<double>& reference, std::size_t begin,
                      std::size_t end);

}  // namespace heavekit::sim
