#pragma once
// Online sea-state estimate (paper Sec. 2.4): dominant heave frequency ωp and amplitude Ap
// from the vertical acceleration alone.
//
//   a_z − g ─► 4th-order Butterworth anti-alias ─► decimate to analysis_rate_hz ─► window of N
//   every update_every decimated samples: Hann window, FFT, one-sided acceleration PSD S_a(ω),
//   exponentially averaged over spectrum_time_constant_s; heave PSD S_η = (S_a − σn²/π)⁺ / ω⁴
//   above omega_min_rad_s (the accelerometer's white-noise floor removed first);
//   ωp: the highest heave-spectrum peak (or the lowest significant one: PeakChoice), refined by a parabola through log S_η at the three
//       bins around it; a peak away from the tracked one takes over only when its band
//       energy exceeds the tracked one's by `hysteresis` (bimodal seas do not flip);
//   Ap: √(2 m0) with m0 the heave-spectrum moment over [band_low, band_high]·ωp (eq. 13 in
//       the frequency domain), or eq. (14) as printed, √(2/N Σ a_j²/ωp⁴), if chosen;
//   calm sea (Ap below calm_amplitude_m): hold the last good state (or the defaults);
//   both estimates are low-passed with estimate_time_constant_s, as the paper does.
#include "heavekit/runtime/numbers.h"
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>

#include "heavekit/runtime/fft.h"

namespace heavekit::runtime {

enum SeaStateStatus : unsigned {
  sea_state_ok = 0,
  sea_state_settling = 1u << 0,  // not enough spectra averaged yet: defaults in use
  sea_state_calm = 1u << 1,      // no clear heave: holding the last good state
};

enum class AmplitudeMethod : unsigned char { band_moment, printed_eq14 };

// Which peak is ωp. highest: the paper's. lowest_significant: the lowest-frequency local
// peak below 0.7 × the highest, with a valley under half its height between them, whose
// band energy is at least significant_fraction of the highest's; a filter tuned
// to it errs little on the faster system (the error of these filters falls above ωp), while
// one tuned to the faster system meets the slower where its error is largest (docs/limit.md).
enum class PeakChoice : unsigned char { highest, lowest_significant };

template <class T>
struct SeaStateOptions {
  T sample_rate_hz = T(100);
  T analysis_rate_hz = T(4);
  std::size_t update_every = 128;  // decimated samples between spectra (32 s at 4 Hz)
  T omega_min_rad_s = T(0.13);    // low-frequency floor of the peak search: Tp 48 s, below the default grid (45 s)
  T omega_max_rad_s = T(4.0);
  T sigma2 = T(0);                // accelerometer σn², removed from S_a before ÷ ω⁴
  T spectrum_time_constant_s = T(600);
  T estimate_time_constant_s = T(60);
  T band_low = T(0.5), band_high = T(3.0);  // Ap band, in units of ωp
  T hysteresis = T(1.5);
  PeakChoice peak_choice = PeakChoice::highest;
  T significant_fraction = T(0.3);
  T peak_smoothing = T(0.06);  // relative half-width of the spectral smoothing window
  T calm_amplitude_m = T(0.05);
  int settling_spectra = 6;
  // A changed sea (sea_changed below) averages its new spectra with weight change_alpha,
  // and its estimates are published unsmoothed.
  T change_ratio = T(1.6), change_frequency_shift = T(0.15), change_alpha = T(0.5);
  T default_omega_p_rad_s = T(0.63);
  T default_amplitude_m = T(1);
  AmplitudeMethod amplitude_method = AmplitudeMethod::band_moment;
  // 0: an update runs within the sample that completes its window. k > 0: k stages of it a
  // sample (the packing and bit reversal, each FFT pass, the spectra, the estimate: 13 at
  // N = 2048), the estimate published when the last is done, so that no sample holds a whole
  // update (0.7 million instructions on a Cortex-M4F at N = 2048 otherwise).
  std::size_t update_stages_per_sample = 0;
};

template <class T, std::size_t N = 2048>
class SeaStateEstimator {
 public:
  explicit SeaStateEstimator(const SeaStateOptions<T>& o = {}) noexcept : o_(o) { reset(); }

