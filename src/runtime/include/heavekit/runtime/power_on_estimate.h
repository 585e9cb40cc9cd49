#pragma once
// A heave estimate from the first sample, for the highpass families (adaptive_heave_filter.h):
// the time-varying Kalman filter of the observer family (time_varying_kalman.h) on the
// default sea's model (the JONSWAP shape at the default ωp and Ap, observer_redesign.h), with
// the bias a state of prior 1σ bias_prior_m_s2. A highpass filter has not seen the wave's
// past at power-on, and its transient correction (transient_correction.h) needs tens of
// seconds to learn it; a model of the sea knows from the first second that heave is a wave
// (0.9 m RMS over the first 10 s of the transients record through the corrected higher
// order, against 0.24 m from this estimate, measured). The family's output blends from it to
// its own by their variances (AdaptiveHeaveFilter::blend_power_on), and it stops within
// max_s + fade_s (later while held: PowerOnOptions). No heap, no exceptions; in double whatever the filter's type.
#include <cmath>
#include <cstddef>

#include "heavekit/runtime/observer_design.h"
#include "heavekit/runtime/observer_redesign.h"
#include "heavekit/runtime/spectrum_nodes.h"
#include "heavekit/runtime/time_varying_kalman.h"

namespace heavekit::runtime {

struct PowerOnOptions {
  bool enabled = true;
  double sample_rate_hz = 100.0, sigma2 = 1e-4;  // as the filter's
  double omega_p_rad_s = 0.63, amplitude_m = 1.0, gamma = 3.3;  // the default sea
  double bias_prior_m_s2 = 0.05;
  double bias_walk_m2_s5 = 1e-10;
  // From max_s its trust falls linearly to 0 over fade_s, and then it stops. Cut at max_s,
  // a family it still held (weight 0.9) stepped by its own error within one sample:
  // pole-zero by 0.39 m on paper-table1 at 120 s (measured). While the caller says hold (its
  // family not ready: AdaptiveHeaveFilter::blend_power_on says when, and what it gains) the
  // fade waits, to hold_max_s at most.
  double max_s = 120.0, fade_s = 20.0, hold_max_s = 240.0;
  // The model's check: the innovations' mean square over consistency_s, as a multiple of
  // their predicted variance. At consistent_ratio the estimate's weight starts to fall; at
  // twice that it is 0: a sea far from the default (a 20-s swell under a model at 10 s) is
  // left to the family. So below 1/consistent_ratio, to 0 at half that: a sea far smaller
  // than the default (a calm start) would have the model's heave follow the sensor's noise
  // (3–4 cm for the first 8 s of the trimmed flume record, against 1 cm offline, measured).
  double consistency_s = 3.0, consistent_ratio = 2.0;
};

class PowerOnEstimate {
  static constexpr std::size_t n = ObserverDesign::states, ns = ObserverDesign::sea_states;

 public:
  struct Estimate {
    double heave_m = 0.0, heave_rate_m_s = 0.0;
    double heave_var_m2 = 0.0;  // its own, from P
    double trust = 0.0;         // 0–1 from the model's check (PowerOnOptions)
  };

  // The default sea's model sampled (discretize_sea_model: no fit, no Riccati solve, in the
  // cascade's coordinates, which double needs no whitening for), in place.
  void configure(const PowerOnOptions& o) noexcept {
    o_ = o;
    valid_ = false;
    if (!o.enabled) return;
    ObserverDesignOptions d;
    d.sample_rate_hz = o.sample_rate_hz, d.sigma2 = o.sigma2, d.bias_walk_m2_s5 = o.bias_walk_m2_s5;
    SeaModel m = shape_at(jonswap_shape_for(o.gamma), o.omega_p_rad_s, 1.0);
    discretize_sea_model(m, d, design_);
    if (!(design_.heave_rms_m > 0.0) || !std::isfinite(design_.heave_rms_m)) return;
    // Scaled to the default amplitude: the sea's input noise and its covariance by the factor
    // (a second discretization of the scaled model would give the same).
    const double scale = amplitude_variance_scale(o.amplitude_m, design_.heave_rms_m);
    for (std::size_t i = 0; i < ns; ++i)
      for (std::size_t j = 0; j < ns; ++j) design_.Qd(i, j) *= scale, design_.sea_covariance(i, j) *= scale;
    valid_ = all_finite(design_.Phi) && all_finite(design_.Qd) && all_finite(design_.sea_covariance);
    for (std::size_t i = 0; i < n; ++i) h_[i] = design_.H(0, i), cp_[i] = design_.Cp(0, i), cv_[i] = design_.Cv(0, i);
    alpha_ = 1.0 / std::fmax(1.0, o.consistency_s * o.sample_rate_hz);
    running_ = false;
  }

