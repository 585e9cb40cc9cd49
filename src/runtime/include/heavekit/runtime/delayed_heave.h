#pragma once
// Delayed heave: a fixed-lag estimate of the heave at t − D, beside the real-time one, for
// D from 1 s to the compile-time maximum. A FIR Wiener smoother on the sea-state estimator's
// anti-aliased 4 Hz stream f, re-designed at each of its estimates from its own averaged
// spectrum of f: for the sea measured, not for a model of it.
//
//   p̂(t_j) = Σ_{i<M} h_i b_{j+F−s·i},   b_k = (f_k + … + f_{k−s+1}) / s,
//   F samples of reach after t_j (≤ D), P before, stride s ∈ {1, 2, 4}, M = (F + P)/s + 1 taps;
//   Σ h_i = 0 (a constant bias has no effect), written h_i = g_i − g_{i−1}: g is the
//   unconstrained Wiener solution on the differences d_i = b_i − b_{i−s} at the stride,
//   Σ_i g_i R_dd(k − i) = E[p(t_j) d_{j+F−s·k}],   solved by Levinson (Toeplitz), in double.
// The stride keeps a swell's 12 periods either side within MaxTaps (a 40 s swell needs
// 1000 taps at 4 Hz, 250 at 1 Hz); the boxcar's nulls fall on the frequencies that alias to
// zero, and the correlations at the stride's lags, taken from the 4 Hz spectrum, include
// what aliasing there is. The stride doubles only while the heave band's top stays below
// 0.6 × its Nyquist frequency.
//
// The correlations come from the one-sided PSD S_f of f (noise included), the anti-alias
// response L and the boxcar's B (their phase included, so the estimate is aligned in time):
//   R_bb(τ) = ∫ S_f |B|² cos ωτ dω,
//   E[p(t) b(t − τ)] = Re ∫ G e^{jωτ} dω,   G = −conj(L B) (S_f/|L|² − 2 σn²/π)⁺ / ω²,
// G zero outside the heave band [min(0.2, 0.35 ωp), max(3, 4.8 ωp)] rad/s (the simulator's and
// `limit`'s default band): low-frequency excess is drift, not heave. The noise floor is
// subtracted twice over (noise_margin): the periodogram's noise-only bins scatter about it.
// σn² follows core/units.h: Snn(ω) = σn² two-sided, σn²/π one-sided per rad/s.
//
// Time: f_j is taken at input sample (j + 1)·q − 1 (q the decimation). The estimates p̂_j wait
// in a ring; the output at input sample n is the quartic through the five p̂ j − 3 … j + 1
// around n − D.
// Memory grows with D by 5 bytes (float) per 0.25 s beyond the kernel's reach: float, MaxTaps
// 384: 22.4 kB for D = 30 s (MaxLag 128), 30.7 kB for D = 450 s (MaxLag 1800), of which
// 12.3 kB is the double design workspace; double: 32.2 and 47.2 kB.
//
// Bias steps: a step Δb the real-time filter detects (bias_step_detector.h) at input sample
// s₀ is removed from the stream from s₀ on, shaped by the anti-alias's own step response,
// and the estimates already made across it are made again; those whose window holds it are
// flagged heave_bias_step. What the detector's Δb misses (and a step too small to detect)
// leaves its partial sums of the kernel: millimetres to centimetres (docs/delayed_heave.md).
// Status, for the instant estimated: heave_settling (no design yet, a design on a spectrum of
// under half the estimator's window, or the window not yet filled since the start),
// heave_gap (a gap, in the real-time sense, within the window), heave_bias_step,
// heave_design_refused (a design came out non-finite: the previous one kept; or a delay
// outside [1 s, the maximum], clamped), heave_calm_sea (carried from the real-time status).
// No heap, no exceptions. A design costs O(M·N/2 + M²) flops, at each sea-state estimate
// (every 32 s); the per-sample cost is one M-tap product every q samples (bench).
#include "heavekit/runtime/numbers.h"
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>