  void reset() noexcept {
    decimation_ = std::size_t(std::lround(o_.sample_rate_hz / o_.analysis_rate_hz));
    if (decimation_ < 1) decimation_ = 1;
    dt_ = T(decimation_) / o_.sample_rate_hz;
    design_anti_alias();
    window_power_ = T(0);
    for (std::size_t i = 0; i < N; ++i) {
      window_[i] = T(0.5) - T(0.5) * std::cos(T(2) * T(pi) * T(i) / T(N));
      window_power_ += window_[i] * window_[i];
    }
    for (std::size_t k = 0; k < N / 2; ++k) {
      cos_[k] = std::cos(T(2) * T(pi) * T(k) / T(N));
      sin_[k] = std::sin(T(2) * T(pi) * T(k) / T(N));
    }
    for (auto& s : aa_state_) s = {T(0), T(0)};
    buffer_.fill(T(0));
    spectrum_.fill(T(0));
    count_ = phase_ = since_update_ = 0;
    stage_ = Stage::idle;
    spectra_ = 0;
    omega_p_ = o_.default_omega_p_rad_s;
    amplitude_ = o_.default_amplitude_m;
    tracked_ = T(0);
    status_ = sea_state_settling;
    have_good_ = false;
    estimates_ = window_samples_ = 0;
  }

  // One raw sample (gravity removed). True when a new estimate was published with this sample.
  bool add(T acceleration) noexcept {
    const T y = anti_alias(acceleration, aa_state_);
    bool published = stage_ != Stage::idle && advance(o_.update_stages_per_sample);
    if (++phase_ < decimation_) return published;
    phase_ = 0;
    buffer_[count_ % N] = y;
    ++count_;
    std::size_t length = 0;
    if (count_ < N) {
      // A first sea state long before the full window: the window so far, from N/8 and at
      // every doubling (64, 128, 256 s at 4 Hz), Hann-windowed over its own length.
      if (count_ >= N / 8 && (count_ & (count_ - 1)) == 0) length = count_;
    } else if (++since_update_ >= o_.update_every) {
      since_update_ = 0;
      length = N;
    }
    if (!length) return published;
    if (stage_ != Stage::idle) published = advance(all_stages) || published;  // one unfinished: at once
    begin_update(length);
    if (o_.update_stages_per_sample == 0) published = advance(all_stages) || published;
    return published;
  }
  bool updating() const noexcept { return stage_ != Stage::idle; }

  T omega_p_rad_s() const noexcept { return omega_p_; }
  T amplitude_m() const noexcept { return amplitude_; }
  unsigned status() const noexcept { return status_; }
  T bin_width_rad_s() const noexcept { return T(2) * T(pi) / (T(N) * dt_); }
  // Estimates published since reset, provisional ones included (0: the defaults are in use).
  std::size_t estimates() const noexcept { return estimates_; }

  // For what runs on the same stream (delayed_heave.h): the anti-aliased samples at the
  // analysis rate, the averaged spectrum they give, and the anti-alias filter's response.
  std::size_t decimated_count() const noexcept { return count_; }
  // The samples behind the latest spectrum: below N for the provisional ones.
  std::size_t spectrum_window_samples() const noexcept { return window_samples_; }
  T last_decimated() const noexcept { return count_ ? buffer_[(count_ - 1) % N] : T(0); }
  std::size_t decimation() const noexcept { return decimation_; }
  T analysis_dt_s() const noexcept { return dt_; }
  // One-sided acceleration PSD per rad/s at bins k·bin_width_rad_s(), k < N/2, noise included.
  const std::array<T, N / 2>& acceleration_psd() const noexcept { return spectrum_; }
  // The anti-alias cascade's frequency response at ω [rad/s] (the input rate's z = e^{jω/fs}).
  std::complex<double> anti_alias_response(double omega_rad_s) const noexcept {
    const std::complex<double> z = std::polar(1.0, -omega_rad_s / double(o_.sample_rate_hz));  // z⁻¹
    std::complex<double> h = 1.0;
    for (const Biquad& c : aa_)
      h *= (double(c.b0) + double(c.b1) * z + double(c.b2) * z * z) / (1.0 + double(c.a1) * z + double(c.a2) * z * z);
    return h;
  }
  // The cascade's unit-step response `samples` input samples after the step (1 at 0 lag).
  T anti_alias_step(std::size_t samples) const noexcept {
    std::array<T, 2> state[2]{};
    T y = T(0);
    for (std::size_t n = 0; n <= samples; ++n) y = anti_alias(T(1), state);
    return y;
  }

 private:
  struct Biquad {
    T b0, b1, b2, a1, a2;
  };