  // From rest: x = 0, P = the default sea's stationary covariance and the bias prior.
  void start() noexcept {
    running_ = valid_;
    samples_ = 0;
    fade_from_s_ = -1.0;
    ratio_ = 1.0;
    for (double& v : x_) v = 0.0;
    P_ = ObserverDesign::Square::zero();
    for (std::size_t i = 0; i < ns; ++i)
      for (std::size_t j = 0; j < ns; ++j) P_(i, j) = design_.sea_covariance(i, j);
    P_(n - 1, n - 1) = o_.bias_prior_m_s2 * o_.bias_prior_m_s2;
  }
  void stop() noexcept { running_ = false; }
  bool running() const noexcept { return running_; }
  // Its model, state and posterior covariance: what a switch to a fitted model maps from
  // (HeaveObserver's power-on bank).
  const ObserverDesign& design() const noexcept { return design_; }
  const double (&state() const noexcept)[n] { return x_; }
  const ObserverDesign::Square& covariance() const noexcept { return P_; }

  // One sample of a_z − g (the bias in it); good: not rejected by the screen; hold: the fade
  // waits (PowerOnOptions::hold_max_s).
  Estimate step(double u, bool good, bool hold = false) noexcept {
    Estimate e;
    if (!running_) return e;
    double s = 0.0;
    const double nu = TimeVaryingKalman::step(design_, h_, x_, P_, M_, u, good, &s);
    if (good && s > 0.0) ratio_ += alpha_ * (nu * nu / s - ratio_);
    for (std::size_t i = 0; i < n; ++i) e.heave_m += cp_[i] * x_[i], e.heave_rate_m_s += cv_[i] * x_[i];
    double v = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) v += cp_[i] * P_(i, j) * cp_[j];
    e.heave_var_m2 = std::fmax(v, 0.0) * std::fmax(1.0, ratio_);  // a model the innovations disown counts for less
    const double too_big = 2.0 - ratio_ / o_.consistent_ratio, too_small = 2.0 * ratio_ * o_.consistent_ratio - 1.0;
    e.trust = std::fmin(1.0, std::fmax(0.0, std::fmin(too_big, too_small)));
    const double t_s = double(samples_) / o_.sample_rate_hz;
    if (fade_from_s_ < 0.0 && t_s >= o_.max_s && (!hold || t_s >= std::fmax(o_.hold_max_s, o_.max_s))) fade_from_s_ = t_s;
    const double left_s = fade_from_s_ < 0.0 ? o_.fade_s : fade_from_s_ + o_.fade_s - t_s;
    if (left_s < o_.fade_s) e.trust *= std::fmax(0.0, left_s / o_.fade_s);
    ++samples_;
    if (left_s <= 0.0 || !std::isfinite(e.heave_m) || !std::isfinite(e.heave_rate_m_s)) {
      running_ = false;
      e.trust = 0.0;
    }
    return e;
  }

 private:
  PowerOnOptions o_;
  ObserverDesign design_;
  double h_[n] = {}, cp_[n] = {}, cv_[n] = {}, x_[n] = {};
  ObserverDesign::Square P_ = ObserverDesign::Square::zero();
  double M_[n][n] = {};
  double alpha_ = 1.0 / 300.0, ratio_ = 1.0, fade_from_s_ = -1.0;
  std::size_t samples_ = 0;
  bool valid_ = false, running_ = false;
};

}  // namespace heavekit::runtime
