#pragma once
// Irregular-sea time series from a wave spectrum: a sum of components with random phases
// and frequencies drawn at random inside equal bins (so the record does not repeat), with
// heave, velocity and acceleration evaluated analytically (no numeric differentiation).
#include <cstdint>
#include <functional>
#include <vector>

namespace heavekit::sea {

struct SeaRecord {
  double sample_rate_hz = 0.0;
  std::vector<double> heave_m, velocity_m_s, acceleration_m_s2;
};

// spectrum: one-sided S(ω) [m²·s/rad]; components over [omega_lo, omega_hi].
SeaRecord synthesize(const std::function<double(double)>& spectrum, double omega_lo, double omega_hi,
                     double duration_s, double sample_rate_hz, std::uint64_t seed, int components = 300);

}  // namespace heavekit::sea
