#pragma once
// A bias step too small for the acceleration alone, for the filter families
// (adaptive_heave_filter.h). bias_step_detector.h compares cubic fits a second either side
// of each instant; under a 4 m sea its threshold is some 0.04 m/s², and a 1 mg step (an
// ordinary MEMS temperature shift) passes unseen, to leave 0.9–1.7 m in the heave (measured).
// The observer finds such a step in its own innovations (innovation_step_test.h). This gives
// the other families the same eyes: a steady Kalman filter on the JONSWAP model of the
// estimated sea (ωp, Ap; observer_design.h), run beside the family only to whiten the
// acceleration, and the observer's likelihood-ratio test on its innovations. Its heave is
// never used: the family's output stays the family's, and a step found here is corrected as
// every step is (transient_correction.h).
//
// The model is the sea's JONSWAP shape, not the measured spectrum (the observer fits that):
// where the sea differs (a second system, a broad swell) the innovations are coloured, the
// test's learnt scale grows with them, and a step is found later, never falsely sooner.
// Re-designed when the sea has moved by redesign_fraction; each design is learnt again for
// learn_s. The design (a Riccati solve and the step signature, in double) is 268 µs on the
// host; it runs on the sample that brings the sea state. Allocation-free, noexcept.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "heavekit/runtime/bias_step_detector.h"
#include "heavekit/runtime/innovation_step_test.h"
#include "heavekit/runtime/observer_design.h"
#include "heavekit/runtime/observer_redesign.h"
#include "heavekit/runtime/spectrum_nodes.h"
#include "heavekit/runtime/steady_kalman.h"

namespace heavekit::runtime {

struct SmallStepWatchOptions {
  bool enabled = true;
  double jonswap_gamma = 3.3;
  double bias_walk_m2_s5 = 1e-10;  // qb in the model: the bias state follows a slow walk, not a step
  double redesign_fraction = 0.1;  // re-design when ωp moves by this, or Ap by twice this
  // The filter runs on means of the acceleration over 1/rate_hz: a wave is smooth over 50 ms
  // and the test reads quarter-second blocks, so nothing is lost (the same step found, its
  // time within a block), at a fifth of the cost (34 → 11 ns a sample at 100 Hz, measured).
  double rate_hz = 20.0;
  // No step is declared while the acceleration's last 8 s (about its slow mean) exceed this ×
  // its last 120 s, nor for hold_s after: the first seconds of a sea that grows look like a
  // step to a model of the sea before (a calm sea that became a storm within 10 s read as a
  // 1 mg step 4 s in, measured), and a step does not move the acceleration's spread.
  double growth_gate = 4.0;
  double growth_hold_s = 16.0;
  // A step found sooner than early_lag_s after it needs early_sigmas (its size over its 1σ):
  // within half a wave period a sea that starts to grow projects onto a step's signature as
  // well as a step does (the storm above, 5.1σ at 4.8 s; a 1 mg step is found some 12 s
  // after it), and by early_lag_s its wave has turned.
  double early_lag_s = 8.0;
  double early_sigmas = 8.0;
  // The test's raw gate (InnovationStepOptions::raw_gate) at 5.5, not 8: a calm sea (Hs
  // 0.3 m, Tp 8 s) growing to Hs 8 m, Tp 11 s within 60 s read as a −0.05 m/s² step 15 s in,
  // its innovations' 8-s mean square 6.0–7.5× their 120-s one, and left 4.4 m of error
  // (measured 2026-12-22). The growth is at the new swell's low frequencies, where the
  // acceleration's spread (growth_gate) had risen only 1.7×. Real steps were found at 2.8–4.7×
  // (50 records, +0.02 and −0.01 m/s²); those above 5.5× are now left to the bias-step
  // detector: the +0.02 m/s² steps' median peak rose from 1.16 to 1.31 m (pole-zero).
  InnovationStepOptions test = [] {
    InnovationStepOptions t;
    t.gate_on_residual = true;
    t.raw_gate = 5.5;
    return t;
  }();
};

template <class T>
class SmallStepWatch {
 public:
  static constexpr std::size_t n = ObserverDesign::states;

