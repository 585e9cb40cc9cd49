#pragma once
// Transient correction for every family: what a power-on or a bias step leaves in the
// output, fitted and folded back into the filter's state.
//
// The filter is linear. From zero state at power-on it misses the wave's past; after a
// bias step it integrates an input it should not have. Either error is the filter's own
// response to an input at the event, and that input is known in form: the bias is a step;
// a past input leaves the state Σ_k A^k B m_k, m_k the k-th integral of the past's
// acceleration at the event (heave rate, heave, the heave's integral, ...), which is the
// response to Σ_k m_k δ^(k). The terms fall as (ωc/ωp)^k: four cover it. So the corrector
// runs four copies of the filter, with the same coefficients and retunes, on
//     φ₀: a unit step (a bias),                       θ₀ in m/s²
//     φ₁: a box of area 1 over τ (≈ δ: heave rate),   θ₁ in m/s
//     φ₂: boxes +1, −1 over τ, /τ  (≈ δ': heave),     θ₂ in m
//     φ₃: boxes +1, −2, +1, /τ²    (≈ δ'': ∫ heave),  θ₃ in m·s
// and fits the raw output as  y_raw(t) = y_wave(t) + Σ θ_k φ_k(t)  by ridge least squares
// over the growing window since the event, with a prior on θ (zero at power-on; the
// detector's estimate after a bias step). The wave is the fit's interference, and over a
// short window a polynomial-like basis would eat it (a highpass with a phase lead). It has
// no content far below ωp, where the filter's slow modes live: so both sides are first
// passed through the same 6th-order Butterworth low-pass at lowpass_fraction · ωp (a
// prewhitening; linear and identical on both sides, so the equation still holds exactly)
// and the wave left after it is weighted as white noise over its correlation time. Each new θ̂ is folded into the filter at once, state by state
// (superposition holds exactly, retunes included): the filter then runs as if its input
// had had θ̂₀ subtracted since the event and it had seen the missing past. After the
// episode (episode_time_constants slowest time constants) the basis has decayed and is
// dropped; θ̂₀ joins the input's bias correction.
//
// The normal equations are accumulated and solved in double at regression_rate_hz (4×4,
// a few hundred operations per update: software double on a single-precision FPU, ~10
// updates a second). Allocation-free, noexcept; 4 extra filter steps per sample while an
// episode runs.
#include <cmath>
#include <cstddef>

#include "heavekit/runtime/discrete_filter.h"
#include "heavekit/runtime/retune_map.h"
#include "heavekit/runtime/small_matrix.h"

namespace heavekit::runtime {

inline constexpr int transient_basis_size = 4;

template <class T>
struct TransientOptions {
  bool enabled = true;
  T bias_prior_m_s2 = T(0.05);        // 1σ of the unknown turn-on bias
  T power_on_prior_amplitudes = T(3); // 1σ of the heave at power-on, in the sea's default amplitudes
  T regression_rate_hz = T(10);
  T correlation_periods = T(2);       // the wave's correlation time in the fit, in units of 1/ωp
  T episode_time_constants = T(12);   // an episode lasts this many slowest time constants of the design
  T episode_min_s = T(120), episode_max_s = T(1200);
  T box_s = T(1);                     // width of the basis pulses (≪ 1/ωc)
  T notch_zeta = T(0.4);              // the fit's prewhitening notches (below)
  T residual_wave_fraction = T(0.3);  // the wave's RMS after them, as a fraction of its RMS
};

template <class T>
class TransientCorrector {
 public:
  static constexpr int K = transient_basis_size;

  void configure(const TransientOptions<T>& o, T sample_rate_hz) noexcept {
    o_ = o;
    rate_hz_ = sample_rate_hz;
    stride_ = std::size_t(std::lround(sample_rate_hz / o.regression_rate_hz));
    if (stride_ < 1) stride_ = 1;
    box_samples_ = std::size_t(std::lround(o.box_s * sample_rate_hz));
    if (box_samples_ < 1) box_samples_ = 1;
    const T inverse_tau = rate_hz_ / T(box_samples_);
    inverse_tau_power_[0] = inverse_tau;
    inverse_tau_power_[1] = inverse_tau * inverse_tau;
    inverse_tau_power_[2] = inverse_tau * inverse_tau * inverse_tau;
    reset();
  }

