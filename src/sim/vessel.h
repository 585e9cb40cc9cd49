#pragma once
// Vessel heave response to wave elevation: a second-order RAO
//     R(iω) = ωn² / (ωn² − ω² + 2iζωnω),   ωn = 2π / natural_period_s,
// unit gain for long waves, a resonance near the natural period and a 1/ω² roll-off
// above it: the high-frequency content a real hull filters out. `none` passes the wave
// elevation through unchanged (heave = wave).
#include <cmath>
#include <complex>

namespace heavekit::sim {

struct VesselResponse {
  bool enabled = false;
  double natural_period_s = 8.0;
  double damping_ratio = 0.4;

  std::complex<double> at(double omega) const {
    if (!enabled) return 1.0;
    const double wn = 2.0 * M_PI / natural_period_s;
    return wn * wn / std::complex<double>(wn * wn - omega * omega, 2.0 * damping_ratio * wn * omega);
  }
};

}  // namespace heavekit::sim