  void configure(const SmallStepWatchOptions& o, double sample_rate_hz, double sigma2) noexcept {
    o_ = o;
    decimation_ = std::size_t(std::fmax(1.0, std::round(sample_rate_hz / o.rate_hz)));
    sample_rate_hz_ = sample_rate_hz / double(decimation_);  // the filter's
    design_options_.sample_rate_hz = sample_rate_hz_;
    design_options_.sigma2 = sigma2;  // two-sided: the means' variance σn² · rate follows from it
    design_options_.bias_walk_m2_s5 = o.bias_walk_m2_s5;
    shape_ = jonswap_shape_for(o.jonswap_gamma);
    mean_alpha_ = 1.0 / (30.0 * sample_rate_hz_), short_alpha_ = 1.0 / (8.0 * sample_rate_hz_);
    long_samples_ = std::size_t(120.0 * sample_rate_hz_), long_alpha_ = 1.0 / double(long_samples_);
    hold_samples_ = std::size_t(o.growth_hold_s * sample_rate_hz_);
    stop();
  }

  void stop() noexcept {
    running_ = false;
    mean_ = short_ms_ = long_ms_ = 0.0;
    growth_samples_ = growth_left_ = 0;
    group_fill_ = 0;
    group_sum_ = 0.0;
    group_good_ = true;
    designed_omega_p_ = designed_amplitude_ = 0.0;
  }

  // For the sea (ωp, Ap): designs when none is running or the sea has moved, and starts from
  // `bias_m_s2` (the family's estimate) with the sea states at rest. False when the design failed.
  bool follow(double omega_p_rad_s, double amplitude_m, T bias_m_s2) noexcept {
    if (!o_.enabled || !(omega_p_rad_s > 0.0) || !(amplitude_m > 0.0)) return false;
    if (running_ && std::fabs(omega_p_rad_s - designed_omega_p_) <= o_.redesign_fraction * designed_omega_p_ &&
        std::fabs(amplitude_m - designed_amplitude_) <= 2.0 * o_.redesign_fraction * designed_amplitude_)
      return true;
    SeaModel m = shape_at(shape_, omega_p_rad_s, 1.0);
    ObserverDesign d;
    discretize_sea_model(m, design_options_, d);  // the model's heave RMS, without a Riccati solve
    if (!(d.heave_rms_m > 0.0) || !std::isfinite(d.heave_rms_m)) return running_;
    m.log_gain += 0.5 * std::log(amplitude_variance_scale(amplitude_m, d.heave_rms_m));
    d = design_observer(m, design_options_);
    if (!d.valid) return running_;
    gains_.set(d);
    test_.configure(d, sample_rate_hz_, o_.test);
    for (T& v : x_) v = T(0);
    x_[n - 1] = bias_m_s2;
    designed_omega_p_ = omega_p_rad_s, designed_amplitude_ = amplitude_m;
    running_ = true;
    return true;
  }

  // One sample of the acceleration, gravity removed (the bias in it); nothing while not
  // running. A detection's samples_since_step counts input samples.
  BiasStepDetection<T> add(T u, bool good) noexcept {
    if (!o_.enabled) return {};
    group_sum_ += good ? double(u) : 0.0;
    group_good_ = group_good_ && good;
    if (++group_fill_ < decimation_) return {};
    const double mean = group_sum_ / double(decimation_);
    const bool group_good = group_good_;  // a rejected sample spoils its group's mean
    group_fill_ = 0, group_sum_ = 0.0, group_good_ = true;
    if (group_good) watch_growth(mean);
    if (!running_) return {};
    const T innovation = gains_.step(x_, group_good ? T(mean) : T(0), group_good);
    if (!group_good) {
      test_.restart();
      return {};
    }
    if (!std::isfinite(innovation)) {  // a last resort: the filter starts again
      for (T& v : x_) v = T(0);
      test_.restart();
      return {};
    }
    BiasStepDetection<T> d = test_.add(innovation);
    if (!d.detected || growth_left_ > 0) return {};
    // At the oldest lag held (the blocks' restart, or the longest lag): what an estimate of a
    // step taken before missed, or a step older than the window. Taken as a step there, its
    // size read about 2.5× what was missed (the window sees the late, large part of its
    // signature), and each correction called for the next, of the other sign and larger, on
    // 16–20 s seas (0.027, −0.016, 0.031, … −0.14 m/s² within 90 s, measured).
    const std::size_t oldest = std::min(test_.blocks_held(), InnovationStepTest<T>::longest_lag_blocks());
    if (double(d.samples_since_step) >= double((oldest - 1) * test_.block_samples())) return {};
    const bool early = double(d.samples_since_step) < o_.early_lag_s * sample_rate_hz_;
    if (early && !(std::fabs(double(d.size_m_s2)) >= o_.early_sigmas * double(d.size_sd_m_s2))) return {};
    d.samples_since_step *= T(decimation_);
    return d;
  }