  void reset() noexcept {
    active_ = false;
    bias_base_ = T(0);
    for (int k = 0; k < K; ++k) theta_[k] = T(0);
    correction_sd_m_ = T(0);
  }

  // Opens an episode from the next sample: prior mean and 1σ of θ (units above).
  void start(const T (&prior_mean)[K], const T (&prior_sd)[K], T slowest_time_constant_s) noexcept {
    if (!o_.enabled) return;
    if (active_) bias_base_ += theta_[0];  // the previous episode's fit stays folded in
    for (int k = 0; k < K; ++k) {
      basis_[k].reset();
      theta_[k] = T(0);
      prior_[k] = double(prior_mean[k]);
      for (auto& z : lowpass_state_[k]) z[0] = z[1] = 0.0;
      const double sd = std::fmax(double(prior_sd[k]), 1e-12);
      precision_[k] = 1.0 / (sd * sd);
      for (int j = 0; j < K; ++j) gram_[k][j] = 0.0;
      moment_[k] = 0.0;
    }
    response_square_ = 0.0, updates_ = 0, misfit_ratio_ = 1.0;
    const T tau = slowest_time_constant_s > T(0) ? slowest_time_constant_s : T(100);
    episode_samples_ = std::size_t(std::fmin(std::fmax(o_.episode_time_constants * tau, o_.episode_min_s), o_.episode_max_s) * rate_hz_);
    for (auto& z : lowpass_state_[K]) z[0] = z[1] = 0.0;
    lowpass_omega_ = T(0);
    n_ = 0;
    active_ = true;
    pending_prior_fold_ = true;
  }

  // Subtract this from the acceleration before the filter: the bias so far plus this
  // episode's share of the basis inputs.
  T input_offset() const noexcept {
    if (!active_) return bias_base_;
    T offset = bias_base_;
    for (int k = 0; k < K; ++k) offset += theta_[k] * basis_input(k, n_);
    return offset;
  }

  // After the filter has stepped on (u − input_offset()) with c: steps the basis, refits
  // every stride_ samples and folds the change of θ̂ into `filter`. wave_variance_m2 and
  // omega_p set the fit's weight (the current design's Ap²/2 and ωp).
  void after_step(const FilterCoefficients<T>& c, DiscreteHeaveFilter<T>& filter, T wave_variance_m2, T omega_p) noexcept {
    if (!active_) return;
    T phi[K];
    for (int k = 0; k < K; ++k) phi[k] = basis_[k].step(c, basis_input(k, n_)).heave_m;
    ++n_;
    if (pending_prior_fold_) {  // the prior's mean at once: the detector's estimate of a step
      pending_prior_fold_ = false;
      T prior[K];
      for (int k = 0; k < K; ++k) prior[k] = T(prior_[k]);
      fold(filter, prior);
    }
    if (n_ % stride_ == 0) {
      double y_raw = double(filter.output().heave_m);
      for (int k = 0; k < K; ++k) y_raw += double(theta_[k]) * double(phi[k]);
      if (!(std::fabs(omega_p - lowpass_omega_) <= T(0.01) * lowpass_omega_)) design_lowpass(omega_p);
      double lp[K + 1];
      for (int k = 0; k < K; ++k) lp[k] = lowpass(k, double(phi[k]));
      lp[K] = lowpass(K, y_raw);
      for (int k = 0; k < K; ++k) {
        for (int j = 0; j < K; ++j) gram_[k][j] += lp[k] * lp[j];
        moment_[k] += lp[k] * lp[K];
      }
      response_square_ += lp[K] * lp[K];
      ++updates_;
      refit(filter, phi, wave_variance_m2 * o_.residual_wave_fraction * o_.residual_wave_fraction, omega_p);
    }
    if (n_ >= episode_samples_) {
      bias_base_ += theta_[0];
      for (int k = 0; k < K; ++k) theta_[k] = T(0);
      active_ = false;
      correction_sd_m_ = T(0);
    }
  }