#include "heavekit/runtime/adaptive_heave_filter.h"
#include "heavekit/runtime/toeplitz.h"

namespace heavekit::runtime {

template <class T>
struct DelayedOptions {
  T delay_s = T(30);
  T future_periods = T(12);  // the kernel's reach after the estimated instant, in peak periods (≤ D)
  T past_periods = T(12);    // and before it (shortened first to fit MaxTaps at the longest stride)
  T band_low = T(0.35), band_high = T(4.8);  // the heave band, in units of ωp (widened to 0.2–3 rad/s)
  T band_top_rad_s = T(6);                   // never above this (the anti-alias cuts at 7.5 rad/s)
  // Heave is what exceeds noise_margin × the noise floor: a periodogram's noise-only bins
  // scatter about the floor, and taken as heave they let noise ÷ ω⁴ through.
  T noise_margin = T(2);
  // Estimates from a design on a spectrum of fewer than this × the estimator's N samples
  // (its provisional ones, from 64 s at N = 2048) count as settling. The whole window: on
  // half of it (256 s at 4 Hz) the D = 5 s estimate is 17–18 mm RMS against 12 mm once the
  // window is full (constant-bias); at D ≥ 30 s the difference is 10 %. 0.5 clears the bit
  // about 290 s sooner, for that.
  T settle_window_fraction = T(1);
  std::size_t redesign_every = 4;  // sea-state estimates between designs, once settled (4: 128 s)
  // 0: a design completes in the step that asks for it. k > 0: k units of its work a step (a
  // unit: four spectrum bins' auto- or cross-correlation over half the lags, or one Levinson
  // row), the old kernel serving until the new one is done, so that no sample holds a whole
  // design (225 million instructions on a Cortex-M4F in software double; about 850 units at
  // N = 2048, 8.5 s at 100 Hz with k = 1, none over 0.4 million). The sums are those of a
  // design at once. A new estimate arriving first restarts the design on the new spectrum.
  std::size_t design_units_per_step = 0;
};

template <class T>
struct DelayedOutput {
  T heave_m = T(0);  // the heave at t − delay_s
  unsigned status = heave_settling;
};

template <class T, std::size_t MaxTaps = 384, std::size_t MaxLag = 1800>
class DelayedHeave {
  static_assert(MaxTaps >= 16 && MaxLag >= 8, "DelayedHeave: MaxTaps ≥ 16, MaxLag ≥ 8 decimated samples");

 public:
  explicit DelayedHeave(const DelayedOptions<T>& o = {}) noexcept : o_(o) { reset(); }

  // Everything back to construction, the rings too: a reset filter gives what a new one gives.
  void reset() noexcept {
    inputs_ = decimated_ = estimates_seen_ = steps_seen_ = 0;
    next_estimate_ = first_estimate_ = 0;
    f_.fill(T(0));
    estimate_.fill(T(0));
    flags_.fill(0);
    taps_ = future_ = 0;
    stride_ = 1;
    offset_ = T(0);
    refused_ = provisional_ = clamped_ = false;
    last_gap_ = last_step_ = -1;
    configured_ = false;
    stage_ = Stage::idle;
  }

  bool designing() const noexcept { return stage_ != Stage::idle; }

  // The longest delay this instantiation holds at a decimation q and input rate fs.
  static constexpr double max_delay_s(std::size_t q, double sample_rate_hz) noexcept {
    return double((MaxLag + 2) * q) / sample_rate_hz;
  }

