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
//   both estimates are low-passed with estimate_time_constant_s, as the paper does;
//   before the first full window, provisional estimates from the window so far; after each
//   full one, the newest half window is tested for a changed sea, which is then followed
//   from the newest samples (recent_fraction).
#include "heavekit/runtime/numbers.h"
#include <algorithm>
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
  // A changed sea (compare() below, on each full window) averages its new spectra with
  // weight change_alpha, and its estimates are published unsmoothed.
  T change_ratio = T(1.6), change_frequency_shift = T(0.15), change_alpha = T(0.5);
  // A sea that changes within minutes: a full window lags it by half its length (256 s at
  // N = 2048). So each full update also takes the periodogram of the newest recent_fraction
  // of the window (256 s). Its heave m0 and mean frequency against the average's vary with
  // the wave groups, by a log-RMS of 0.2-0.5 in m0 (more for a long swell: fewer waves in
  // the window), so the test learns that scale itself, over recent_learn_checks checks at
  // least, and declares a change beyond recent_sigmas of it (floored by recent_floor_m0 and
  // recent_floor_frequency). The estimator then follows the newest samples: every update is
  // such a recent window, averaged with weight change_alpha, until a full window holds only
  // what came after the last change declared (recent_fraction 0: off).
  T recent_fraction = T(0.5);
  // A steady sea's largest over 60 hours (5-20 s seas, 30 records of 2 h): m0 +3.5 / −3.3 of
  // the learnt scale, mean frequency +4.5 / −2.8 (a wave group's high-frequency tail moves
  // it up more than down): each threshold is about one scale above those.
  T recent_sigmas = T(4.5), recent_sigmas_frequency_up = T(5.5), recent_sigmas_frequency_down = T(4);
  T recent_floor_m0 = T(0.2), recent_floor_frequency = T(0.03);  // log-RMS floors
  std::size_t recent_learn_checks = 16;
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
    following_left_ = change_test_held_ = 0;
    recent_checks_ = 0;
    recent_m0_var_ = recent_frequency_var_ = T(0);
    update_kind_ = UpdateKind::full;
    restart_average_ = false;
    changes_followed_ = window_end_ = 0;
  }

  // One raw sample (gravity removed). True when a new estimate was published with this sample.
  bool add(T acceleration) noexcept {
    const T y = anti_alias(acceleration, aa_state_);
    bool published = stage_ != Stage::idle && advance(o_.update_stages_per_sample);
    if (++phase_ < decimation_) return published;
    phase_ = 0;
    buffer_[count_ % N] = y;
    ++count_;
    if (change_test_held_ > 0) --change_test_held_;
    std::size_t length = 0;
    UpdateKind kind = UpdateKind::full;
    if (count_ < N) {
      // A first sea state long before the full window: the window so far, from N/8 and at
      // every doubling (64, 128, 256 s at 4 Hz), Hann-windowed over its own length.
      if (count_ >= N / 8 && (count_ & (count_ - 1)) == 0) length = count_, kind = UpdateKind::provisional;
    } else if (++since_update_ >= o_.update_every) {
      since_update_ = 0;
      length = N;
      if (following_left_ > 0) {
        length = recent_samples(), kind = UpdateKind::following;
        following_left_ = following_left_ > o_.update_every ? following_left_ - o_.update_every : 0;
        if (following_left_ == 0) restart_average_ = true;  // the next full window holds only the new sea
      }
    }
    if (!length) return published;
    while (stage_ != Stage::idle) published = advance(all_stages) || published;  // one unfinished: at once
    begin_update(length, kind);
    if (o_.update_stages_per_sample == 0)
      while (stage_ != Stage::idle) published = advance(all_stages) || published;
    return published;
  }
  bool updating() const noexcept { return stage_ != Stage::idle; }

  T omega_p_rad_s() const noexcept { return omega_p_; }
  T amplitude_m() const noexcept { return amplitude_; }
  unsigned status() const noexcept { return status_; }
  T bin_width_rad_s() const noexcept { return T(2) * T(pi) / (T(N) * dt_); }
  // Estimates published since reset, provisional ones included (0: the defaults are in use).
  std::size_t estimates() const noexcept { return estimates_; }
  // Changes followed since reset (recent_fraction above), and whether one is being followed.
  std::size_t changes_followed() const noexcept { return changes_followed_; }
  bool following_change() const noexcept { return following_left_ > 0; }
  // A bias step was detected: for one full window its leakage is in every periodogram, and
  // no change of the sea is declared from the recent windows (the full window's test stays).
  void note_bias_step() noexcept { change_test_held_ = N; }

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
  T lowest_heave_rad_s() const noexcept { return lowest_heave_rad_s(window_samples_ ? window_samples_ : N); }
  T lowest_heave_rad_s(std::size_t length) const noexcept {
    return std::fmax(o_.omega_min_rad_s, T(3) * T(2) * T(pi) / (T(length) * dt_));
  }
  enum class Stage : unsigned char { idle, pack, passes, spectra, estimate };
  // provisional: the first samples, before the first full window. full: the whole ring.
  // recent_check: the newest recent_samples(), compared with the average after a full update,
  // published only when the sea has changed. following: such a window while following a change.
  enum class UpdateKind : unsigned char { provisional, full, recent_check, following };

  std::size_t recent_samples() const noexcept {
    return std::size_t(std::fmax(T(16), std::fmin(T(N), std::round(o_.recent_fraction * T(N)))));
  }
  bool recent_enabled() const noexcept { return o_.recent_fraction > T(0); }

  // The window is taken at once (the ring moves on); the rest in stages (advance).
  void begin_update(std::size_t length, UpdateKind kind) noexcept {
    // Hann-windowed periodogram → one-sided acceleration PSD per rad/s, averaged.
    update_kind_ = kind;
    if (kind != UpdateKind::recent_check) window_samples_ = length, window_end_ = count_;
    T power_sum = window_power_;
    if (length < N) {
      // The newest `length` samples (a provisional window: all there are); a recent check's,
      // of the full window just taken (staged, the ring may have moved on by a sample since).
      const std::size_t first = window_end_ - length;
      T mean = T(0);
      for (std::size_t i = 0; i < length; ++i) mean += buffer_[(first + i) % N] / T(length);
      power_sum = T(0);
      // A length that divides N (N/8, N/4, N/2: a power of two) reads its Hann window from the
      // full one's table, bit for bit what cos() gives: 1024 cos() in the sample otherwise,
      // 0.11 M instructions on an M7 every 32 s for the recent window's check.
      const std::size_t stride = N % length == 0 ? N / length : 0;
      for (std::size_t i = 0; i < N; ++i) {
        const T w = i >= length ? T(0)
                    : stride    ? window_[i * stride]
                                : T(0.5) - T(0.5) * std::cos(T(2) * T(pi) * T(i) / T(length));
        windowed_[i] = i < length ? w * (buffer_[(first + i) % N] - mean) : T(0);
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
          if (update_kind_ == UpdateKind::recent_check) {
            if (!recent_changed(pending_power_sum_)) {
              stage_ = Stage::idle;  // nothing published, nothing changed
              break;
            }
            window_samples_ = pending_length_;
          }
          average_spectra(pending_length_, pending_power_sum_);
          stage_ = Stage::estimate;
          break;
        case Stage::estimate: {
          stage_ = Stage::idle;
          estimate(pending_length_);
          // A full update is followed by the recent window's check, in stages of its own.
          if (update_kind_ == UpdateKind::full && recent_enabled() && spectra_ > 0 && change_test_held_ == 0)
            begin_update(recent_samples(), UpdateKind::recent_check);
          return true;
        }
        case Stage::idle: break;
      }
    }
    return false;
  }

  void average_spectra(std::size_t length, T power_sum) noexcept {
    T alpha = spectra_ == 0 ? T(1) : std::fmin(T(1), T(o_.update_every) * dt_ / o_.spectrum_time_constant_s);
    const T scale = dt_ / (T(pi) * power_sum);
    changed_ = spectra_ > 0 && length == N && compare(scale, length).beyond(o_.change_ratio, o_.change_frequency_shift);
    if (changed_) alpha = std::fmax(alpha, o_.change_alpha);
    switch (update_kind_) {
      case UpdateKind::recent_check:  // the sea has changed: the newest window replaces the average
        alpha = T(1);
        changed_ = true;
        following_left_ = N;
        ++changes_followed_;
        break;
      case UpdateKind::following:  // following a change: the newest window, averaged
        alpha = std::fmax(alpha, o_.change_alpha);
        changed_ = true;
        break;
      case UpdateKind::full:
        if (restart_average_) alpha = T(1), changed_ = true;
        restart_average_ = false;
        break;
      case UpdateKind::provisional: break;
    }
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
    if (length < N) peak = provisional_peak(peak);
    // Hysteresis: stay with the tracked peak unless the new one is clearly more energetic,
    // and only where the new spectrum still has a peak there. A 64-s window's peak is a
    // shoulder of the 128-s window's on a 16-s swell: held, it kept ωp 22 % high until the
    // 256-s window (one of the 40 power-on cells of docs/transients.md past 180 s to spec).
    if (tracked_ > T(0) && std::fabs(peak - tracked_) > T(0.2) * tracked_ &&
        best_energy < o_.hysteresis * band_energy(tracked_)) {
      const std::size_t near = highest_near(tracked_);
      if (is_local_peak(near)) peak = refined_peak(near);
    }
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

  // The newest periodogram's heave variance m0 and mean frequency m1/m0 over the search band
  // against the average's. The sea has changed when the m0 ratio is beyond change_ratio, or
  // the frequency shift beyond change_frequency_shift (a single full periodogram's m0 over
  // the band is good to about ±15 %: well inside those).
  struct SpectrumChange {
    T m0_ratio = T(1), frequency_ratio = T(1);
    bool valid = false;
    bool beyond(T ratio_limit, T shift_limit) const noexcept {
      return valid && (m0_ratio > ratio_limit || m0_ratio < T(1) / ratio_limit || std::fabs(frequency_ratio - T(1)) > shift_limit);
    }
  };
  SpectrumChange compare(T scale, std::size_t length) const noexcept {
    const T dw = bin_width_rad_s();
    T m0_new = T(0), m1_new = T(0), m0_avg = T(0), m1_avg = T(0);
    const T lowest = lowest_heave_rad_s(length);  // of the window compared
    for (std::size_t k = 1; k < N / 2; ++k) {
      const T w = T(k) * dw;
      if (w < lowest || w > o_.omega_max_rad_s) continue;
      const T w4 = w * w * w * w, noise = o_.sigma2 / T(pi);
      const T now = std::fmax(scale * power_[k] - noise, T(0)) / w4, avg = std::fmax(spectrum_[k] - noise, T(0)) / w4;
      m0_new += now, m1_new += now * w, m0_avg += avg, m1_avg += avg * w;
    }
    SpectrumChange c;
    if (!(m0_new > T(0)) || !(m0_avg > T(0))) return c;
    c.m0_ratio = m0_new / m0_avg, c.frequency_ratio = (m1_new / m0_new) / (m1_avg / m0_avg), c.valid = true;
    return c;
  }

  // The recent window (its own Hann power sum) against the average: beyond recent_sigmas of
  // the scale learnt so far. Each check that declares nothing teaches the scale, clipped at
  // 3 of it (so that a change building up does not raise its own yardstick).
  bool recent_changed(T power_sum) noexcept {
    const SpectrumChange c = compare(dt_ / (T(pi) * power_sum), recent_samples());
    if (!c.valid) return false;
    const T lm = std::log(c.m0_ratio), lf = std::log(c.frequency_ratio);
    const T sm = std::fmax(std::sqrt(recent_m0_var_), o_.recent_floor_m0), sf = std::fmax(std::sqrt(recent_frequency_var_), o_.recent_floor_frequency);
    const bool learnt = recent_checks_ >= o_.recent_learn_checks;
    if (learnt && (std::fabs(lm) > o_.recent_sigmas * sm || lf > o_.recent_sigmas_frequency_up * sf ||
                   -lf > o_.recent_sigmas_frequency_down * sf))
      return true;
    const T a = T(1) / T(std::min<std::size_t>(recent_checks_ + 1, 4 * o_.recent_learn_checks));
    const T m2 = recent_checks_ ? std::fmin(lm * lm, T(9) * sm * sm) : lm * lm, f2 = recent_checks_ ? std::fmin(lf * lf, T(9) * sf * sf) : lf * lf;
    recent_m0_var_ += a * (m2 - recent_m0_var_);
    recent_frequency_var_ += a * (f2 - recent_frequency_var_);
    ++recent_checks_;
    return false;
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

  // A short window's highest bin scatters by ±15 % (a 256-s window of an 8-s sea read 0.66 for
  // 0.785 rad/s): its periodogram has a few degrees of freedom a bin. The spectrum's centroid
  // over [0.8, 1.25]× the peak averages a dozen bins. A JONSWAP spectrum's centroid there is
  // 1.017-1.027 ωp for γ 1-7, so ÷ 1.02; twice, the band re-centred on the first answer.
  T provisional_peak(T peak) const noexcept {
    const T dw = bin_width_rad_s();
    for (int pass = 0; pass < 2; ++pass) {
      T m0 = T(0), m1 = T(0);
      for (std::size_t k = 1; k < N / 2; ++k) {
        const T w = T(k) * dw;
        if (w >= T(0.8) * peak && w <= T(1.25) * peak) m0 += heave_psd(k), m1 += heave_psd(k) * w;
      }
      if (!(m0 > T(0))) break;
      peak = m1 / m0 / T(1.02);
    }
    return peak;
  }

  // The highest smoothed bin within ±3 bins of `center`.
  std::size_t highest_near(T center) const noexcept {
    std::size_t k = std::size_t(std::lround(center / bin_width_rad_s()));
    for (std::size_t j = k > 3 ? k - 3 : 1; j <= k + 3 && j + 1 < N / 2; ++j)
      if (smoothed_psd(j) > smoothed_psd(k)) k = j;
    return k;
  }
  // Whether bin k is a local maximum, not the edge of a slope towards another peak.
  bool is_local_peak(std::size_t k) const noexcept {
    return k >= 2 && k + 1 < N / 2 && smoothed_psd(k) >= smoothed_psd(k - 1) && smoothed_psd(k) >= smoothed_psd(k + 1);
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
  std::size_t following_left_ = 0, changes_followed_ = 0;  // decimated samples left following a change
  std::size_t recent_checks_ = 0, change_test_held_ = 0;
  T recent_m0_var_ = T(0), recent_frequency_var_ = T(0);  // the recent test's learnt log-scales
  UpdateKind update_kind_ = UpdateKind::full;
  bool restart_average_ = false;
  std::size_t window_end_ = 0;  // count_ when the latest window other than a recent check was taken
};

}  // namespace heavekit::runtime
