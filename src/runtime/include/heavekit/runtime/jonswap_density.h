#pragma once
// The JONSWAP heave spectrum's shape at ωp = 1 rad/s (DNV-RP-C205 3.5.5, unnormalized), for
// the runtime's own models of a sea: the observer's cold-start fit (spectrum_nodes.h) and a
// re-design's state map (retune_map.h). The design side has its own, normalized, in sea/spectra.h.
#include <cmath>

namespace heavekit::runtime {

// scale · r⁻⁵ · exp(−1.25 / r⁴) · γ^exp(−(r − 1)² / (2σ²)), σ 0.07 below the peak, 0.09 above;
// r = ω/ωp. The factors are multiplied in that order (the observer's compiled-in default shape
// is its fit to this, to the bit).
template <class T>
T jonswap_density(T r, T gamma, T scale = T(1)) noexcept {
  const T sigma = r <= T(1) ? T(0.07) : T(0.09), peak = std::exp(-(r - T(1)) * (r - T(1)) / (T(2) * sigma * sigma));
  return scale * std::pow(r, T(-5)) * std::exp(T(-1.25) / (r * r * r * r)) * std::pow(gamma, peak);
}

}  // namespace heavekit::runtime
