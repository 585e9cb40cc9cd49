#pragma once
// A bias step in a steady Kalman filter's own innovations, for the observer family
// (heave_observer.h): a generalized likelihood ratio test on quarter-second block means.
// It finds what the acceleration alone (bias_step_detector.h) cannot see under a sea.
// Allocation-free and noexcept; the signature is computed in double at each design.
#include <cmath>
#include <cstddef>

#include "heavekit/runtime/bias_step_detector.h"
#include "heavekit/runtime/observer_design.h"

namespace heavekit::runtime {

struct InnovationStepOptions {
  double sigmas = 5.0;           // |z| beyond this many of its scale declares a step
  double gate = 2.0;             // no test while the last 8 s of innovations exceed this × the last 120 s
  double learn_s = 30.0;         // after a (re)start, the scale is learnt this long first
  double scale_time_constant_s = 60.0;
  double min_step_m_s2 = 0.003;  // nothing smaller is declared
  double windows_s[3] = {6.0, 10.0, 16.0};  // a step this long ago is tested for
  // The gate and the scale's floor read the last 8 s of innovations less the best fit of a
  // step's signature to them (at any lag held), not their mean square: a model that misses
  // the sea (a JONSWAP shape, small_step_watch.h) leaves a step's own signature above twice
  // the innovations' level before the test finds it (a 1 mg step closed the gate at 4σ, measured).
  bool gate_on_residual = false;
  // With it, the innovations' own mean square still closes the gate beyond this × the last
  // 120 s: a calm sea that became a storm within 10 s read as a 1 mg step 4 s in (measured),
  // where a 1 mg step under Hs 4 m raises it some 4× by the time it is found.
  double raw_gate = 8.0;
  // With it too, a step is declared only when the likeliest step confirm_s before had its
  // time within confirm_s and its size within a third (confirmed()): the first seconds of a
  // calm sea that became a storm within 10 s projected onto a step as well as a step does,
  // its estimates wandering (−0.016 m/s² at 4.3 s, −0.005 at 8.5 s within 1.5 s, measured).
  double confirm_s = 1.0;
};

template <class T>
class InnovationStepTest {
 public:
  static constexpr std::size_t SignatureBlocks = 64;  // up to 16 s at 100 Hz
  using Signature = double[SignatureBlocks];

  // The steady filter's innovations for a unit step of the measurement from rest, as block
  // means: 1600 samples of the filter at 100 Hz, the most of what configure() costs, so a
  // design made in the background (heave_observer.h) computes it there.
  static void step_signature(const ObserverDesign& d, double sample_rate_hz, Signature& gb) noexcept {
    constexpr std::size_t n = ObserverDesign::states;
    const std::size_t block = block_samples(sample_rate_hz);
    double x[n] = {}, next[n];
    for (std::size_t m = 0; m < SignatureBlocks; ++m) {
      double sum = 0.0;
      for (std::size_t j = 0; j < block; ++j) {
        double nu = 1.0;
        for (std::size_t i = 0; i < n; ++i) {
          double s = 0.0;
          for (std::size_t k = 0; k < n; ++k) s += d.Phi(i, k) * x[k];
          next[i] = s;
        }
        for (std::size_t i = 0; i < n; ++i) nu -= d.H(0, i) * next[i];
        for (std::size_t i = 0; i < n; ++i) x[i] = next[i] + d.K(i, 0) * nu;
        sum += nu;
      }
      gb[m] = sum / double(block);
    }
  }

  void configure(const ObserverDesign& d, double sample_rate_hz, const InnovationStepOptions& o) noexcept {
    Signature gb;
    step_signature(d, sample_rate_hz, gb);
    configure(gb, sample_rate_hz, o);
  }
  void configure(const Signature& gb, double sample_rate_hz, const InnovationStepOptions& o) noexcept {
    o_ = o;
    sample_rate_hz_ = sample_rate_hz;
    block_samples_ = block_samples(sample_rate_hz_);
    for (std::size_t w = 0; w < StepWindows; ++w)
      step_windows_[w] = std::size_t(std::fmin(double(SignatureBlocks), std::round(o.windows_s[w] * sample_rate_hz_ / double(block_samples_))));
    for (std::size_t m = 0; m < SignatureBlocks; ++m) gb_[m] = gb[m];
    for (std::size_t w = 0; w < StepWindows; ++w) {
      gb2_[w] = 0.0;
      for (std::size_t m = 0; m < step_windows_[w]; ++m) gb2_[w] += gb_[m] * gb_[m];
      if (!(gb2_[w] > 0.0)) gb2_[w] = 1.0;
      z_tests_[w] = 0;
      z_var_[w] = 0.0;
    }
    blocks_ = blocks_total_ = 0;
    short_var_ = long_var_ = 0.0;
    restart();
  }

  std::size_t blocks_held() const noexcept { return blocks_; }
  std::size_t block_samples() const noexcept { return block_samples_; }
  static constexpr std::size_t longest_lag_blocks() noexcept { return BlockRing < SignatureBlocks ? BlockRing : SignatureBlocks; }

