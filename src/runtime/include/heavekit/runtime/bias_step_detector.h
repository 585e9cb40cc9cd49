#pragma once
// A bias step in the acceleration alone: its size and its time.
//
// Over a second or two the wave's acceleration is smooth (its period is seconds), a bias
// step is not. The acceleration is averaged into blocks at block_rate_hz; at every block a
// cubic is fitted by least squares to the half_window_s before a split point and another
// to the half_window_s after it, and each is extrapolated to the split:
//     J = p_right(t_split) − p_left(t_split)
// estimates the jump there (a fixed 2L-tap FIR on the block means). The white noise's share
// of J is known from σn²; the wave's (the quartic and higher terms the cubics miss) is
// tracked as the RMS of J, and as the fits' own residual RMS so that a sea that grows
// within a minute raises the threshold with it. A step is declared when |J| passes
// threshold_sigmas of that scale; its time is J's peak (a parabola through the three
// blocks around it), its size J there. The detector then subtracts the step from its own
// input and window, so it does not see it twice. Allocation-free and noexcept.
#include <cmath>
#include <cstddef>

namespace heavekit::runtime {

template <class T>
struct BiasStepOptions {
  bool enabled = true;
  T block_rate_hz = T(20);
  T half_window_s = T(1.0);
  T learn_s = T(30);              // after (re)start, J's wave scale is learnt this long before any detection
  T threshold_sigmas = T(7);      // |J| beyond this many σ of its noise-and-wave scale
  T residual_factor = T(4);       // the fits' residual RMS times this is a floor of J's wave scale
  T scale_time_constant_s = T(60);
  T min_step_m_s2 = T(0.003);     // nothing smaller is declared (below it the filter's own drift handling serves)
};

template <class T>
struct BiasStepDetection {
  bool detected = false;
  T size_m_s2 = T(0);
  T samples_since_step = T(0);  // how long ago the step happened [samples]
  T size_sd_m_s2 = T(0);        // 1σ of the size
};

template <class T, std::size_t MaxHalf = 32>
class BiasStepDetector {
 public:
  void configure(const BiasStepOptions<T>& o, T sample_rate_hz, T sigma2) noexcept {
    o_ = o;
    block_ = std::size_t(std::lround(sample_rate_hz / o.block_rate_hz));
    if (block_ < 1) block_ = 1;
    const T block_rate = sample_rate_hz / T(block_);
    half_ = std::size_t(std::lround(o.half_window_s * block_rate));
    if (half_ < 6) half_ = 6;
    if (half_ > MaxHalf) half_ = MaxHalf;
    // Extrapolation weights of a cubic least-squares fit to `half_` points at times
    // t_j = j + 0.5 (in blocks, from the split), evaluated at t = 0; the left side mirrors.
    double g[4][4] = {}, e[4] = {1, 0, 0, 0};
    for (std::size_t j = 0; j < half_; ++j) {
      const double t = double(j) + 0.5, p[4] = {1, t, t * t, t * t * t};
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) g[a][b] += p[a] * p[b];
    }
    solve4(g, e);  // e = G⁻¹ e₀
    double sum_w2 = 0.0;
    for (std::size_t j = 0; j < half_; ++j) {
      const double t = double(j) + 0.5;
      weight_[j] = T(e[0] + e[1] * t + e[2] * t * t + e[3] * t * t * t);
      sum_w2 += double(weight_[j]) * double(weight_[j]);
    }
    // Var(J) from white noise: two sides, block means of σn²·fs/block per sample.
    block_noise_ms_ = T(double(sigma2) * double(sample_rate_hz) / double(block_));
    noise_sd_ = T(std::sqrt(2.0 * sum_w2 * double(block_noise_ms_)));
    scale_alpha_ = T(1) / (o.scale_time_constant_s * block_rate);
    learn_blocks_ = std::size_t(o.learn_s * block_rate);
    reset();
  }

  void reset() noexcept {
    filled_ = head_ = phase_ = learned_ = 0;
    sum_ = T(0);
    offset_ = T(0);
    wave_ms_ = T(0);
    in_event_ = false;
    since_peak_ = 0;
    samples_ = 0;
    for (T& x : ring_) x = T(0);
  }

  // Forget the window (after rejected samples: a gap's substitute is no measurement).
  void restart_window() noexcept {
    filled_ = phase_ = 0;
    sum_ = T(0);
    in_event_ = false;
  }

