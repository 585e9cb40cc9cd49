#pragma once
// The true mean-square error of a heave filter on a stationary sea, not the three-point
// sample of (31):
//   E = ∫_0^∞ |1 − (iω)² H(iω)|² S(ω) dω  +  σn² (1/2π)∫|H|² dω  +  q (1/2π)∫|H/s|² dω,
// S the one-sided heave spectrum [m²·s/rad] (∫ S dω = m0), the noise and drift terms as in
// cost.h. The wave term is a quadrature over the spectrum's band on a fixed composite
// Gauss-Legendre grid, so it is smooth in the filter's parameters and can be differentiated
// exactly (AutoDiff) by the optimizer; the check against adaptive Gauss-Kronrod is in the tests.
#include <functional>
#include <vector>

#include "design/point_design.h"

namespace heavekit::design {

struct SpectralSea {
  std::function<double(double)> heave_density;  // one-sided S(ω) [m²·s/rad]
  double band_low_rad_s = 0.0, band_high_rad_s = 0.0;
  double omega_p_rad_s = 0.0;  // the spectrum's peak: the scale of the optimizer's variables
  double sigma2 = 1e-6;        // σn² [(m/s²)²·s]
  double drift_m2_s5 = 0.0;    // q [(m/s²)²/s]
  std::string validate() const;
};

struct SpectralError {
  double wave_m2 = 0.0, noise_m2 = 0.0, drift_m2 = 0.0;
  double total_m2() const { return wave_m2 + noise_m2 + drift_m2; }
  bool ok = false;  // false: H unstable, or a variance not finite
};

// Adaptive Gauss-Kronrod on the band for the wave term: the reference path.
SpectralError spectral_error(const TransferFunction& h, const SpectralSea& sea);

// The fixed quadrature grid the optimizer uses (nodes ω_i, weights w_i S(ω_i)).
struct SpectralGrid {
  std::vector<double> omega, weight;
};
SpectralGrid spectral_grid(const SpectralSea& sea, int panels = 96);

// The pole-zero filter minimizing E under the same constraints as the (31) design, by
// multi-start SLSQP with exact gradients, started from the (31) optimum at the spectrum's
// peak and the standard filter. Returns the design, its variables in `report`.
Design spectral_pole_zero_design(const SpectralSea& sea, const DesignOptions& options, SolveReport& report);

}  // namespace heavekit::design