  void design_anti_alias() noexcept {
    // Butterworth 4th order at 0.3 × the analysis rate, bilinear with prewarping.
    const T fc = T(0.3) * o_.analysis_rate_hz, K = std::tan(T(pi) * fc / o_.sample_rate_hz);
    const T q[2] = {T(0.54119610014619698), T(1.3065629648763766)};  // 1/(2 cos(π/8)), 1/(2 cos(3π/8))
    for (int s = 0; s < 2; ++s) {
      const T norm = T(1) / (T(1) + K / q[s] + K * K);
      aa_[s] = {K * K * norm, T(2) * K * K * norm, K * K * norm, T(2) * (K * K - T(1)) * norm,
                (T(1) - K / q[s] + K * K) * norm};
    }
  }

  T anti_alias(T y, std::array<T, 2> (&state)[2]) const noexcept {
    for (int s = 0; s < 2; ++s) {  // direct form II transposed biquads
      const Biquad& c = aa_[s];
      const T out = c.b0 * y + state[s][0];
      state[s][0] = c.b1 * y - c.a1 * out + state[s][1];
      state[s][1] = c.b2 * y - c.a2 * out;
      y = out;
    }
    return y;
  }

  T heave_psd(std::size_t k) const noexcept { return heave_[k]; }

  void compute_heave_psd() noexcept {
    const T dw = bin_width_rad_s(), lowest = lowest_heave_rad_s();
    for (std::size_t k = 0; k < N / 2; ++k) {
      const T w = T(k) * dw;
      const T excess = spectrum_[k] - o_.sigma2 / T(pi);
      heave_[k] = (w < lowest || !(excess > T(0))) ? T(0) : excess / (w * w * w * w);
    }
  }

  // Triangular average of S_η over ±smoothing·ω: a proportional window, as wide in
  // relative terms for a 4 s sea as for a 20 s swell.
  T smoothed_psd(std::size_t k) const noexcept {
    const std::size_t half = std::size_t(o_.peak_smoothing * T(k)) + 1;
    T sum = T(0), weights = T(0);
    for (std::size_t j = k > half ? k - half : 1; j <= k + half && j < N / 2; ++j) {
      const T weight = T(half + 1) - std::fabs(T(j) - T(k));
      sum += weight * heave_psd(j);
      weights += weight;
    }
    return sum / weights;
  }

  T band_energy(T center) const noexcept {
    const T dw = bin_width_rad_s();
    T m0 = T(0);
    for (std::size_t k = 1; k < N / 2; ++k) {
      const T w = T(k) * dw;
      if (w >= T(0.75) * center && w <= T(1.33) * center) m0 += heave_psd(k) * dw;
    }
    return m0;
  }

  // length < N: a provisional spectrum of the first `length` samples (mean removed, zero
  // padded), which the first full window replaces; it publishes a settling estimate.
  static constexpr std::size_t all_stages = ~std::size_t(0);
  // The lowest frequency that counts as heave: omega_min_rad_s, and never within three of the
  // latest window's own resolution bins (2π/(L·dt), L the samples it holds) of zero. There
  // sit the Hann window's leakage of the bias and its drift, which ÷ ω⁴ would make the
  // highest peak. A full window of 2048 at 4 Hz puts that at 0.037 rad/s, under the floor;
  // the first provisional one (64 s) at 0.29 rad/s, and a 256-sample window (a short
  // record's) there too. Without it a 5 s sea's provisional estimates took that leakage for
  // a swell: 1.2 m RMS over its first 300 s.
  T lowest_heave_rad_s() const noexcept {
    const std::size_t length = window_samples_ ? window_samples_ : N;
    return std::fmax(o_.omega_min_rad_s, T(3) * T(2) * T(pi) / (T(length) * dt_));
  }
  enum class Stage : unsigned char { idle, pack, passes, spectra, estimate };

  // The window is taken at once (the ring moves on); the rest in stages (advance).
  void begin_update(std::size_t length) noexcept {
    // Hann-windowed periodogram → one-sided acceleration PSD per rad/s, averaged.
    window_samples_ = length;
    T power_sum = window_power_;
    if (length < N) {
      T mean = T(0);
      for (std::size_t i = 0; i < length; ++i) mean += buffer_[i] / T(length);
      power_sum = T(0);
      for (std::size_t i = 0; i < N; ++i) {
        const T w = i < length ? T(0.5) - T(0.5) * std::cos(T(2) * T(pi) * T(i) / T(length)) : T(0);
        windowed_[i] = i < length ? w * (buffer_[i] - mean) : T(0);
        power_sum += w * w;
      }
    } else {
      for (std::size_t i = 0; i < N; ++i) windowed_[i] = window_[i] * buffer_[(count_ + i) % N];
      if (spectra_ == 0) tracked_ = T(0);  // the provisional peaks do not hold the first full spectrum
    }
    pending_length_ = length;
    pending_power_sum_ = power_sum;
    stage_ = Stage::pack;
  }

