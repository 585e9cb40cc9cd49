#pragma once
// Whole-record (non-causal) tools for simulated and replayed records.
#include <cstddef>
#include <vector>

#include "limit/wiener.h"

namespace heavekit::sim {

// The offline smoother: the two-sided Wiener estimate of the heave from a whole record,
// designed from the record's own acceleration spectrum and σn² (core/units.h: Snn = σn²):
//   P̂(ω) = −A(ω)/ω² · (1 − σn²/Φ_aa(ω))⁺   for ω ≥ band_low_fraction · ωp, else 0,
// Φ_aa the record's tapered periodogram averaged over ±3 % of ωp. DC and the band below
// are rejected: a bias has no effect. Within edge_periods of either end the estimate has one
// side only (and the ramps that keep the transform from wrapping): valid_begin/valid_end
// bound the interior it is scored on. Its error there is the non-causal limit's
// (limit/wiener.h) had Φ_aa been exact: 1.1-1.3× it on the simulated seas (docs/delayed_heave.md).
struct OfflineSmootherOptions {
  double sigma2 = 1e-4;              // [(m/s²)²·s]
  double band_low_fraction = 0.35;   // of ωp: below, drift and bias walk, not heave
  double smoothing_fraction = 0.03;  // the periodogram's averaging half-width, of ωp
  double noise_margin = 1.0;         // heave only where Φ_aa exceeds this × σn²
  double ramp_periods = 2.0;         // the raised-cosine ramps at the record's ends
  double edge_periods = 8.0;         // the edge zones left out of valid_begin … valid_end
};
struct OfflineSmoother {
  std::vector<double> heave_m;
  double band_low_rad_s = 0.0;
  std::size_t smoothing_bins = 0;
  std::size_t valid_begin = 0, valid_end = 0;  // samples
};
OfflineSmoother offline_smoother(const std::vector<double>& acceleration_m_s2, double sample_rate_hz, double omega_p_rad_s,
                                 const OfflineSmootherOptions& options);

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