  // Ends the episode now, its fit kept (the filter it corrected is being replaced).
  void finish() noexcept {
    if (!active_) return;
    bias_base_ += theta_[0];
    for (int k = 0; k < K; ++k) theta_[k] = T(0);
    active_ = false;
    correction_sd_m_ = T(0);
  }

  // The basis follows every retune of the filter (a linear map of the state).
  void retune(const FilterDesign<T>& from, const FilterDesign<T>& to, const FilterCoefficients<T>& c, T omega_p) noexcept {
    if (!active_) return;
    for (DiscreteHeaveFilter<T>& b : basis_) b.retune(from, to, c, omega_p);
  }
  // The same for a map of the states for the sea (retune_map.h): the filter's own, so that
  // the basis stays its response to the basis inputs.
  void retune(const RetuneMap& map, const FilterCoefficients<T>& c) noexcept {
    if (!active_) return;
    for (DiscreteHeaveFilter<T>& b : basis_) apply_retune_map(map, b, c);
  }

  bool active() const noexcept { return active_; }
  // 1σ of the correction now in the output [m]: how far the fit may still be off.
  T correction_sd_m() const noexcept { return active_ ? correction_sd_m_ : T(0); }
  // The same, scaled by the fit's own misfit where its residual exceeds the wave the weight
  // assumes (the least-squares σ² estimated from the residual): what heave_settling trusts.
  // On a sea far from the fit's notches the wave leaks into it, and the plain 1σ read under
  // 2.5 cm while the error was 0.6 m (`constant-bias --tp 16`, measured).
  T checked_correction_sd_m() const noexcept { return active_ ? T(double(correction_sd_m_) * std::sqrt(misfit_ratio_)) : T(0); }
  T bias_m_s2() const noexcept { return bias_base_ + (active_ ? theta_[0] : T(0)); }
  T elapsed_s() const noexcept { return T(n_) / rate_hz_; }

 private:
  // Boxes of 1/τ, (1, −1)/τ², (1, −2, 1)/τ³ (precomputed: no division per sample).
  T basis_input(int k, std::size_t n) const noexcept {
    if (k == 0) return T(1);
    if (n >= 3 * box_samples_) return T(0);
    const std::size_t box = n / box_samples_;
    static constexpr T pattern[3][3] = {{T(1), T(0), T(0)}, {T(1), T(-1), T(0)}, {T(1), T(-2), T(1)}};
    return pattern[k - 1][box] * inverse_tau_power_[k - 1];
  }

  // Three notches across the wave's band, at 0.75, 1 and 1.35 ωp (ζ = notch_zeta), bilinear
  // with prewarping at the regression rate. Not a low-pass: that would delay what the fit
  // learns in its first seconds by the low-pass's own lag.
  void design_lowpass(T omega_p) noexcept {
    lowpass_omega_ = omega_p;
    const double rate = double(rate_hz_) / double(stride_), at[3] = {0.75, 1.0, 1.35};
    for (int s = 0; s < 3; ++s) {
      const double w0 = at[s] * double(omega_p), k = std::tan(std::fmin(w0 / (2.0 * rate), 1.4));
      const double q = 1.0 / (2.0 * double(o_.notch_zeta)), norm = 1.0 / (1.0 + k / q + k * k);
      lowpass_[s] = {(1.0 + k * k) * norm, 2.0 * (k * k - 1.0) * norm, (1.0 + k * k) * norm, 2.0 * (k * k - 1.0) * norm,
                     (1.0 - k / q + k * k) * norm};
    }
  }

  double lowpass(int signal, double x) noexcept {  // direct form II transposed
    for (int s = 0; s < 3; ++s) {
      const Biquad& c = lowpass_[s];
      double* z = lowpass_state_[signal][s];
      const double y = c.b0 * x + z[0];
      z[0] = c.b1 * x - c.a1 * y + z[1];
      z[1] = c.b2 * x - c.a2 * y;
      x = y;
    }
    return x;
  }

