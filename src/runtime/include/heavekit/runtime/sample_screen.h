#pragma once
// Screens each raw accelerometer sample before it reaches the filter:
//   non-finite  NaN or ±Inf;
//   saturated   |a_z − g| beyond the sensor's range (set saturation_m_s2 to it);
//   stuck       the same bit pattern stuck_limit_samples times in a row: a live sensor's
//               noise and the sea never repeat a value that long (a frozen bus or ADC does);
//   spike       a jump from the last accepted sample beyond
//               max(spike_limit_m_s2, spike_noise_sigmas · √2 σd), σd = √(σn² fs) the
//               per-sample noise: wave accelerations change by millimetres per second² per
//               sample, so such a jump is an impulse, not the sea. A jump that persists
//               spike_run_limit samples is a new level (a bias step, a real shock) and is
//               accepted from then on, so a level shift can never lock the filter out.
// No heap, no exceptions.
#include <cmath>
#include <cstddef>
#include <cstring>

namespace heavekit::runtime {

enum class SampleVerdict : unsigned char { ok, non_finite, saturated, stuck, spike };

template <class T>
struct ScreenOptions {
  T saturation_m_s2 = T(50);
  std::size_t stuck_limit_samples = 200;
  T spike_limit_m_s2 = T(3);
  T spike_noise_sigmas = T(10);
  std::size_t spike_run_limit = 5;
};

template <class T>
class SampleScreen {
 public:
  SampleScreen(const ScreenOptions<T>& o, T sigma2, T sample_rate_hz) noexcept
      : o_(o), spike_threshold_(std::fmax(o.spike_limit_m_s2, o.spike_noise_sigmas * std::sqrt(T(2) * sigma2 * sample_rate_hz))) {}

  void reset() noexcept {
    same_ = run_ = 0;
    have_last_ = false;
  }

  // raw: the sample as read (gravity included); u: raw − g.
  SampleVerdict check(T raw, T u) noexcept {
    if (!std::isfinite(u)) return SampleVerdict::non_finite;
    if (std::fabs(u) > o_.saturation_m_s2) return SampleVerdict::saturated;
    same_ = have_last_ && std::memcmp(&raw, &last_raw_, sizeof(T)) == 0 ? same_ + 1 : 0;
    last_raw_ = raw;
    if (same_ + 1 >= o_.stuck_limit_samples) return SampleVerdict::stuck;
    if (have_last_ && std::fabs(u - last_good_) > spike_threshold_ && run_ < o_.spike_run_limit) {
      ++run_;
      return SampleVerdict::spike;
    }
    run_ = 0;
    last_good_ = u;
    have_last_ = true;
    return SampleVerdict::ok;
  }

  T spike_threshold_m_s2() const noexcept { return spike_threshold_; }

 private:
  ScreenOptions<T> o_;
  T spike_threshold_;
  T last_raw_ = T(0), last_good_ = T(0);
  std::size_t same_ = 0, run_ = 0;
  bool have_last_ = false;
};

}  // namespace heavekit::runtime
