#pragma once
// A rational shaping filter for a sea spectrum, so that the spectrum-weighted error of a
// heave filter is a Phillips integral (exact, and differentiable like the noise term):
//     p = F(s) w,  w unit white ((1/2π)∫ convention):  Φp(ω) = π S(|ω|) ≈ |F(iω)|²,
//     F(s) = K s³ (s² + 2ζz ωz s + ωz²) / Π_{k=1..4} (s² + 2 ζk ωk s + ωk²)
//     (|F|² ∝ ω⁶ below the peak, ω⁻⁶ above),
//     E_wave = (1/2π) ∫ |1 − s²H|² |F|² dω = Phillips integral of (D − s²N)·N_F over D·D_F.
// The fit minimizes a χ²-like spectral error over the band, (|F|² − Φp)²/Φp, so that the
// flanks count and not only the peak, by NLopt (BOBYQA in log parameters), started from
// four resonators around the peak.
#include <vector>

#include "core/transfer_function.h"
#include "design/spectral_cost.h"

namespace heavekit::design {

struct ShapingFilter {
  TransferFunction F;
  double m0_fit = 0.0, m0_true = 0.0;   // ∫_0^∞ of |F|²/π and of S over the band
  double hs_rel_error = 0.0;            // 4√m0 of the fit against the spectrum's, relative
  double spectrum_rel_rms_error = 0.0;  // √(∫(|F|² − Φp)² / ∫Φp²) over the band
};

ShapingFilter fit_shaping_filter(const SpectralSea& sea);

// E_wave of filter h on the fitted sea: the exact Phillips integral; +inf if not finite.
double shaped_wave_error(const TransferFunction& h, const ShapingFilter& shaping);

}  // namespace heavekit::design