  bool advance(std::size_t stages) noexcept {
    for (; stages && stage_ != Stage::idle; --stages) {
      switch (stage_) {
        case Stage::pack:
          real_fft_pack(windowed_, fft_);
          bit_reverse(fft_);
          pass_length_ = 2;
          stage_ = Stage::passes;
          break;
        case Stage::passes:
          fft_pass(fft_, pass_length_);
          pass_length_ <<= 1;
          if (pass_length_ > N / 2) stage_ = Stage::spectra;
          break;
        case Stage::spectra:
          real_fft_power_of(fft_, cos_, sin_, power_);
          average_spectra(pending_length_, pending_power_sum_);
          stage_ = Stage::estimate;
          break;
        case Stage::estimate:
          stage_ = Stage::idle;
          estimate(pending_length_);
          return true;
        case Stage::idle: break;
      }
    }
    return false;
  }

  void average_spectra(std::size_t length, T power_sum) noexcept {
    T alpha = spectra_ == 0 ? T(1) : std::fmin(T(1), T(o_.update_every) * dt_ / o_.spectrum_time_constant_s);
    const T scale = dt_ / (T(pi) * power_sum);
    changed_ = spectra_ > 0 && length == N && sea_changed(scale);
    if (changed_) alpha = std::fmax(alpha, o_.change_alpha);
    for (std::size_t k = 0; k < N / 2; ++k) {
      const T p = scale * power_[k];
      spectrum_[k] += alpha * (p - spectrum_[k]);
    }
    if (length == N) ++spectra_;
    compute_heave_psd();
  }

  void estimate(std::size_t length) noexcept {
    // The highest maximum of the heave spectrum within the search band.
    const T dw = bin_width_rad_s(), lowest = lowest_heave_rad_s();
    std::size_t best = 0;
    for (std::size_t k = 2; k + 1 < N / 2; ++k) {
      const T w = T(k) * dw;
      if (w < lowest || w > o_.omega_max_rad_s) continue;
      if (smoothed_psd(k) > (best ? smoothed_psd(best) : T(0))) best = k;
    }
    if (best < 2) return hold_calm();
    if (o_.peak_choice == PeakChoice::lowest_significant) {
      const T highest_energy = band_energy(T(best) * dw);
      // A distinct system: below 0.7 × the highest peak, with a valley under half its height between.
      for (std::size_t k = 2; T(k) < T(0.7) * T(best); ++k) {
        if (T(k) * dw < lowest) continue;
        const T here = smoothed_psd(k);
        if (!(here > T(0) && here >= smoothed_psd(k - 1) && here >= smoothed_psd(k + 1))) continue;
        T valley = here;
        for (std::size_t j = k + 1; j < best; ++j) valley = std::fmin(valley, smoothed_psd(j));
        if (valley < T(0.5) * here && band_energy(T(k) * dw) >= o_.significant_fraction * highest_energy) {
          best = k;
          break;
        }
      }
    }
    const T best_energy = band_energy(T(best) * dw);
    T peak = refined_peak(best);
    // Hysteresis: stay with the tracked peak unless the new one is clearly more energetic.
    if (tracked_ > T(0) && std::fabs(peak - tracked_) > T(0.2) * tracked_ &&
        best_energy < o_.hysteresis * band_energy(tracked_))
      peak = refine_near(tracked_);
    tracked_ = peak;

    T amplitude;
    if (o_.amplitude_method == AmplitudeMethod::printed_eq14) {
      T sum = T(0);  // eq. (14): Ap = √(2/N Σ a_j² / ωp⁴)
      for (std::size_t i = 0; i < N; ++i) sum += buffer_[i] * buffer_[i];
      amplitude = std::sqrt(T(2) * sum / T(N)) / (peak * peak);
    } else {
      T m0 = T(0);
      for (std::size_t k = 1; k < N / 2; ++k) {
        const T w = T(k) * dw;
        if (w >= o_.band_low * peak && w <= o_.band_high * peak) m0 += heave_psd(k) * dw;
      }
      amplitude = std::sqrt(T(2) * m0);
    }
    if (!(amplitude >= o_.calm_amplitude_m) || !std::isfinite(peak)) return hold_calm();

    ++estimates_;
    if (spectra_ < o_.settling_spectra) {
      status_ = sea_state_settling;
      if (length < N && estimates_ > 1) {
        // A provisional window's m0 varies by a third with the wave groups: each doubling
        // is averaged with the one before (m0 as a variance), not followed.
        omega_p_ += T(0.5) * (peak - omega_p_);
        amplitude_ = std::sqrt(T(0.5) * (amplitude_ * amplitude_ + amplitude * amplitude));
        return;
      }
      omega_p_ = peak;  // follow the raw estimate until settled, then smooth
      amplitude_ = amplitude;
      return;
    }
    const T beta = have_good_ && !changed_ ? std::fmin(T(1), T(o_.update_every) * dt_ / o_.estimate_time_constant_s) : T(1);
    omega_p_ += beta * (peak - omega_p_);
    amplitude_ += beta * (amplitude - amplitude_);
    have_good_ = true;
    status_ = sea_state_ok;
  }

