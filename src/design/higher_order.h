#pragma once
// A higher-order heave filter (issue 10; design side only, not yet in the tables or the runtime):
//     H(s) = K s² Π_{j=1..m−2} (s² + c_j s + d_j) / Π_{k=1..m} (s² + 2σ_k s + σ_k² + ν_k²),   order n = 2m,
// a double zero at the origin (a constant bias and a ramp vanish), K/s² at high frequency.
// Every iterate is stable and bounded by construction: each pole pair has real part
// −σ_k ≤ −σ_min (no pole slower than the bound) and damping ≥ ζ_min, through
//     σ_k = σ_min + exp(x),  ν_k = σ_k · √(1/ζ_min² − 1) · logistic(y).
// Its parameters minimize the spectrum-weighted error E (spectral_cost.h), started from the
// spectral pole-zero optimum embedded exactly (its real pole doubled into a pair and
// cancelled, spare pairs cancelled by zero pairs), so it can only improve on it.
#include <vector>

#include "design/spectral_cost.h"

namespace heavekit::design {

struct HigherOrderOptions {
  int order = 8;               // 6, 8 or 10
  double slowest_pole_rad_s = 0.0;  // σ_min; 0: the pole-zero constraints' (pole_ratio_min · its ωc)
  double damping_min = 0.1;    // ζ_min of every pole pair
  int max_evaluations = 20000;  // per BOBYQA round (three rounds)
  std::string validate() const;
};

struct HigherOrderDesign {
  TransferFunction h;
  double spectral_rms_m = 0.0;          // √E
  double start_rms_m = 0.0;             // √E of the embedded pole-zero start
  double slowest_pole_rad_s = 0.0, smallest_damping = 0.0;
  int evaluations = 0;
  std::vector<double> variables;
};

HigherOrderDesign higher_order_design(const SpectralSea& sea, const DesignOptions& options, const HigherOrderOptions& ho);

}  // namespace heavekit::design