  // After each AdaptiveHeaveFilter::step, with what it returned.
  // Filter: AdaptiveHeaveFilter or HeaveObserver (the same accessors).
  template <class Filter>
  DelayedOutput<T> step(const Filter& filter, const AdaptiveOutput<T>& now) noexcept {
    const auto& sea = filter.sea_state_estimator();
    if (!configured_) configure(sea.decimation(), filter.options().sample_rate_hz);
    const long n = long(inputs_++);
    if (now.status & heave_gap) last_gap_ = long(sea.decimated_count());  // the f it enters
    if (filter.bias_steps_detected() != steps_seen_) {
      steps_seen_ = filter.bias_steps_detected();
      remove_step(sea, filter.last_bias_step_m_s2(), filter.last_bias_step_sample());
    }
    if (sea.decimated_count() != decimated_) push(sea.last_decimated());
    bool began = false;
    if (sea.estimates() != estimates_seen_) {
      estimates_seen_ = sea.estimates();
      // Every estimate while the spectrum is young, then every redesign_every-th (the
      // kernel's sea changes slowly; a design is most of the cost).
      if (!taps_ || provisional_ || o_.redesign_every <= 1 || sea.estimates() % o_.redesign_every == 0)
        begin_design(sea, double(filter.options().sigma2)), began = true;
    }
    // Spread, the work starts a step later: the step that brought the estimate held its FFT.
    if (o_.design_units_per_step == 0) {
      if (stage_ != Stage::idle) advance_design(sea, ~std::size_t(0));
    } else if (stage_ != Stage::idle && !began) {
      advance_design(sea, o_.design_units_per_step);
    }
    DelayedOutput<T> out = interpolate(n);
    out.status |= now.status & heave_calm_sea;
    if (refused_) out.status |= heave_design_refused;
    return out;
  }

  T delay_s() const noexcept { return T(delay_samples_) / rate_; }
  std::size_t taps() const noexcept { return taps_; }

 private:
  enum : unsigned char { slot_settling = 1, slot_gap = 2, slot_step = 4 };

  void configure(std::size_t q, T rate) noexcept {
    q_ = q ? q : 1;
    rate_ = rate;
    const double wanted = double(o_.delay_s) * double(rate);
    const long requested = std::fabs(wanted) < 1e15 ? std::lround(wanted) : -1;  // NaN too
    const long lo = long(4 * q_), hi = long((MaxLag + 2) * q_);
    delay_samples_ = requested < lo ? lo : (requested > hi ? hi : requested);
    clamped_ = refused_ = delay_samples_ != requested;
    lag_ = std::size_t(delay_samples_ / long(q_)) - ahead;  // the quartic needs p̂ one instant past the target
    configured_ = true;
  }

  // A new anti-aliased sample: corrected for the bias steps seen, then every estimate the
  // kernel's reach now allows.
  void push(T value) noexcept {
    f_[decimated_ & mask] = value - offset_;
    ++decimated_;
    if (!taps_) return;
    while (next_estimate_ + future_ < decimated_) estimate(next_estimate_++);
  }

  // p̂ at decimated instant `target`, from the stream as it now stands: tap i on the mean of
  // the `stride_` samples ending stride_·i before the window's newest.
  void estimate(std::size_t target) noexcept {
    const long newest = long(decimated_) - 1, last = long(target + future_);
    const long first = last - long(stride_ * taps_) + 1;  // the oldest f the window needs
    unsigned char flags = 0;
    T sum = T(0);
    if (first < 0 || first <= newest - long(stream) || last > newest) {
      flags = slot_settling;
    } else {
      sum = window_product(std::size_t(last));
      if (last_gap_ >= first && last_gap_ <= last) flags |= slot_gap;
      if (last_step_ >= first && last_step_ <= last) flags |= slot_step;
    }
    if (provisional_) flags |= slot_settling;
    if (!std::isfinite(sum)) sum = T(0), flags |= slot_settling;
    estimate_[target % ring] = sum;
    flags_[target % ring] = flags;
  }

  // Σ h_i b_{last − s·i}, `last` the window's newest absolute index; the ring indexed by
  // mask, the stride a constant of each instance, four chains (one would wait on every add).
  T window_product(std::size_t last) const noexcept {
    switch (stride_) {
      case 1: return strided_product<1>(last);
      case 2: return strided_product<2>(last);
      default: return strided_product<4>(last);
    }
  }