  // Has the sea changed? The newest periodogram's heave variance m0 and mean frequency
  // m1/m0 over the search band against the average's: a ratio beyond change_ratio in m0,
  // or a shift beyond change_frequency_shift in m1/m0 (a single periodogram's m0 over the
  // band is good to about ±15 %: well inside those).
  bool sea_changed(T scale) const noexcept {
    const T dw = bin_width_rad_s();
    T m0_new = T(0), m1_new = T(0), m0_avg = T(0), m1_avg = T(0);
    const T lowest = lowest_heave_rad_s();
    for (std::size_t k = 1; k < N / 2; ++k) {
      const T w = T(k) * dw;
      if (w < lowest || w > o_.omega_max_rad_s) continue;
      const T w4 = w * w * w * w, noise = o_.sigma2 / T(pi);
      const T now = std::fmax(scale * power_[k] - noise, T(0)) / w4, avg = std::fmax(spectrum_[k] - noise, T(0)) / w4;
      m0_new += now, m1_new += now * w, m0_avg += avg, m1_avg += avg * w;
    }
    if (!(m0_new > T(0)) || !(m0_avg > T(0))) return false;
    const T ratio = m0_new / m0_avg, shift = (m1_new / m0_new) / (m1_avg / m0_avg);
    return ratio > o_.change_ratio || ratio < T(1) / o_.change_ratio || std::fabs(shift - T(1)) > o_.change_frequency_shift;
  }

  // The peak between bins: a parabola through log S at bins k − 1, k, k + 1.
  T refined_peak(std::size_t k) const noexcept {
    const T dw = bin_width_rad_s();
    const T l0 = std::log(smoothed_psd(k - 1) + T(1e-30)), l1 = std::log(smoothed_psd(k) + T(1e-30)),
            l2 = std::log(smoothed_psd(k + 1) + T(1e-30));
    const T curvature = l0 - T(2) * l1 + l2;
    T peak = T(k) * dw;
    if (curvature < T(0)) peak += dw * std::fmax(T(-0.5), std::fmin(T(0.5), T(0.5) * (l0 - l2) / curvature));
    return peak;
  }

  // The highest smoothed bin within ±3 bins of `center`, refined.
  T refine_near(T center) const noexcept {
    std::size_t k = std::size_t(std::lround(center / bin_width_rad_s()));
    for (std::size_t j = k > 3 ? k - 3 : 1; j <= k + 3 && j + 1 < N / 2; ++j)
      if (smoothed_psd(j) > smoothed_psd(k)) k = j;
    if (k < 2 || k + 1 >= N / 2) return center;
    return refined_peak(k);
  }

  void hold_calm() noexcept {
    // After settling_spectra spectra a calm sea is an answer, not a transient: calm only.
    status_ = sea_state_calm | (have_good_ || spectra_ >= o_.settling_spectra ? 0u : sea_state_settling);
  }

  SeaStateOptions<T> o_;
  std::size_t decimation_ = 1, count_ = 0, phase_ = 0, since_update_ = 0;
  int spectra_ = 0;
  T dt_ = T(0.25);
  Biquad aa_[2]{};
  std::array<T, 2> aa_state_[2]{};
  std::array<T, N> buffer_{}, window_{};
  std::array<T, N / 2> heave_{};
  T window_power_ = T(1);
  Stage stage_ = Stage::idle;  // an update in progress (update_stages_per_sample > 0)
  std::size_t pending_length_ = 0, pass_length_ = 2;
  T pending_power_sum_ = T(1);
  std::array<T, N> windowed_{};
  std::array<std::complex<T>, N / 2> fft_{};
  std::array<T, N / 2> cos_{}, sin_{}, power_{};
  std::array<T, N / 2> spectrum_{};
  T omega_p_ = T(0), amplitude_ = T(0), tracked_ = T(0);
  unsigned status_ = sea_state_settling;
  bool have_good_ = false, changed_ = false;
  std::size_t estimates_ = 0, window_samples_ = 0;
};

}  // namespace heavekit::runtime