  void fold(DiscreteHeaveFilter<T>& filter, const T (&theta)[K]) noexcept {
    for (int k = 0; k < K; ++k) {
      const T delta = theta[k] - theta_[k];
      if (delta != T(0)) filter.add_scaled(basis_[k], -delta);
      theta_[k] = theta[k];
    }
  }

  // θ̂ = (w G + Λ)⁻¹ (w g + Λ θ_prior), by Cholesky; a failed factorization keeps θ̂.
  void refit(DiscreteHeaveFilter<T>& filter, const T (&phi)[K], T wave_variance_m2, T omega_p) noexcept {
    const double samples_per_correlation =
        std::fmax(1.0, double(o_.correlation_periods) / std::fmax(double(omega_p), 1e-3) * double(rate_hz_) / double(stride_));
    const double w = 1.0 / (std::fmax(double(wave_variance_m2), 1e-6) * samples_per_correlation);
    double a[K][K], r[K];
    for (int k = 0; k < K; ++k) {
      for (int j = 0; j < K; ++j) a[k][j] = w * gram_[k][j];
      a[k][k] += precision_[k];
      r[k] = w * moment_[k] + precision_[k] * prior_[k];
    }
    if (!cholesky_lower_in_place(a, K)) return;  // in place: the lower triangle holds L
    double z[K], x[K], v[K];
    for (int k = 0; k < K; ++k) {  // L z = r, L v = φ
      double s = r[k], t = double(phi[k]);
      for (int i = 0; i < k; ++i) s -= a[k][i] * z[i], t -= a[k][i] * v[i];
      z[k] = s / a[k][k];
      v[k] = t / a[k][k];
    }
    for (int k = K - 1; k >= 0; --k) {  // Lᵀ x = z
      double s = z[k];
      for (int i = k + 1; i < K; ++i) s -= a[i][k] * x[i];
      x[k] = s / a[k][k];
    }
    T theta[K];
    double variance = 0.0;
    for (int k = 0; k < K; ++k) {
      if (!std::isfinite(x[k])) return;
      theta[k] = T(x[k]);
      variance += v[k] * v[k];  // φᵀ P φ = |L⁻¹ φ|²
    }
    fold(filter, theta);
    correction_sd_m_ = T(std::sqrt(variance));
    // The residual's mean square against the variance the weight assumes (a reduced χ²): the
    // sum of squares from the normal equations, Σy² − 2 θ̂ᵀg + θ̂ᵀGθ̂.
    double rss = response_square_;
    for (int k = 0; k < K; ++k) {
      rss -= 2.0 * x[k] * moment_[k];
      for (int j = 0; j < K; ++j) rss += x[k] * gram_[k][j] * x[j];
    }
    misfit_ratio_ = std::fmax(1.0, std::fmax(rss, 0.0) / (double(updates_) * std::fmax(double(wave_variance_m2), 1e-12)));
  }

  struct Biquad {
    double b0, b1, b2, a1, a2;
  };

  TransientOptions<T> o_;
  Biquad lowpass_[3] = {};
  double lowpass_state_[K + 1][3][2] = {};
  T lowpass_omega_ = T(0);
  T rate_hz_ = T(100);
  T inverse_tau_power_[3] = {T(1), T(1), T(1)};
  std::size_t stride_ = 10, box_samples_ = 100, episode_samples_ = 0, n_ = 0;
  bool active_ = false, pending_prior_fold_ = false;
  DiscreteHeaveFilter<T> basis_[K];
  T theta_[K] = {};  // folded into the filter so far
  T bias_base_ = T(0);
  T correction_sd_m_ = T(0);
  double gram_[K][K] = {}, moment_[K] = {}, prior_[K] = {}, precision_[K] = {};
  double response_square_ = 0.0, misfit_ratio_ = 1.0;  // Σ y², and the reduced χ² of the fit (≥ 1)
  std::size_t updates_ = 0;
};

}  // namespace heavekit::runtime
