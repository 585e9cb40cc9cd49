#pragma once
// The delayed heave from the observer's own model (issue 20, item 3): the fixed-lag smoother
// of its Kalman filter, in the innovations form (Anderson & Moore, Optimal Filtering, 1979,
// §7.3), for the heave alone:
//
//   p̂(m | m+J) = p̂(m | m) + Σ_{j=1..J} g_j ν_{m+j},
//   g_j = Cp P⁺ Φᵀ (Āᵀ)^{j−1} Hᵀ / S,   Ā = Φ (I − K H),   S = H P⁻ Hᵀ + R,
//   var p̂(m | m+J) = Cp P⁺ Cpᵀ − S Σ_{j≤J} g_j²,
//
// with the observer's steady P⁻ and K (observer_design.h). The observer feeds it (attach):
// every filtered heave p̂(m|m) and innovation ν, the replayed ones after a bias step too, so
// the delayed output is corrected with the real-time one; and every design, whose gains it
// takes at once. While the observer's gain is time-varying (power-on, a switch, a step) its
// innovations are not the steady filter's, and before its model has met a whole window's
// spectrum the model is provisional: the instants whose sums hold such samples are flagged
// heave_settling. The smoother's own 1σ (heave_sd_m) is below the real-time one's, so the
// real-time settling bit, which compares that with the tolerance, is not carried.
//
// The sum runs at a stride of instants m (10 per second by default: 10 samples at 100 Hz),
// with J the delay less one stride: J/10 products a sample. The output at each sample is the
// quartic through the five smoothed heaves around t − D, one past it (delayed_heave.h's form).
// The stride is chosen by a Monte Carlo run on the model itself (the JONSWAP 3.3 fit at
// ωp 0.63 rad/s, σn² 1e-6, 10⁶ samples, D = 30 s; the gains' own 1σ 2.31 mm, the sum taken at
// every sample 2.35 mm): through the smoothed heaves, 3.66 mm at 4 Hz, 2.34 mm at 10 and
// 20 Hz; through the sums alone, added to each sample's filtered heave, 4.24, 3.23 and 2.82 mm
// (the sums carry what cancels the filtered heave's noise, up to high frequencies).
// Memory: the gains (MaxLagSamples of T) and three rings of MaxLagSamples + 256 (two of T, one of
// 2 bytes): 20.5 kB in float for MaxLagSamples 1024 (D ≤ 10 s at 100 Hz).
#include <cmath>
#include <cstddef>

#include "heavekit/runtime/delayed_heave.h"  // DelayedOutput
#include "heavekit/runtime/heave_observer.h"

namespace heavekit::runtime {

template <class T, std::size_t MaxLagSamples = 3072>
class FixedLagSmoother final : public ObserverListener<T> {
  static constexpr std::size_t max_stride = 32, slots = 8, ring = MaxLagSamples + slots * max_stride;
  static constexpr std::size_t n = ObserverDesign::states;

 public:
  // delay_s: the instant estimated lies this far behind the newest sample; clamped to
  // [4 strides, MaxLagSamples / fs] (and heave_design_refused set) outside it.
  FixedLagSmoother(T delay_s, T sample_rate_hz, T grid_rate_hz = T(10)) noexcept {
    const double ratio = double(sample_rate_hz) / double(grid_rate_hz);
    stride_ = ratio >= 1.0 && ratio <= double(max_stride) ? std::size_t(std::lround(ratio)) : ratio > double(max_stride) ? max_stride : 1;
    const double asked = std::round(double(delay_s) * double(sample_rate_hz));
    const double lo = double(4 * stride_), hi = double(MaxLagSamples);
    clamped_ = !(asked >= lo && asked <= hi);
    delay_ = std::size_t(std::isfinite(asked) ? std::fmin(std::fmax(asked, lo), hi) : lo);
    reach_ = delay_ - stride_;
    rate_ = sample_rate_hz;
  }

  void on_design(const ObserverDesign& d) noexcept override {
    // P⁺ = P⁻ − P⁻Hᵀ H P⁻ / S; v = Φ P⁺ Cpᵀ, then v ← Φ (v − K H v): g_j = H v / S.
    double ph[n], pc[n], v[n], s = d.R;
    for (std::size_t i = 0; i < n; ++i) {
      ph[i] = 0.0;
      for (std::size_t j = 0; j < n; ++j) ph[i] += d.P_prior(i, j) * d.H(0, j);
      s += d.H(0, i) * ph[i];
    }
    double cph = 0.0, filtered_var = 0.0;
    for (std::size_t i = 0; i < n; ++i) cph += d.Cp(0, i) * ph[i];
    for (std::size_t i = 0; i < n; ++i) {
      pc[i] = -ph[i] * cph / s;
      for (std::size_t j = 0; j < n; ++j) pc[i] += d.P_prior(i, j) * d.Cp(0, j);
      filtered_var += d.Cp(0, i) * pc[i];
    }
    multiply_phi(d, pc, v);
    double reduction = 0.0;
    for (std::size_t j = 0; j < reach_; ++j) {
      double hv = 0.0;
      for (std::size_t i = 0; i < n; ++i) hv += d.H(0, i) * v[i];
      const double g = hv / s;
      gain_[j] = T(g);
      reduction += s * g * g;
      double w[n];
      for (std::size_t i = 0; i < n; ++i) w[i] = v[i] - d.K(i, 0) * hv;
      multiply_phi(d, w, v);
    }
    const bool finite = std::isfinite(reduction) && std::isfinite(filtered_var);
    if (!finite) {  // the previous gains serve
      refused_ = true;
      return;
    }
    refused_ = false;
    heave_sd_m_ = std::sqrt(std::fmax(filtered_var - reduction, 0.0));
    designed_ = true;
  }

