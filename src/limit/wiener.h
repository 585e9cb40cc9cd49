#pragma once
// The best any linear heave estimator can do, given the sea's spectrum and the sensor.
//
// Observation a(t) = p̈(t) + b + n(t): heave p with one-sided spectrum S(ω) (∫_0^∞ S dω =
// m0), white noise of density σn² (core/units.h), and an unknown bias b (constant, or a
// ramp) that the estimator must reject: zero gain at ω = 0 (and zero slope for a ramp).
// In the two-sided (1/2π)∫ convention Φp = π S(|ω|), Φaa = ω⁴ Φp + σn², Φpa = −ω² Φp.
//
//   non-causal (Wiener):      E = (1/2π) ∫ Φp σn² / Φaa dω
//   causal (Wiener-Kolmogorov): Φaa = Ψ Ψ*, Ψ minimum phase; G = Φpa / Ψ*, g(t) its inverse
//                             transform; E = (1/2π)∫Φp dω − ∫_0^∞ |g|² dt
//   delayed by D:             E = (1/2π)∫Φp dω − ∫_{−D}^∞ |g|² dt
// Ψ is computed by the cepstrum: log Ψ = FFT(fold · IFFT(½ log Φaa)), on a symmetric grid of
// N points over |ω| ≤ Ω. The bias constraint costs nothing in this limit: a zero at ω = 0 of
// vanishing width removes b at vanishing cost (the price is a settling time that grows without
// bound); the finite FIR check below shows the price at a finite length.
//
// The check: the causal FIR Wiener filter of `fir_taps` taps at `fir_rate_hz`, solved from the
// same correlations (Levinson), with the bias constraints as Lagrange conditions Σh = 0
// (and Σ k h_k = 0 for a ramp). It converges to the causal limit from above as taps grow.
#include <functional>
#include <string>

namespace heavekit::limit {

enum class Bias { none, constant, ramp };
const char* to_string(Bias b);
Bias bias_from_string(const std::string& name);  // throws std::invalid_argument

struct LimitOptions {
  std::function<double(double)> heave_density;  // one-sided S(ω) [m²·s/rad]
  double band_low_rad_s = 0.2, band_high_rad_s = 3.0;  // S is taken as 0 outside
  double sigma2 = 1e-6;        // σn² [(m/s²)²·s]
  Bias bias = Bias::constant;
  double delay_s = 0.0;        // for the delayed estimate
  int log2_points = 21;        // N = 2^log2_points
  double omega_max_rad_s = 16.0 * 3.14159265358979323846;  // Ω; grid time step π/Ω = 1/16 s
  bool fir_check = true;
  double fir_rate_hz = 8.0;    // must divide 16 Ω/π... : Ω/π an integer multiple of it
  int fir_taps = 4000;
  std::string validate() const;  // empty when valid, else names the field and value
};

struct LimitResult {
  double signal_rms_m = 0.0;     // √m0 over the band
  double causal_rms_m = 0.0;     // Wiener-Kolmogorov, by spectral factorization
  double delayed_rms_m = 0.0;    // the same, estimating p(t − D)
  double noncausal_rms_m = 0.0;  // Wiener smoother, infinite delay
  double parseval_rel_error = 0.0;  // ∫|g|²dt against (1/2π)∫|G|²dω: the grid's accuracy
  bool fir_checked = false;
  double fir_rms_m = 0.0;          // the FIR check, bias constraints included
  double fir_unconstrained_rms_m = 0.0;
  double fir_rel_diff = 0.0;       // (fir − causal)/causal
};

LimitResult causal_limit(const LimitOptions& options);

}  // namespace heavekit::limit