  template <std::size_t S>
  T strided_product(std::size_t at) const noexcept {
    T acc[4] = {T(0), T(0), T(0), T(0)};
    auto box = [&] {
      T sum = T(0);
      for (std::size_t u = 0; u < S; ++u) sum += f_[(at - u) & mask];
      at -= S;
      return sum;
    };
    std::size_t i = 0;
    for (; i + 4 <= taps_; i += 4)
      for (std::size_t l = 0; l < 4; ++l) acc[l] += kernel_[i + l] * box();
    for (; i < taps_; ++i) acc[0] += kernel_[i] * box();
    return ((acc[0] + acc[1]) + (acc[2] + acc[3])) / T(S);
  }

  // The quartic (Lagrange) through p̂ at the decimated instants j − 3 … j + 1 around n − D
  // (j ≤ n − D < j + 1): one instant past the target, not two, so the kernel reaches 0.25 s
  // further. Its error on a wave of ω·0.25 s = 0.6 rad (2.5 rad/s) is 2·10⁻³. Measured at
  // D = 5 s on constant-bias (× the delayed limit, settled on half a window): centred,
  // j − 2 … j + 2, 1.63; this, 1.55; extrapolated from j − 4 … j, 1.67 (and 2.7 at D = 30 s:
  // the error at 3 rad/s).
  DelayedOutput<T> interpolate(long n) const noexcept {
    const long tau = n - delay_samples_ - long(q_ - 1);  // input samples after f_0's instant
    if (tau < 3 * long(q_) || !taps_) return {T(0), heave_settling};
    const long j = tau / long(q_);
    const T mu = T(tau - j * long(q_)) / T(q_);
    // All five estimates made: none ahead of the newest, none overwritten, none before the first.
    if (j + long(ahead) >= long(next_estimate_) || j - 3 + long(ring) < long(next_estimate_) || j - 3 < long(first_estimate_))
      return {T(0), heave_settling};
    T heave = T(0);
    unsigned char flags = 0;
    const T d[5] = {mu + T(3), mu + T(2), mu + T(1), mu, mu - T(1)};
    const T w[5] = {d[1] * d[2] * d[3] * d[4] / T(24), -d[0] * d[2] * d[3] * d[4] / T(6), d[0] * d[1] * d[3] * d[4] / T(4),
                    -d[0] * d[1] * d[2] * d[4] / T(6), d[0] * d[1] * d[2] * d[3] / T(24)};
    for (long i = 0; i < 5; ++i) {
      const std::size_t slot = std::size_t(j - 3 + i) % ring;
      heave += w[i] * estimate_[slot];
      flags |= flags_[slot];
    }
    unsigned status = 0;
    if (flags & slot_settling) status |= heave_settling;
    if (flags & slot_gap) status |= heave_gap;
    if (flags & slot_step) status |= heave_bias_step;
    return {heave, status};
  }

  // Δb from input sample s₀ on: out of the stream already stored (through the anti-alias's
  // step response) and of every sample to come; the estimates already made whose window
  // holds the step are made again.
  template <std::size_t N>
  void remove_step(const SeaStateEstimator<T, N>& sea, T size, T s0) noexcept {
    if (!std::isfinite(size) || !std::isfinite(s0)) return;
    const long start = std::lround(double(s0) < 0.0 ? 0.0 : double(s0));
    last_step_ = (start + 1 + long(q_) - 1) / long(q_) - 1;  // the first f taken at or after s₀
    for (long j = long(decimated_) - 1; j >= last_step_ && j > long(decimated_) - 1 - long(stream); --j)
      f_[std::size_t(j) & mask] -= size * sea.anti_alias_step(std::size_t(long(j + 1) * long(q_) - 1 - start));
    offset_ += size;
    if (!taps_) return;
    long redo = last_step_ - long(future_);
    if (redo < long(next_estimate_) - long(ring) + 8) redo = long(next_estimate_) - long(ring) + 8;
    for (long target = redo < 0 ? 0 : redo; target < long(next_estimate_); ++target) estimate(std::size_t(target));
  }

