#pragma once
// The power-on estimate (power_on_estimate.h) on K sea models at once: the JONSWAP shape at
// the default ωp times spread^j, j = −(K−1)/2 … (K−1)/2 (K 3, spread 1.8: Tp 18, 10 and 5.6 s),
// every one stepped on every sample from power-on. The output is the default sea's model
// until the sea's first estimate (64 s), then, over fade_s, the model nearest the estimated
// ωp, which has run since power-on and so is as converged as if it had been chosen then.
//
// Why: a model of the default sea (Tp 10 s) is disowned by its innovations on a 16–20 s swell
// within 30 s, and the output was the family's alone, on designs retuned from the default,
// for the minutes its correction needs. Choosing by the models' own likelihood instead was
// tried: the acceleration's likelihood cannot tell a swell's model from a wind sea's (it
// weighs the wave by ω⁴, and both explain the acceleration; the Tp-18 s model won on an 11-s
// sea within 6 s, and the first 300 s went 0.119 → 0.173 m for pole-zero, measured).
//
// spread 0 (or K = 1): the default sea's model alone, the single estimate bit for bit.
// No heap, no exceptions; K × 10.3 kB, and K times the single estimate's cost per sample
// while it runs (0.33 M instructions a model on an M4F in software double: docs/embedded.md).
#include <cmath>
#include <cstddef>

#include "heavekit/runtime/power_on_estimate.h"

namespace heavekit::runtime {

template <std::size_t K>
class PowerOnBank {
  static_assert(K % 2 == 1, "an odd number of models: the default sea's in the middle");
  static constexpr std::size_t middle = (K - 1) / 2;
  static constexpr double above_weight = 3.0;

 public:
  using Estimate = PowerOnEstimate::Estimate;

  void configure(const PowerOnOptions& o, double spread, double fade_s = 5.0) noexcept {
    models_used_ = spread > 1.0 ? K : 1;
    for (std::size_t j = 0; j < models_used_; ++j) {
      const std::size_t k = models_used_ == 1 ? middle : j;
      PowerOnOptions m = o;
      m.omega_p_rad_s = o.omega_p_rad_s * std::pow(spread, double(k) - double(middle));  // k = middle alone: ×1
      models_[k].configure(m);
      omega_p_[k] = m.omega_p_rad_s;
    }
    fade_samples_ = std::fmax(1.0, fade_s * o.sample_rate_hz);
    active_ = previous_ = middle;
  }
  void start() noexcept {
    for_each_used([](PowerOnEstimate& m) { m.start(); });
    active_ = previous_ = middle;
    fade_left_ = 0.0;
  }
  void stop() noexcept {
    for_each_used([](PowerOnEstimate& m) { m.stop(); });
  }
  bool running() const noexcept { return models_[active_].running(); }
  std::size_t active_model() const noexcept { return active_; }
  double active_omega_p_rad_s() const noexcept { return omega_p_[active_]; }
  // By select()'s rule, the model nearest ωp (K for none: one model, or no ωp).
  std::size_t nearest_model(double omega_p_rad_s) const noexcept {
    if (models_used_ == 1 || !(omega_p_rad_s > 0.0)) return K;
    std::size_t nearest = K;
    double best = HUGE_VAL;
    for (std::size_t k = 0; k < K; ++k) {
      const double d = std::fabs(std::log(omega_p_rad_s / omega_p_[k])) * (omega_p_[k] > omega_p_rad_s ? above_weight : 1.0);
      if (d < best) best = d, nearest = k;
    }
    return nearest;
  }
  const PowerOnEstimate& model(std::size_t k) const noexcept { return models_[k]; }
  static constexpr std::size_t default_model = middle;
  // Every model but the default sea's, for a caller that runs that one itself (HeaveObserver).
  void step_others(double u, bool good, bool hold = false) noexcept {
    if (models_used_ == 1) return;
    for (std::size_t k = 0; k < K; ++k)
      if (k != middle) models_[k].step(u, good, hold);
  }

  // The sea's estimate: the output moves to the model nearest its ωp in ratio, a model above
  // it counted as three times as far. A model of a faster sea errs more on a slow one than
  // one of a slower sea on a fast one (its heave error falls above its ωp, docs/limit.md):
  // nearest, an 8-s sea estimated at 0.89 rad/s went to the Tp-5.6 s model and pole-zero's
  // 60–300 s read 0.045 m, not 0.040; weighted, 12–13 s seas go to the Tp-18 s model and read
  // 0.052 and 0.064 m, not 0.074 and 0.12 (seeds 1–4, measured). True when it changes.
  bool select(double omega_p_rad_s) noexcept {
    const std::size_t nearest = nearest_model(omega_p_rad_s);
    if (nearest == K || nearest == active_ || !models_[nearest].running()) return false;
    previous_ = active_, active_ = nearest;
    fade_left_ = fade_samples_;
    return true;
  }

  Estimate step(double u, bool good, bool hold = false) noexcept {
    if (models_used_ == 1) return models_[middle].step(u, good, hold);
    Estimate e[K];
    for (std::size_t k = 0; k < K; ++k) e[k] = models_[k].step(u, good, hold);
    if (!(fade_left_ > 0.0)) return e[active_];
    // Over fade_s from the previous model to the chosen one: their heave differs by what
    // either misses, and a step of it would reach the output in one sample.
    const double w = fade_left_ / fade_samples_;
    fade_left_ -= 1.0;
    const Estimate& a = e[active_];
    const Estimate& b = e[previous_];
    Estimate out;
    out.heave_m = a.heave_m + w * (b.heave_m - a.heave_m);
    out.heave_rate_m_s = a.heave_rate_m_s + w * (b.heave_rate_m_s - a.heave_rate_m_s);
    const double d = a.heave_m - b.heave_m;
    out.heave_var_m2 = (1.0 - w) * a.heave_var_m2 + w * b.heave_var_m2 + w * (1.0 - w) * d * d;
    out.trust = (1.0 - w) * a.trust + w * b.trust;
    return out;
  }

 private:
  template <class F>
  void for_each_used(F f) noexcept {
    if (models_used_ == 1) return f(models_[middle]);
    for (PowerOnEstimate& m : models_) f(m);
  }

  PowerOnEstimate models_[K];
  double omega_p_[K] = {};
  std::size_t models_used_ = 1, active_ = middle, previous_ = middle;
  double fade_left_ = 0.0, fade_samples_ = 1.0;
};

}  // namespace heavekit::runtime