  // After a gap, a time-varying stretch or a correction: the blocks start again.
  void restart() noexcept {
    blocks_ = block_fill_ = 0;
    block_sum_ = 0.0;
  }

  // A bias step in the filter's own innovations (a generalized likelihood ratio test, Willsky
  // & Jones 1976). A step Δb at sample k₀ adds Δb g_j to the innovation j samples later, g
  // the steady filter's innovations for a unit step from rest (step_signature): at first the
  // sea states take the step for a wave (g falls from 1 to 0.1 within 0.5 s), then the wave
  // they predict does not come and g grows again (0.3 at 10 s, 1 at 20 s on a 10-s sea): the
  // information is in seconds to tens of seconds, not in the first second. So the test runs
  // on innovations averaged over blocks of a quarter second, for a step at the start of the
  // last M blocks, M in windows_s (6, 10 and 16 s):
  //     z_M = Σ_{m<M} ḡ_m ν̄_{now−M+1+m},   Δb = z_M / Σ ḡ²,
  // declared when |z_M| passes sigmas × its scale: the RMS of z_M itself (the
  // innovations are coloured where the model misses the sea), floored by (Σ ḡ²)^½ × the
  // block innovations' RMS over the last 8 s (a sea that grows raises it at once). It finds
  // what the acceleration alone cannot: a 1 mg step under a 4 m sea, in some 10–15 s.
  // One innovation of the steady filter (NaN, as advance returns while time-varying: restart).
  BiasStepDetection<T> add(T innovation) noexcept {
    BiasStepDetection<T> found;
    if (!std::isfinite(innovation)) {  // time-varying: not the steady signature
      restart();
      return found;
    }
    block_sum_ += double(innovation);
    if (++block_fill_ < block_samples_) return found;
    const double mean = block_sum_ / double(block_fill_);
    block_sum_ = 0.0;
    block_fill_ = 0;
    block_ring_[blocks_total_ % BlockRing] = mean;
    ++blocks_total_;
    ++blocks_;
    const double a_short = 1.0 / 32.0, a_long = 1.0 / 480.0;  // 8 s and 120 s of blocks
    short_var_ = blocks_ > 1 ? short_var_ + a_short * (mean * mean - short_var_) : mean * mean;
    long_var_ = long_var_ > 0.0 ? long_var_ + a_long * (mean * mean - long_var_) : mean * mean;
    // The model misses the sea (it is changing, or growing): the innovations say so, and no
    // step can be told from that. No test while their last 8 s exceed twice the last 120 s
    // (without it, sea-state-change raised two false steps and a 3-m error, measured).
    // gate_on_residual: no test while the last 8 s less the likeliest step's fit exceed twice
    // the last 120 s, or their own mean square raw_gate times; the fit is computed only
    // where a window would declare (every block it cost 80 ns a sample on the host, measured).
    if (short_var_ > (o_.gate_on_residual ? o_.raw_gate : o_.gate) * long_var_) return close_gate();
    double residual = -1.0;  // gate_on_residual: short_residual(), once computed
    for (std::size_t w = 0; w < StepWindows; ++w) {
      const std::size_t M = step_windows_[w];
      if (blocks_ < M) continue;
      double z = 0.0;
      for (std::size_t m = 0; m < M; ++m) z += gb_[m] * block_ring_[(blocks_total_ - M + m) % BlockRing];
      const double sigmas = o_.sigmas;
      const bool learnt = double(z_tests_[w]) * double(block_samples_) >= o_.learn_s * sample_rate_hz_;
      double scale = std::fmax(z_var_[w], gb2_[w] * (o_.gate_on_residual ? std::fmax(residual, 0.0) : short_var_));
      if (learnt && z * z > sigmas * sigmas * scale && o_.gate_on_residual && residual < 0.0) {
        residual = blocks_ >= ShortBlocks ? short_residual() : short_var_;
        if (residual > o_.gate * long_var_) return close_gate();
        scale = std::fmax(z_var_[w], gb2_[w] * residual);
      }
      if (learnt && z * z > sigmas * sigmas * scale) {
        const BestStep best = best_step(M, z, gb2_[w], 0);
        const double size = best.z / best.g2;
        // gate_on_residual: the same step (its time within confirm_s, its size within a
        // third) must have been the likeliest confirm_s before; see the option.
        if (std::fabs(size) >= o_.min_step_m_s2 && (!o_.gate_on_residual || confirmed(best, size))) {
          found.detected = true;
          found.size_m_s2 = T(size);
          found.samples_since_step = T(double(best.lag * block_samples_));
          found.size_sd_m_s2 = T(std::sqrt(scale / gb2_[w]) / std::sqrt(best.g2));
          return found;
        }
      }
      const double a = 1.0 / (o_.scale_time_constant_s * sample_rate_hz_ / double(block_samples_));
      // Clipped at 3σ: a step building up must not raise its own yardstick (unclipped, the
      // scale doubled in the 4 s a 1 mg step took to reach 4.6σ, measured).
      const double z2 = z_tests_[w] == 0 ? z * z : std::fmin(z * z, 9.0 * scale);
      z_var_[w] = z_tests_[w] == 0 ? z2 : z_var_[w] + std::fmax(a, 1.0 / double(z_tests_[w] + 1)) * (z2 - z_var_[w]);
      ++z_tests_[w];
    }
    return found;
  }