  // A design in three stages, each resumable between steps: the correlations over the
  // spectrum's bins (four a unit), the Levinson solve (a row a unit), the kernel.
  template <std::size_t N>
  void begin_design(const SeaStateEstimator<T, N>& sea, double sigma2) noexcept {
    stage_ = Stage::idle;
    const double wp = double(sea.omega_p_rad_s()), dt = double(sea.analysis_dt_s());
    if (!(wp > 0.0) || !(dt > 0.0)) return;
    const double period = 2.0 * pi / wp;
    const double hi = std::fmin(double(o_.band_top_rad_s), std::fmax(3.0, double(o_.band_high) * wp));
    const double lo = std::fmin(0.2, double(o_.band_low) * wp);
    // The reach in analysis samples, and the stride: the least of 1, 2, 4 that fits it into
    // MaxTaps, while the band's top stays below 0.6 × the strided Nyquist frequency.
    std::size_t future = std::size_t(std::lround(double(o_.future_periods) * period / dt));
    std::size_t past = std::size_t(std::lround(double(o_.past_periods) * period / dt));
    if (future > lag_) future = lag_;
    std::size_t stride = 1;
    while (stride < max_stride && (future + past) / stride + 1 > MaxTaps && hi * double(2 * stride) * dt <= 0.6 * pi) stride *= 2;
    std::size_t m = (future + past) / stride + 1;
    if (m > MaxTaps) {  // past shrinks first, to no less than the future's reach
      const std::size_t room = (MaxTaps - 1) * stride;
      past = room > 2 * future ? room - future : room / 2;
      if (future + past > room) future = room - past;
      m = (future + past) / stride + 1;
    }
    if (m < 3) return;
    for (std::size_t k = 0; k <= m; ++k) r_[k] = c_[k] = 0.0;
    d_ = {m, future, stride, dt, lo, hi, double(sea.bin_width_rad_s()), sigma2, 1, 0, 0, 0, 0, 0,
          double(sea.spectrum_window_samples()) < double(o_.settle_window_fraction) * double(N)};
    stage_ = Stage::bins;
  }

  template <std::size_t N>
  void advance_design(const SeaStateEstimator<T, N>& sea, std::size_t units) noexcept {
    for (; units && stage_ != Stage::idle; --units) {
      if (stage_ == Stage::bins) {
        // Units of half the lags each: four bins' auto-correlation, or four bins'
        // cross-correlation once four are waiting. The sums are those of a design at once.
        const bool bins_done = d_.next_bin >= N / 2;
        if (!d_.flush_bins && (d_.in_band >= lanes || (bins_done && d_.in_band)))
          d_.flush_bins = d_.in_band < lanes ? d_.in_band : lanes;  // the last ones together
        if (d_.flush_bins) {
          flush_cross(half_lags());
          continue;
        }
        if (!bins_done) {
          if (d_.lag == 0) start_bins(sea, d_.next_bin);
          correlate_lags(half_lags());
          if (d_.lag > d_.m) d_.lag = 0, d_.next_bin += lanes;
          continue;
        }
        difference();
        if (!levinson_first(r_.data(), c_.data(), fw_.data(), x_.data())) {
          refuse();
          return;
        }
        d_.row = 1;
        stage_ = Stage::levinson;
      } else if (d_.row < d_.m - 1) {
        if (!levinson_row(r_.data(), c_.data(), fw_.data(), x_.data(), d_.row++)) {
          refuse();
          return;
        }
      } else {
        finish();
      }
    }
  }

  std::size_t half_lags() const noexcept { return d_.m / 2 + 1; }

