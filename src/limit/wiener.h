#pragma once
// The best any linear heave estimator can do, given the sea's spectrum and the sensor.
//
// Observation a(t) = p̈(t) + b + w(t) + n(t): heave p with one-sided spectrum S(ω) (∫_0^∞ S dω =
// m0), white noise of density σn² (core/units.h), an unknown bias b (constant, or a ramp)
// that the estimator must reject: zero gain at ω = 0 (and zero slope for a ramp), and a bias
// random walk w of intensity qb (E[(w(t) − w(0))²] = qb·t). In the two-sided (1/2π)∫
// convention Φp = π S(|ω|), Φaa = ω⁴ Φp + qb/ω² + σn², Φpa = −ω² Φp. The walk's 1/ω² is taken
// as the Gauss–Markov qb/(ω² + ε²), ε = walk_corner × the band's low edge: a walk with a
// correlation time 1/ε, long against the heave band (ε = 5e-4 rad/s, 2000 s, for a 0.2 rad/s
// edge). Hs 4 m, Tp 10 s, 60 µg/√Hz, qb 6.5e-10: 11.03, 11.25, 11.31, 11.33 mm at ε × 16, 4, 1,
// 1/4: within 0.2 % of the walk's own, from below (docs/limit.md). A scale error s
// (a ← (1 + s)·a, s unknown) is a floor no linear estimator passes: s·p, so s²·m0 is added to
// each bound's mean square (the FIR check is of the factorization, without it).
//
//   non-causal (Wiener):      E = (1/2π) ∫ Φp Φnn / Φaa dω,   Φnn = qb/(ω² + ε²) + σn²
//   causal (Wiener-Kolmogorov): Φaa = Ψ Ψ*, Ψ minimum phase; G = Φpa / Ψ*, g(t) its inverse
//                             transform; E = (1/2π)∫Φp dω − ∫_0^∞ |g|² dt
//   delayed by D:             E = (1/2π)∫Φp dω − ∫_{−D}^∞ |g|² dt
// Ψ is computed by the cepstrum: log Ψ = FFT(fold · IFFT(½ log Φaa)), on a symmetric grid of
// N points over |ω| ≤ Ω. The grid is periodic in ω, so this is the limit of the problem sampled
// at Ω/π Hz (16 Hz by default): optimistic against the continuous one by O(π/Ω), at most 0.8 %
// on the checked grid (docs/limit.md). The bias constraint costs nothing in this limit: a zero
// at ω = 0 of vanishing width removes b at vanishing cost (the price is a settling time that
// grows without bound); the finite FIR check below shows the price at a finite length.
//
// Band edges: a sharp cut in S makes log Φaa jump, its cepstrum and g(t) decay only as 1/t,
// and the grid cannot resolve them (a cut at 0.8 ωp put the limit 10 % above a causal FIR).
// So S is rolled off outside the band by a raised cosine over `edge_taper` of each edge
// frequency.
//
// The check: causal FIR Wiener filters at the grid's rate, solved from the same correlations
// (Levinson), with the bias constraints as Lagrange conditions Σh = 0 (and Σ k h_k = 0 for a
// ramp): one for p(t) and, with a delay, one of lag D for p(t − D). They solve the same sampled
// problem with fewer degrees of freedom, so they cannot beat the limits: one more than 0.5 %
// below proves a limit wrong. One more than 5 % above is too short to say, and is lengthened
// (doubled, up to fir_taps_max plus the lag).
#include <functional>
#include <string>
#include <vector>