 private:
  static constexpr std::size_t BlockRing = 64, StepWindows = 3, ShortBlocks = 32;

  struct BestStep {
    std::size_t lag;
    double z, g2;
  };
  // The step's time: the lag (in blocks, a quarter of the shortest window up to all that are
  // held) whose likelihood ratio z_L² / Σ_{m<L} ḡ² is largest; its size z_L / Σ ḡ². (Taken at
  // the window's lag, a step 1.3 s later read twice its size, measured.) From (M, z, g2) when
  // no lag is held. back: as the blocks stood that many blocks ago.
  BestStep best_step(std::size_t M, double z, double g2_M, std::size_t back) const noexcept {
    BestStep best{M, z, g2_M};
    double best_ratio = -1.0;
    const std::size_t held = blocks_ - back, newest = blocks_total_ - back;
    for (std::size_t lag = step_windows_[0] / 4; lag <= held && lag + back <= BlockRing && lag <= SignatureBlocks; ++lag) {
      double zl = 0.0, g2 = 0.0;
      for (std::size_t m = 0; m < lag; ++m) zl += gb_[m] * block_ring_[(newest - lag + m) % BlockRing], g2 += gb_[m] * gb_[m];
      if (g2 > 0.0 && zl * zl / g2 > best_ratio) best_ratio = zl * zl / g2, best = {lag, zl, g2};
    }
    return best;
  }

  // The likeliest step confirm_s ago had this one's time (within confirm_s) and size (within
  // a third): a step's estimate holds still as blocks come in, a growing sea's wanders.
  bool confirmed(const BestStep& now, double size) const noexcept {
    const std::size_t back = std::size_t(std::lround(o_.confirm_s * sample_rate_hz_ / double(block_samples_)));
    if (back == 0) return true;
    if (blocks_ <= back + step_windows_[0] / 4) return false;
    const BestStep then = best_step(0, 0.0, 1.0, back);
    if (!(then.g2 > 0.0)) return false;
    const double step_now = double(blocks_total_) - double(now.lag), step_then = double(blocks_total_ - back) - double(then.lag);
    return std::fabs(step_now - step_then) <= double(back) && std::fabs(size - then.z / then.g2) <= std::fabs(size) / 3.0;
  }

  BiasStepDetection<T> close_gate() noexcept {
    for (std::size_t w = 0; w < StepWindows; ++w) z_tests_[w] = 0;  // and its scale is learnt again after
    return {};
  }

  // The last ShortBlocks block means' mean square less the best fit of a step's signature at
  // lag L (the step L blocks ago; L = 0: no step), the least over L.
  double short_residual() const noexcept {
    double energy = 0.0;
    for (std::size_t m = 0; m < ShortBlocks; ++m) {
      const double v = block_ring_[(blocks_total_ - ShortBlocks + m) % BlockRing];
      energy += v * v;
    }
    double best = energy;
    const std::size_t longest = blocks_ < BlockRing ? blocks_ : BlockRing;
    for (std::size_t lag = 1; lag <= longest && lag <= SignatureBlocks; ++lag) {
      double zg = 0.0, g2 = 0.0;
      const std::size_t first = lag < ShortBlocks ? ShortBlocks - lag : 0;  // the window's first block after the step
      for (std::size_t m = first; m < ShortBlocks; ++m) {
        const double g = gb_[lag + m - ShortBlocks];
        zg += g * block_ring_[(blocks_total_ - ShortBlocks + m) % BlockRing], g2 += g * g;
      }
      if (g2 > 0.0) best = std::fmin(best, energy - zg * zg / g2);
    }
    return std::fmax(best, 0.0) / double(ShortBlocks);
  }
  static std::size_t block_samples(double sample_rate_hz) noexcept { return std::size_t(std::fmax(1.0, std::round(0.25 * sample_rate_hz))); }
  InnovationStepOptions o_;
  double sample_rate_hz_ = 100.0;
  double gb_[SignatureBlocks] = {}, gb2_[StepWindows] = {}, z_var_[StepWindows] = {};
  double block_ring_[BlockRing] = {};
  std::size_t step_windows_[StepWindows] = {}, z_tests_[StepWindows] = {};
  std::size_t block_samples_ = 25, block_fill_ = 0, blocks_ = 0, blocks_total_ = 0;
  double block_sum_ = 0.0, short_var_ = 0.0, long_var_ = 0.0;
};

}  // namespace heavekit::runtime
