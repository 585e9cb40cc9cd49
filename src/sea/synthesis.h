#pragma once
// Irregular-sea time series from a wave spectrum: a sum of components with random phases
// and frequencies drawn at random inside equal bins (so the record does not repeat), with
// heave, velocity and acceleration evaluated analytically (no numeric differentiation).
#include <complex>
#include <cstdint>
#include <functional>
#include <vector>

namespace heavekit::sea {

struct SeaRecord {
  double sample_rate_hz = 0.0;
  std::vector<double> heave_m, velocity_m_s, acceleration_m_s2;
};

struct WaveComponent {
  double amplitude_m = 0.0, omega_rad_s = 0.0, phase_rad = 0.0;
};

// Components of the one-sided spectrum S(ω) [m²·s/rad] over [omega_lo, omega_hi], each
// passed through `response` (a complex gain, e.g. a vessel RAO; none: unit gain).
std::vector<WaveComponent> draw_components(const std::function<double(double)>& spectrum, double omega_lo,
                                           double omega_hi, int count, std::uint64_t seed,
                                           const std::function<std::complex<double>(double)>& response = {});

// x(t) = Σ a sin(ωt + φ) at t = k / rate, k < n, with its exact first two derivatives.
SeaRecord evaluate(const std::vector<WaveComponent>& components, std::size_t samples, double sample_rate_hz);

SeaRecord synthesize(const std::function<double(double)>& spectrum, double omega_lo, double omega_hi,
                     double duration_s, double sample_rate_hz, std::uint64_t seed, int components = 300);

}  // namespace heavekit::sea