  // Lags ℓ·stride·dt. R_bb(ℓ) of the strided boxcar means b, and c(ℓ) = E[p(t) b(t − (stride ℓ − F) dt)],
  // by Chebyshev and rotation recurrences along the lags (in double: they run m steps).
  // Four bins at a time: each bin's recurrence is a dependency chain, four interleave.
  template <std::size_t N>
  void start_bins(const SeaStateEstimator<T, N>& sea, std::size_t b0) noexcept {
    const std::size_t stride = d_.stride;
    const double dt = d_.dt, lag_dt = double(stride) * dt, dw = d_.dw;
    const auto& psd = sea.acceleration_psd();
    for (std::size_t l = 0; l < lanes; ++l) {
      const std::size_t b = b0 + l;
      const double w = double(b) * dw;
      weight_[l] = 0.0, c1_[l] = prev_[l] = cur_[l] = 1.0;
      if (b >= N / 2) continue;
      // The boxcar over `stride` samples ending at the tap: B = (1/s) Σ_u e^{−jωu dt}.
      std::complex<double> box = 0.0, tap = 1.0 / double(stride);
      const std::complex<double> back = std::polar(1.0, -w * dt);
      for (std::size_t u = 0; u < stride; ++u, tap *= back) box += tap;
      weight_[l] = double(psd[b]) * dw * std::norm(box);
      c1_[l] = prev_[l] = std::cos(w * lag_dt);  // cos(−θ), then cos(0) = 1 in cur
      if (w < d_.lo || w > d_.hi) continue;
      const std::complex<double> aa = sea.anti_alias_response(w);
      const double excess = double(psd[b]) / std::norm(aa) - double(o_.noise_margin) * d_.sigma2 / pi;  // ω⁴ S_p
      if (!(excess > 0.0)) continue;
      const std::complex<double> g = -std::conj(aa * box) * excess * dw / (w * w);  // Φ_pb, one-sided
      e_[d_.in_band] = g * std::polar(1.0, -w * double(d_.future) * dt);
      rotate_[d_.in_band] = std::polar(1.0, w * lag_dt);
      ++d_.in_band;  // flushed four at a time (room for seven)
    }
  }

  void correlate_lags(std::size_t count) noexcept {
    const std::size_t end = d_.lag + count < d_.m + 1 ? d_.lag + count : d_.m + 1;
    for (std::size_t k = d_.lag; k < end; ++k) {
      double sum = 0.0;
      for (std::size_t l = 0; l < lanes; ++l) {
        sum += weight_[l] * cur_[l];
        const double next = 2.0 * c1_[l] * cur_[l] - prev_[l];
        prev_[l] = cur_[l], cur_[l] = next;
      }
      r_[k] += sum;
    }
    d_.lag = end;
  }

  // The first flush_bins waiting, in the order they came, along `count` more lags; when all
  // lags are done, the rest move up.
  void flush_cross(std::size_t count) noexcept {
    const std::size_t bins = d_.flush_bins;
    const std::size_t end = d_.flush_lag + count < d_.m + 1 ? d_.flush_lag + count : d_.m + 1;
    for (std::size_t k = d_.flush_lag; k < end; ++k) {
      double sum = 0.0;
      for (std::size_t l = 0; l < bins; ++l) sum += e_[l].real(), e_[l] *= rotate_[l];
      c_[k] += sum;
    }
    d_.flush_lag = end;
    if (end < d_.m + 1) return;
    d_.flush_lag = d_.flush_bins = 0;
    for (std::size_t l = bins; l < d_.in_band; ++l) e_[l - bins] = e_[l], rotate_[l - bins] = rotate_[l];
    d_.in_band -= bins;
  }