  // A step taken (found here or elsewhere), `samples_since` input samples ago: the filter is
  // linear, so its state is made what it would be had the step been known,
  // x ← x − Δb s(k) + Δb e_bias, s(k) its own state k samples after a unit step of the
  // measurement from rest (k filter steps; the difference then decays as the closed loop's
  // answer to Δb e_bias would have). With the bias state shifted alone, the sea states kept
  // what they took of the step, and their transient read as a second step (measured). The
  // test's blocks start again: they hold the step.
  void take_step(T size_m_s2, T samples_since) noexcept {
    if (!running_) return;
    const double groups = (double(samples_since) - double(group_fill_)) / double(decimation_);  // the filter's samples since
    T s[n] = {};
    const std::size_t since = std::size_t(std::fmin(std::fmax(0.0, std::round(groups)), double(max_fold_samples)));
    for (std::size_t k = 0; k < since; ++k) gains_.step(s, T(1), true);
    for (std::size_t i = 0; i < n; ++i) x_[i] -= size_m_s2 * s[i];
    x_[n - 1] += size_m_s2;
    test_.restart();
  }
  static constexpr std::size_t max_fold_samples = 4096;
  // A detection left to another detector: the test's blocks start again.
  void restart() noexcept { test_.restart(); }

  bool running() const noexcept { return running_; }
  bool sea_growing() const noexcept { return growth_left_ > 0; }
  double designed_omega_p_rad_s() const noexcept { return designed_omega_p_; }

 private:
  void watch_growth(double u) noexcept {
    mean_ += mean_alpha_ * (u - mean_);
    const double d2 = (u - mean_) * (u - mean_);
    if (growth_samples_ == 0) short_ms_ = long_ms_ = d2;
    // The long mean square: a running mean over its first 120 s, then exponential.
    const double long_alpha = growth_samples_ < long_samples_ ? 1.0 / double(growth_samples_ + 1) : long_alpha_;
    ++growth_samples_;
    short_ms_ += short_alpha_ * (d2 - short_ms_);
    long_ms_ += long_alpha * (d2 - long_ms_);
    if (short_ms_ > o_.growth_gate * long_ms_) growth_left_ = hold_samples_;
    else if (growth_left_ > 0) --growth_left_;
  }

  SmallStepWatchOptions o_;
  ObserverDesignOptions design_options_;
  SeaModel shape_;
  SteadyKalman<T, n> gains_;
  InnovationStepTest<T> test_;
  T x_[n] = {};
  double group_sum_ = 0.0;
  std::size_t decimation_ = 1, group_fill_ = 0;
  bool group_good_ = true;
  double sample_rate_hz_ = 100.0, designed_omega_p_ = 0.0, designed_amplitude_ = 0.0;
  double mean_ = 0.0, short_ms_ = 0.0, long_ms_ = 0.0;  // the acceleration's slow mean, and its spread about it
  double mean_alpha_ = 0.0, short_alpha_ = 0.0, long_alpha_ = 0.0;
  std::size_t growth_samples_ = 0, growth_left_ = 0, long_samples_ = 1, hold_samples_ = 0;
  bool running_ = false;
};

}  // namespace heavekit::runtime
