#pragma once
// A non-causal yardstick for replayed records: the heave a zero-phase double integration
// of the whole record gives, X(ω) = −A(ω)/ω² inside [lo, hi] and 0 outside (FFT of the
// whole record). It has no phase error and unit gain in the band, so its error against a
// recorded reference measures how far sensor and reference disagree. Not a lower bound:
// a filter whose gain happens to offset a sensor's scale error can come below it.
#include <vector>

namespace heavekit::sim {

std::vector<double> zero_phase_heave(const std::vector<double>& acceleration_m_s2, double sample_rate_hz, double omega_lo_rad_s,
                                     double omega_hi_rad_s);

// The peak of the heave spectrum |A(ω)|²/ω⁴ of a whole record above omega_min_rad_s.
double dominant_frequency(const std::vector<double>& acceleration_m_s2, double sample_rate_hz, double omega_min_rad_s);

// RMS of estimate − (reference − its mean) over [begin, end).
double rms_difference(const std::vector<double>& estimate, const std::vector<double>& reference, std::size_t begin,
                      std::size_t end);

}  // namespace heavekit::sim