  // The differenced problem, in place: R_dd(k) = 2R(k) − R(k−1) − R(k+1), rhs_k = c_k − c_{k+1}.
  void difference() noexcept {
    double before = r_[1];  // R(−1) = R(1)
    for (std::size_t k = 0; k + 1 < d_.m; ++k) {
      const double here = r_[k];
      r_[k] = 2.0 * here - before - r_[k + 1];
      before = here;
      c_[k] -= c_[k + 1];
    }
    r_[0] *= 1.0 + 1e-9;  // a whisper of white noise: Levinson stays well posed on a noiseless record
  }

  void refuse() noexcept {
    refused_ = true;
    stage_ = Stage::idle;
  }

  // h = g ∗ [1, −1]: the kernel has zero sum by construction. It takes over here, at once.
  void finish() noexcept {
    stage_ = Stage::idle;
    const std::size_t m = d_.m;
    if (!all_finite(x_.data(), m - 1)) {
      refused_ = true;
      return;
    }
    kernel_[0] = T(x_[0]);
    for (std::size_t i = 1; i + 1 < m; ++i) kernel_[i] = T(x_[i] - x_[i - 1]);
    kernel_[m - 1] = T(-x_[m - 2]);
    if (!taps_) next_estimate_ = first_estimate_ = decimated_ > d_.future ? decimated_ - d_.future : 0;
    taps_ = m, future_ = d_.future, stride_ = d_.stride;
    refused_ = clamped_;  // a good design clears a refused one
    provisional_ = d_.provisional;
  }

  static constexpr std::size_t ring = MaxLag + 8, max_stride = 4, ahead = 1, lanes = 4;
  // The window spans up to max_stride·MaxTaps samples; one more MaxTaps, because a re-design
  // that shortens the reach F re-makes the estimates between the old reach and the new.
  static constexpr std::size_t stream_at_least = (max_stride + 1) * MaxTaps;
  static constexpr std::size_t stream = [] {
    std::size_t n = 1;
    while (n < stream_at_least) n *= 2;
    return n;
  }();
  static constexpr std::size_t mask = stream - 1;  // a power of two: no division per tap

  DelayedOptions<T> o_;
  bool configured_ = false, refused_ = false, provisional_ = false, clamped_ = false;  // clamped_: the delay
  std::size_t q_ = 25, lag_ = 1;
  T rate_ = T(100);
  long delay_samples_ = 100;
  std::size_t inputs_ = 0, decimated_ = 0, estimates_seen_ = 0, steps_seen_ = 0, next_estimate_ = 0;
  std::size_t first_estimate_ = 0;  // the first instant estimated: the quartic needs none before it
  std::size_t taps_ = 0, future_ = 0, stride_ = 1;
  long last_gap_ = -1, last_step_ = -1;  // decimated indices
  T offset_ = T(0);                      // the bias steps removed so far
  std::array<T, stream> f_{};
  std::array<T, MaxTaps> kernel_{};
  std::array<T, ring> estimate_{};
  std::array<unsigned char, ring> flags_{};
  // The design in progress (begin_design … finish) and its workspace.
  enum class Stage : unsigned char { idle, bins, levinson };
  struct DesignInProgress {
    std::size_t m = 0, future = 0, stride = 1;
    double dt = 0.0, lo = 0.0, hi = 0.0, dw = 0.0, sigma2 = 0.0;
    std::size_t next_bin = 1, row = 0, in_band = 0;  // in_band: lanes filled for the cross-correlation
    std::size_t lag = 0, flush_lag = 0;  // the next lag of the four bins in hand, of the flush in hand
    std::size_t flush_bins = 0;          // the bins of the flush in hand (0: none)
    bool provisional = false;
  };
  Stage stage_ = Stage::idle;
  DesignInProgress d_;
  std::complex<double> e_[2 * lanes] = {}, rotate_[2 * lanes] = {};
  double weight_[lanes] = {}, c1_[lanes] = {}, prev_[lanes] = {}, cur_[lanes] = {};
  std::array<double, MaxTaps + 1> r_{}, c_{};
  std::array<double, MaxTaps> fw_{}, x_{};
};

}  // namespace heavekit::runtime
