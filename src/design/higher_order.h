#pragma once
// A higher-order heave filter (issue 10):
//     H(s) = K s² Π_{j=1..m−2} (s² + c_j s + d_j) / Π_{k=1..m} (s² + 2ζ_k ω_k s + ω_k²),   order n = 2m,
// a double zero at the origin (a constant bias and a ramp vanish), K/s² at high frequency.
// Every iterate is stable and bounded by construction: each pole pair has real part
// −σ_k ≤ −σ_min (no pole slower than the bound) and damping ≥ ζ_min, through
//     σ_k = σ_min + exp(x),  ν_k = σ_k · √(1/ζ_min² − 1) · logistic(y),  ω_k = √(σ_k² + ν_k²);
// and robust by a cap on the error gain (below).
// Its parameters minimize the spectrum-weighted error E (spectral_cost.h), started from the
// spectral pole-zero optimum embedded exactly (its real pole doubled into a pair and
// cancelled, spare pairs cancelled by zero pairs), so it can only improve on it; a warm
// start (a neighbour's optimum in a table) competes with that start.
#include <vector>

#include "design/spectral_cost.h"

namespace heavekit::design {

struct HigherOrderOptions {
  int order = 8;               // 6, 8 or 10
  double slowest_pole_rad_s = 0.0;  // σ_min; 0: the pole-zero constraints' (pole_ratio_min · its ωc)
  double damping_min = 0.1;    // ζ_min of every pole pair
  int max_evaluations = 20000;  // per BOBYQA round
  int rounds = 3;               // BOBYQA restarts (its trust region shrinks for good)
  int panels = 96;              // of the wave term's quadrature grid (spectral_grid)
  // Robustness: the error gain |1 − (iω)² H(iω)| (heave error per metre of heave at ω) is
  // held to this over 0.02–50 ωp, or to the pole-zero start's own peak if that is higher.
  // Unbounded, the optimum puts resonances where the design spectrum has no energy (gain
  // 3.3 at 0.4 ωp, measured), and a second wave system there is amplified (docs/limit.md).
  double error_gain_max = 2.5;
  std::string validate() const;
};

// The filter's physical parameters, pole pairs sorted by ω_k (a canonical order, so that
// neighbouring table points interpolate pair by pair).
struct HigherOrderFilter {
  double gain = 1.0;                                 // K
  std::vector<double> pole_omega_rad_s, pole_zeta;   // m pairs
  std::vector<double> zero_c_rad_s, zero_d_rad2_s2;  // m − 2 pairs
  int order() const { return 2 * static_cast<int>(pole_omega_rad_s.size()); }
  TransferFunction transfer_function() const;
  // The same filter for a sea λ times faster: ω_k, c_j scale by λ, d_j by λ², K stays
  // (E/Hs² depends on the sea only through σn²/(Ap² ωp³) and q/(Ap² ωp⁵): docs/limit.md).
  HigherOrderFilter scaled(double lambda) const;
};

struct HigherOrderDesign {
  HigherOrderFilter filter;
  TransferFunction h;
  double spectral_rms_m = 0.0;          // √E
  double start_rms_m = 0.0;             // √E of the embedded pole-zero start
  double pole_zero_omega_c_rad_s = 0.0;  // that start's cutoff (the runtime's settling scale)
  double slowest_pole_rad_s = 0.0, smallest_damping = 0.0;
  double peak_error_gain = 0.0, error_gain_cap = 0.0;  // max over 0.02–50 ωp, and the cap applied
  int evaluations = 0;
  bool warm_start_used = false;  // the warm start beat the pole-zero embedding as a start
};

HigherOrderDesign higher_order_design(const SpectralSea& sea, const DesignOptions& options, const HigherOrderOptions& ho,
                                      const HigherOrderFilter* warm_start = nullptr);

}  // namespace heavekit::design