  void on_sample(std::size_t index, T heave_m, T innovation, bool firm) noexcept override {
    const std::size_t slot = index % ring;
    heave_[slot] = heave_m;
    innovation_[slot] = std::isfinite(innovation) ? innovation : T(0);
    if (!firm) last_unfirm_ = std::max(last_unfirm_, long(index));
    if (index < recorded_) rewritten_from_ = rewritten_from_ < 0 ? long(index) : std::min(rewritten_from_, long(index));
    else recorded_ = index + 1;
  }

  // After each HeaveObserver::step, with what it returned: the heave at t − delay_s().
  DelayedOutput<T> step(const AdaptiveOutput<T>& now) noexcept {
    if (recorded_ == 0) return {T(0), heave_settling};
    const long c = long(recorded_) - 1;  // the newest sample
    status_[std::size_t(c) % ring] = (unsigned short)(now.status & keep_bits);
    if (rewritten_from_ >= 0) {  // a replay: the estimates it reaches, made again
      for (long m = newest_; m >= 0 && m > newest_ - long(slots * stride_); m -= long(stride_))
        if (m + long(reach_) >= rewritten_from_) estimate(m);
      rewritten_from_ = -1;
    }
    const long m = c - long(reach_);
    if (m >= 0 && m % long(stride_) == 0) estimate(m), newest_ = m;
    DelayedOutput<T> out = interpolate(c - long(delay_));
    if (refused_ || clamped_) out.status |= heave_design_refused;
    return out;
  }

  T delay_s() const noexcept { return T(delay_) / rate_; }
  // 1σ of the delayed estimate the model gives [m] (its steady filter's, less what the lag adds).
  double heave_sd_m() const noexcept { return heave_sd_m_; }

 private:
  static constexpr unsigned keep_bits = heave_gap | heave_bias_step | heave_calm_sea;

  static void multiply_phi(const ObserverDesign& d, const double (&x)[n], double (&y)[n]) noexcept {
    for (std::size_t i = 0; i < n; ++i) {  // Φ's lower block-triangular pattern (steady_kalman.h)
      const std::size_t last = i + 1 < n ? (i | 1u) + 1 : n, first = i + 1 < n ? 0 : n - 1;
      double s = 0.0;
      for (std::size_t j = first; j < last; ++j) s += d.Phi(i, j) * x[j];
      y[i] = s;
    }
  }

  void estimate(long m) noexcept {
    T sum = T(0);
    std::size_t start = std::size_t(m + 1) % ring;  // ν_{m+1} … ν_{m+J}, in at most two runs
    std::size_t j = 0;
    while (j < reach_) {
      const std::size_t run = std::min(reach_ - j, ring - start);
      const T* g = gain_ + j;
      const T* nu = innovation_ + start;
      for (std::size_t k = 0; k < run; ++k) sum += g[k] * nu[k];
      j += run, start = 0;
    }
    Slot& s = slot_[std::size_t(m / long(stride_)) % slots];
    s.instant = m;
    s.heave = heave_[std::size_t(m) % ring] + sum;
    unsigned status = status_[std::size_t(m) % ring];
    if (!designed_ || last_unfirm_ >= m) status |= heave_settling;
    s.status = status;
  }

  DelayedOutput<T> interpolate(long t) const noexcept {
    const long st = long(stride_);
    if (t < 3 * st || newest_ < 0) return {T(0), heave_settling};
    const long j = t / st;
    const T mu = T(t - j * st) / T(st);
    const T d[5] = {mu + T(3), mu + T(2), mu + T(1), mu, mu - T(1)};
    const T w[5] = {d[1] * d[2] * d[3] * d[4] / T(24), -d[0] * d[2] * d[3] * d[4] / T(6), d[0] * d[1] * d[3] * d[4] / T(4),
                    -d[0] * d[1] * d[2] * d[4] / T(6), d[0] * d[1] * d[2] * d[3] / T(24)};
    T heave = T(0);
    unsigned status = 0;
    for (long i = 0; i < 5; ++i) {
      const Slot& s = slot_[std::size_t(j - 3 + i) % slots];
      if (s.instant != (j - 3 + i) * st) return {T(0), heave_settling};  // not made yet, or overwritten
      heave += w[i] * s.heave;
      status |= s.status;
    }
    return {heave, status};
  }

  struct Slot {
    long instant = -1;
    T heave = T(0);  // p̂(instant | instant + J)
    unsigned status = heave_settling;
  };

  T gain_[MaxLagSamples] = {};
  T heave_[ring] = {}, innovation_[ring] = {};
  unsigned short status_[ring] = {};
  Slot slot_[slots] = {};
  std::size_t stride_ = 25, delay_ = 500, reach_ = 475, recorded_ = 0;
  long newest_ = -1, last_unfirm_ = -1, rewritten_from_ = -1;
  T rate_ = T(100);
  double heave_sd_m_ = 0.0;
  bool designed_ = false, refused_ = false, clamped_ = false;
};

}  // namespace heavekit::runtime