namespace heavekit::limit {

enum class Bias { none, constant, ramp };
const char* to_string(Bias b);
Bias bias_from_string(const std::string& name);  // throws std::invalid_argument

// The band a sea's spectrum is taken over when none is given: the paper's wave band
// 0.2–3 rad/s, widened to the simulator's 0.35–4.8 ωp where that reaches further, so that
// neither edge cuts near the peak (JONSWAP at 0.35 ωp is below 1e-30 of its peak).
struct Band {
  double low_rad_s = 0.0, high_rad_s = 0.0;
};
Band default_band(double omega_p_rad_s);

// The grid's Ω for a band: 16π rad/s (a 16 Hz grid), or the next multiple of it that holds
// twice the tapered band's top.
double grid_omega_max(double band_high_rad_s, double edge_taper);

struct LimitOptions {
  std::function<double(double)> heave_density;  // one-sided S(ω) [m²·s/rad]
  double band_low_rad_s = 0.2, band_high_rad_s = 3.0;  // S is taken as 0 outside (past the taper)
  double edge_taper = 0.01;    // roll-off outside each edge, as a fraction of its frequency
  double sigma2 = 1e-6;        // σn² [(m/s²)²·s] (quantization q at fs adds q²/(12 fs))
  Bias bias = Bias::constant;
  double bias_random_walk_m2_s5 = 0.0;  // qb [(m/s²)²/s]
  double walk_corner = 0.0025;          // ε / band_low_rad_s (see above)
  double scale_error = 0.0;             // s, the accelerometer's scale-factor error (1e-3: 0.1 %)
  double delay_s = 0.0;        // for the delayed estimate
  int log2_points = 21;        // N = 2^log2_points
  double omega_max_rad_s = 16.0 * 3.14159265358979323846;  // Ω; grid time step π/Ω = 1/16 s
  bool fir_check = true;
  bool keep_fir_taps = false;  // the causal FIR's taps in LimitResult::fir.h (sim/realized_limit.h runs them)
  // > 0: LimitResult::correlations holds this many lags of the sampled problem at fir_rate_hz
  // (limit/from_start.h solves the estimator from power-on with them), FIR check or not.
  std::size_t correlation_lags = 0;
  double fir_rate_hz = 16.0;   // Ω/π an integer multiple of it; at Ω/π both solve one problem
  int fir_taps = 8000;         // the causal check's first length (500 s)
  int fir_taps_max = 32000;    // lengthened up to this (plus the lag for the delayed check)
  std::string validate() const;  // empty when valid, else names the field and value
};

// The limit's self-check: passed, failed (a limit is wrong), or skipped (not run, or a
// FIR at its longest still too far above to say).
enum class CheckStatus { passed, failed, skipped };
const char* to_string(CheckStatus s);

struct FirCheck {
  bool checked = false;
  int taps = 0;
  double rms_m = 0.0, unconstrained_rms_m = 0.0;
  double rel_diff = 0.0;  // (fir − limit)/limit
  // With LimitOptions::keep_fir_taps: p̂(t) = Σ_k h_k a(t − kT), T = 1/fir_rate_hz, the
  // constrained taps (Σ h_k = 0: a constant bias passes nowhere).
  std::vector<double> h;
};

// The sampled problem's correlations at rate_hz, m = 0 … lags − 1: R_aa(mT) with the noise
// (σn²·fs at m = 0) and the walk, R_pa(mT) = E[p(t) a(t − mT)], and R_p(0).
struct SampledCorrelations {
  double rate_hz = 0.0;
  std::vector<double> aa, pa;
  double p0 = 0.0;
};

struct LimitResult {
  double signal_rms_m = 0.0;     // √m0 over the band
  double causal_rms_m = 0.0;     // Wiener-Kolmogorov, by spectral factorization
  double delayed_rms_m = 0.0;    // the same, estimating p(t − D)
  double noncausal_rms_m = 0.0;  // Wiener smoother, infinite delay
  double scale_floor_rms_m = 0.0;  // s·√m0, inside the three above
  double parseval_rel_error = 0.0;  // ∫|g|²dt against (1/2π)∫|G|²dω: the grid's accuracy
  FirCheck fir;                  // the causal FIR, bias constraints included
  FirCheck delayed_fir;          // lag D, when delay_s > 0
  SampledCorrelations correlations;  // with LimitOptions::correlation_lags
  CheckStatus check = CheckStatus::skipped;
  std::string check_reason;
};

LimitResult causal_limit(const LimitOptions& options);

// The least log2_points ≥ at_least whose grid holds `lags` samples at fir_rate_hz within half
// its time span (what causal_limit asks of a FIR or of correlation_lags), at most 24.
int log2_points_for_lags(const LimitOptions& options, std::size_t lags, int at_least);

}  // namespace heavekit::limit