  BiasStepDetection<T> add(T u) noexcept {
    BiasStepDetection<T> d;
    ++samples_;
    if (!o_.enabled) return d;
    sum_ += u - offset_;
    if (++phase_ < block_) return d;
    ring_[head_] = ring_[head_ + 2 * half_] = sum_ / T(block_);  // twice: the window is contiguous
    head_ = (head_ + 1) % (2 * half_);
    phase_ = 0;
    sum_ = T(0);
    if (filled_ < 2 * half_) ++filled_;
    if (filled_ < 2 * half_) return d;

    const T j = jump();
    T scale = std::sqrt(noise_sd_ * noise_sd_ + wave_ms_);
    // The fits' residual only ever raises the threshold: computed when J passes it without.
    if (std::fabs(j) > o_.threshold_sigmas * scale) {
      const T floor = o_.residual_factor * o_.residual_factor * residual_ms();
      scale = std::sqrt(noise_sd_ * noise_sd_ + std::fmax(wave_ms_, floor));
    }
    const T threshold = std::fmax(o_.threshold_sigmas * scale, o_.min_step_m_s2);
    last_jump_ = j, last_threshold_ = threshold;
    if (learned_ < learn_blocks_) {  // a running mean first, then the exponential one
      ++learned_;
      wave_ms_ += (j * j - wave_ms_) / T(learned_);
    } else if (!in_event_) {
      if (std::fabs(j) > threshold) {
        in_event_ = true;
        peak_ = j, before_peak_ = previous_j_, after_peak_ = j, since_peak_ = 0, peak_scale_ = scale;
      } else {
        wave_ms_ += scale_alpha_ * (j * j - wave_ms_);
      }
    } else if (std::fabs(j) > std::fabs(peak_) && j * peak_ > T(0)) {
      before_peak_ = previous_j_, peak_ = j, since_peak_ = 0, after_peak_ = j;
    } else {
      if (since_peak_ == 0) after_peak_ = j;
      ++since_peak_;
      if (since_peak_ >= half_ / 2 || std::fabs(j) < T(0.5) * std::fabs(peak_)) d = declare();
    }
    previous_j_ = j;
    return d;
  }

  T noise_sd_m_s2() const noexcept { return noise_sd_; }
  T last_jump_m_s2() const noexcept { return last_jump_; }         // J at the latest block
  T last_threshold_m_s2() const noexcept { return last_threshold_; }
  T wave_sd_m_s2() const noexcept { return std::sqrt(wave_ms_); }

 private:
  T at(std::size_t i) const noexcept { return ring_[head_ + i]; }  // oldest first

  // J at the split between the window's halves.
  T jump() const noexcept {
    T left = T(0), right = T(0);
    for (std::size_t j = 0; j < half_; ++j) {
      right += weight_[j] * at(half_ + j);
      left += weight_[j] * at(half_ - 1 - j);
    }
    return right - left;
  }

  // The wave's mean-square residual about the cubic fits, estimated by the fourth difference
  // (which a cubic annuls) on each side: Var(Δ⁴x) = 70 Var(x) for white residuals; the
  // block noise's share taken off.
  T residual_ms() const noexcept {
    T r = T(0);
    std::size_t n = 0;
    for (std::size_t side = 0; side < 2; ++side)
      for (std::size_t j = side * half_; j + 4 < (side + 1) * half_; ++j, ++n) {
        const T d4 = at(j) - T(4) * at(j + 1) + T(6) * at(j + 2) - T(4) * at(j + 3) + at(j + 4);
        r += d4 * d4;
      }
    return n ? std::fmax(T(0), r / (T(70) * T(n)) - block_noise_ms_) : T(0);
  }

  BiasStepDetection<T> declare() noexcept {
    in_event_ = false;
    BiasStepDetection<T> d;
    // The peak's position between blocks: a parabola through |J| at the three blocks.
    const T l = std::fabs(before_peak_), c = std::fabs(peak_), r = std::fabs(after_peak_);
    const T curvature = l - T(2) * c + r;
    T offset = curvature < T(0) ? T(0.5) * (l - r) / curvature : T(0);
    offset = std::fmax(T(-0.5), std::fmin(T(0.5), offset));
    if (std::fabs(peak_) < o_.min_step_m_s2) return d;
    d.detected = true;
    d.size_m_s2 = peak_;
    d.size_sd_m_s2 = peak_scale_;
    // The split of the peak's window lay half_ blocks back from its newest block, which is
    // since_peak_ blocks before now (declared as a block ends).
    d.samples_since_step = (T(half_ + since_peak_) - offset) * T(block_);
    // Forget the step: from now on, and in the window after the split.
    offset_ += peak_;
    const std::size_t after = half_ + since_peak_ < 2 * half_ ? half_ + since_peak_ : 2 * half_;
    for (std::size_t i = 2 * half_ - after; i < 2 * half_; ++i) {
      const std::size_t slot = (head_ + i) % (2 * half_);
      ring_[slot] -= peak_;
      ring_[slot + 2 * half_] -= peak_;
    }
    return d;
  }

  static void solve4(double (&g)[4][4], double (&b)[4]) noexcept {  // Gauss–Jordan, symmetric positive definite
    for (int k = 0; k < 4; ++k) {
      const double p = g[k][k];
      for (int j = 0; j < 4; ++j) g[k][j] /= p;
      b[k] /= p;
      for (int i = 0; i < 4; ++i) {
        if (i == k) continue;
        const double f = g[i][k];
        for (int j = 0; j < 4; ++j) g[i][j] -= f * g[k][j];
        b[i] -= f * b[k];
      }
    }
  }

  BiasStepOptions<T> o_;
  std::size_t learned_ = 0, learn_blocks_ = 600;
  std::size_t block_ = 10, half_ = 16, filled_ = 0, head_ = 0, phase_ = 0, since_peak_ = 0, samples_ = 0;
  T ring_[4 * MaxHalf] = {};  // the 2·half_ block means, stored twice (at i and i + 2·half_)
  T weight_[MaxHalf] = {};
  T sum_ = T(0), offset_ = T(0), noise_sd_ = T(0), wave_ms_ = T(0), scale_alpha_ = T(0.01);
  T peak_ = T(0), before_peak_ = T(0), after_peak_ = T(0), previous_j_ = T(0), peak_scale_ = T(0);
  T last_jump_ = T(0), last_threshold_ = T(0), block_noise_ms_ = T(0);
  bool in_event_ = false;
};

}  // namespace heavekit::runtime
