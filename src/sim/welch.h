#pragma once
// Welch's averaged periodogram of a record: Hann segments of a power-of-two length at 50 %
// overlap, each segment's mean removed first (so a bias or a slow drift does not leak).
//
// The density is two-sided in angular frequency, in the README's convention: white noise of
// per-sample variance σd² at fs gives σn² = σd²/fs at every bin, and a one-sided density in
// rad/s (∫_0^∞ S dω = variance) is 2·density/(2π) (1× at DC and Nyquist).
#include <vector>

namespace heavekit::sim {

struct WelchSpectrum {
  std::vector<double> omega_rad_s, density;  // bins 0 … segment/2
  int segments = 0;
  // Equivalent degrees of freedom of each bin's average (Hann at 50 %: Welch 1967).
  double degrees_of_freedom() const;
  double one_sided_rad_s(std::size_t bin) const;  // m²·s/rad for a heave record
};

// segment: a power of two ≤ the record's length.
WelchSpectrum welch(const std::vector<double>& x, double sample_rate_hz, std::size_t segment);

}  // namespace heavekit::sim
