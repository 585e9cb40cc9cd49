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

// The pole-zero local solves alone, from each start (clamped to the bounds); the best wins.
PoleZeroVariables spectral_pole_zero_from(const SpectralSea& sea, const SpectralGrid& grid, const DesignOptions& options,
                                          const std::vector<PoleZeroVariables>& starts, SolveReport& report);

// The JONSWAP sea a table point stands for: peak ωp, Hs = 2√2 Ap (so that Ap = √(2 m0)),
// band 0.35–4.8 ωp as the simulator synthesizes it, no vessel; σn² and q from the point.
SpectralSea table_point_sea(const SeaState& point, double gamma);

// The "spectral" variants: each family re-optimized for E under the (31) design's bounds.
// Standard, lead-lag and zero displacement keep their phase laws ((19), (20) and (25) at
// ωp) and get the cutoff minimizing E (deterministic 1-D searches); pole-zero gets all four
// parameters, solved by spectral_pole_zero_from on variant_grid(sea) and given here as `u`.
// Their J is still (31), for comparison; spectral_rms_m is √E.
struct SpectralDesigns {
  Design standard, lead_lag, zero_displacement, pole_zero;
};
SpectralGrid variant_grid(const SpectralSea& sea);
SpectralDesigns spectral_designs_from(const SpectralSea& sea, const SeaState& point, const DesignOptions& options,
                                      const PoleZeroVariables& u);

}  // namespace heavekit::design
