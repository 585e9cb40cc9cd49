#pragma once
// The adaptive heave filter of Fig. 4: one call per acceleration sample (earth frame,
// gravity included, as in eq. 2) returns heave, heave rate and a status word.
//
//   a_z ─► − g ─► sample check ─┬─► sea-state estimator ─► table lookup ─► coefficients
//                               └─────────────────────────► discrete filter ─► heave
//
// Bad samples (sample_screen.h: NaN, ±Inf, saturated, stuck, spikes) are rejected: the input is
// replaced by the filter's own low-pass estimate (bias plus residual gravity) plus a fading
// harmonic prediction at ωp (coasting_input), so the estimate coasts through a gap as a wave
// instead of integrating a held or zero acceleration; each is counted, and
// more than gap_limit_samples in a row raise `heave_gap` until good samples return. A new
// sea-state estimate re-designs the filter through the tables; a design that yields invalid
// coefficients is refused and the previous one kept. From power-on the output blends from a
// Kalman estimate on the default sea's model to the filter's own (power_on_estimate.h), while
// the transient correction learns what the filter missed. No heap, no exceptions.
#include "heavekit/runtime/numbers.h"
#include <cmath>
#include <cstddef>

#include "heavekit/runtime/bias_step_detector.h"
#include "heavekit/runtime/design_table.h"
#include "heavekit/runtime/discrete_filter.h"
#include "heavekit/runtime/power_on_bank.h"
#include "heavekit/runtime/retune_map.h"
#include "heavekit/runtime/sample_screen.h"
#include "heavekit/runtime/sea_state_estimator.h"
#include "heavekit/runtime/small_step_watch.h"
#include "heavekit/runtime/transient_correction.h"

namespace heavekit::runtime {

enum HeaveStatus : unsigned {
  heave_ok = 0,
  heave_settling = 1u << 0,         // sea state still settling, or the filter within its settling time
  heave_calm_sea = 1u << 1,         // no clear heave: the last good sea state is held
  heave_out_of_table = 1u << 2,     // the sea state lies outside the tables: clamped to their edge
  heave_sample_rejected = 1u << 3,  // this sample was rejected: NaN, infinite, saturated, stuck or a spike
  heave_gap = 1u << 4,              // more than gap_limit_samples rejected in a row
  heave_design_refused = 1u << 5,   // the last looked-up design was invalid (the previous one is kept), or
                                    // a variant the table lacks was asked for (the nearest one is run)
  heave_sensor_stuck = 1u << 6,     // the sensor repeats one value (stuck_limit_samples or more)
  heave_spike = 1u << 7,            // this sample was a spike (a jump beyond the spike threshold)
  heave_saturated = 1u << 8,        // this sample was beyond the saturation limit
  heave_recovering = 1u << 9,       // within recovery_cycles/ωc after a run of rejected samples:
                                    // the estimate carries the gap's velocity error, decaying
  heave_drift = 1u << 10,           // the estimate carries a slow excursion no sea has (below):
                                    // a bias step, or what a gap or a start left behind
  heave_redesigning = 1u << 11,     // a new design is warming up in the shadow filter (below)
  heave_bias_step = 1u << 12,       // a bias step was detected and its correction is being refined
};

// How a new design takes over. retune maps the running filter's states (bumpless at ωp,
// DiscreteHeaveFilter::retune). shadow starts a second filter from that mapping, runs it
// beside the first for warm_up_time_constants slowest time constants 1/σ of the new design
// (its transient decays unseen), then fades over to it: for designs whose states mean
// different things (the higher order's neighbouring table points can be different local
// optima; retuned on a broadband sea they leave metre-sized transients, measured).
// automatic: shadow for the higher order; for the others retune, but shadow once the sea has
// jumped (jumped() below) after settling: a retune maps the states for a sine at ωp only, and on
// a broadband sea that has just moved its ωp by 20 % it left the pole-zero family 0.4-1 m for a
// minute (a calm sea growing to Hs 8 m; a 20 s swell's first estimates; measured).
enum class Redesign : unsigned char { automatic, retune, shadow };

template <class T>
struct AdaptiveOptions {
  T sample_rate_hz = T(100);
  T gravity_m_s2 = T(9.80665);    // nominal g, subtracted before filtering
  T saturation_m_s2 = T(50);      // |a_z − g| beyond this is rejected (set it to the sensor's range)
  std::size_t stuck_limit_samples = 200;  // this many identical samples in a row: stuck
  T spike_limit_m_s2 = T(3);      // a jump beyond max(this, 10 √2 σd) from the last good sample: a spike
  std::size_t gap_limit_samples = 100;
  std::size_t recovery_min_samples = 10;  // a rejected run this long starts a recovery period
  T recovery_cycles = T(16);              // its length, in units of 1/ωc
  T coast_fade_periods = T(2);            // a gap's predicted wave fades over this many periods
  // The drift monitor: the heave estimate low-passed twice at ωc/2, where a sea has no
  // content (ωc ≪ ωp) but the filter's answer to a bias step or a velocity error lives.
  // Beyond max(drift_limit_m, drift_limit_fraction · Ap) it raises heave_drift.
  T drift_limit_m = T(0.1);
  T drift_limit_fraction = T(0.05);
  FilterFamily family = FilterFamily::pole_zero;  // higher_order needs the table view's higher_order table
  bool spectral = false;          // the family's spectral variant (tables' spectral_* columns); a table
                                  // without them gives the (31) design and raises heave_design_refused
  T sigma2 = T(1e-4);             // the IMU's σn² [(m/s²)²·s], a table axis
  T settling_cycles = T(16);      // the filter counts as settling for settling_cycles/ωc after (re)start
  // Re-design only when ωp or Ap has moved by more than this fraction since the last design.
  T redesign_tolerance = T(0.01);
  bool bumpless = true;           // map the states across a re-design
  // ... for the estimated sea (retune_map.h); false: for a sine at ωp (DiscreteHeaveFilter::retune).
  bool sea_retune_map = true;
  Redesign redesign = Redesign::automatic;
  T warm_up_time_constants = T(5);  // shadow: warm-up length in slowest time constants of the new design
  T warm_up_max_s = T(600);
  T fade_s = T(4);                  // shadow: the output fades from the old filter to the new over this
  // A sea that jumps (ωp by more than jump_fraction or Ap by twice that, from the design in
  // use or the one warming up) gets a short warm-up, and abandons a warm-up for a design it has left.
  T jump_fraction = T(0.1);
  T jump_warm_up_time_constants = T(1.5);
  // A family that warms up (the higher order) retunes at once instead, through the sea map, on
  // a jump whose new estimate agrees with the output's own heave: its RMS over the last minute
  // within a factor jump_retune_agreement of Ap/√2 either way (0: never). A warm-up lags a
  // changing sea: on sea-state-change each new design waited out one while the estimate moved
  // from 0.78 to 0.54 rad/s, its error 0.52 m at 2150 s against pole-zero's 0.26 m; retuned,
  // 0.36 m (the largest now comes before the estimator sees the change). And a start's: on an
  // 11 s sea the 256-s window's estimate moved ωp 0.70 → 0.66 and Ap 0.78 → 1.26 m, and the
  // warm-up kept the first, 22 % high, design 60 s more, at 0.13 m (time to spec 298 s;
  // retuned, 19 s). A jump the output disagrees with is an estimate behind its sea: a calm sea
  // growing to Hs 8 m in a minute first read Ap 0.22 m under 2 m of heave, and that retune
  // peaked at 4.7 m (measured); it warms up as before.
  T jump_retune_agreement = T(2);
  // A re-design whose map would start a transient (retune_map.h, retune_transient_rms) over
  // retune_transient_fraction × the sea's RMS (Ap/√2) in its first minute warms up in the
  // shadow instead of retuning at once, as long as that prediction says (to warm_up_max_s):
  // until its RMS over a minute is below that. 0: never.
  T retune_transient_fraction = T(0.25);
  // heave_settling holds through a start-up warm-up only while its take-over would move the
  // output by more than this share of the spec max(5 cm, 5 % Ap): the RMS over a wave period
  // of the shadow's heave less the output's. A take-over that moves it by less leaves the
  // output within spec wherever the family's settled error is within two thirds of it.
  T settling_take_over_fraction = T(0.75);
  // heave_settling holds while the power-on fit's 1σ in the output, scaled up by the fit's own
  // misfit where its residual exceeds what its weight assumes, is above this share of the spec
  // (a 2σ bound on the correction's share). Unscaled, a quarter was needed: on a 16 s sea the
  // plain 1σ read 2.5 cm over a minute of 0.61 m error (measured).
  T settling_firm_fraction = T(0.5);
  bool adapt = true;              // false: keep the design for the sea's defaults (a fixed filter);
                                  // the sea state is still estimated and reported
  // The higher order designs for the lowest significant spectral peak (PeakChoice): on a
  // bimodal sea its design for the faster system amplifies the slower (docs/limit.md).
  bool higher_order_lowest_peak = true;
  SeaStateOptions<T> sea;         // sample_rate_hz and sigma2 are taken from above
  // Power-on and bias steps (transient_correction.h, bias_step_detector.h).
  TransientOptions<T> transients;
  BiasStepOptions<T> bias_steps;
  // Steps too small for bias_steps under a sea (1 mg under Hs 4 m), found in the innovations
  // of a Kalman filter on the estimated sea's JONSWAP model (small_step_watch.h); from the
  // first sea estimate once the power-on fit is firm.
  SmallStepWatchOptions small_steps;
  T bias_step_firm_s = T(20);     // heave_bias_step stays at least this long after a detection
  // The output from power-on blends from a Kalman estimate on the default sea's model
  // (power_on_estimate.h) to the family's own, by their variances: the family's is its
  // correction's (correction_sd_m); the estimate's is its own plus (power_on_floor_fraction
  // · Ap)² for what a model of the default sea misses of the real one (its own 1σ read
  // 0.02 m where its error was 0.08 m on the transients record, measured). Off with the
  // transient correction.
  bool power_on_estimate = true;
  T power_on_floor_fraction = T(0.03);
  T power_on_max_s = T(120);
  T power_on_hold_max_s = T(240);  // the estimate's fade waits, to this, while the family is not ready (blend_power_on)
  // The estimate runs on the filter's PowerOnModels sea models (power_on_bank.h), the default
  // sea's ωp times power_on_model_spread between neighbours (3: Tp 18, 10 and 5.6 s), and
  // from the first sea estimate gives the one nearest it. false: the default sea's alone.
  bool power_on_bank = true;
  T power_on_model_spread = T(1.8);
};

template <class T>
struct AdaptiveOutput {
  T heave_m = T(0);
  T heave_rate_m_s = T(0);
  unsigned status = heave_settling;
};

template <class T, std::size_t N = 2048, std::size_t PowerOnModels = 3>
class AdaptiveHeaveFilter {
 public:
  AdaptiveHeaveFilter(const DesignTableView& table, const AdaptiveOptions<T>& options) noexcept
      : table_(table),
        o_(with_sea_rate_and_noise(options)),
        screen_({o_.saturation_m_s2, o_.stuck_limit_samples, o_.spike_limit_m_s2}, o_.sigma2, o_.sample_rate_hz),
        estimator_(o_.sea) {
    PowerOnOptions p;
    p.enabled = o_.power_on_estimate && o_.transients.enabled;
    p.sample_rate_hz = double(o_.sample_rate_hz), p.sigma2 = double(o_.sigma2);
    p.omega_p_rad_s = double(o_.sea.default_omega_p_rad_s), p.amplitude_m = double(o_.sea.default_amplitude_m);
    p.bias_prior_m_s2 = double(o_.transients.bias_prior_m_s2);
    p.max_s = double(o_.power_on_max_s), p.hold_max_s = double(o_.power_on_hold_max_s);
    power_on_.configure(p, o_.power_on_bank ? double(o_.power_on_model_spread) : 0.0);  // the default sea's model sampled (18 kB of stack on a controller): once, here
    reset();
  }

  // In place: no temporary estimator (tens of kB) on the caller's stack.
  void reset() noexcept {
    power_on_.stop();
    estimator_.reset();
    filter_.reset();
    screen_.reset();
    drift_[0] = drift_[1] = {};
    shadow_left_ = T(0);
    pending_ = false;
    estimator_settling_ = true;
    rejected_ = consecutive_ = 0;
    recovery_left_ = T(0);
    samples_since_start_ = 0;
    refused_ = false;
    bias_steps_detected_ = 0;
    bias_step_left_ = T(0);
    last_bias_step_m_s2_ = last_bias_step_sample_ = T(0);
    bias_step_open_ = bias_step_episode_ = false;
    heave_ms_m2_ = T(0);
    heave_ms_alpha_ = T(1) / (heave_ms_time_constant_s * o_.sample_rate_hz);
    corrector_.configure(o_.transients, o_.sample_rate_hz);
    detector_.configure(o_.bias_steps, o_.sample_rate_hz, o_.sigma2);
    SmallStepWatchOptions watch = o_.small_steps;
    watch.enabled = watch.enabled && o_.transients.enabled;  // its steps are the corrector's to remove
    watch_.configure(watch, double(o_.sample_rate_hz), double(o_.sigma2));
    redesign(o_.sea.default_omega_p_rad_s, o_.sea.default_amplitude_m);
    take_over_ms_m2_ = spec_m() * spec_m();  // no evidence yet: as if a take-over moved the output by the spec
  }

  AdaptiveOutput<T> step(T a_z) noexcept {
    T u = a_z - o_.gravity_m_s2;
    const T u_measured = u;
    unsigned status = 0;
    if (samples_since_start_ == 0) start_power_on();
    const SampleVerdict verdict = screen_.check(a_z, u);
    T u_filter;  // the filter's input: bias-corrected, or the coasting substitute
    if (verdict != SampleVerdict::ok) {
      if (verdict == SampleVerdict::stuck) status |= heave_sensor_stuck;
      if (verdict == SampleVerdict::spike) status |= heave_spike;
      if (verdict == SampleVerdict::saturated) status |= heave_saturated;
      ++rejected_;
      ++consecutive_;
      u_filter = coasting_input();
      u = u_filter + corrector_.input_offset();
      status |= heave_sample_rejected;
      if (consecutive_ > o_.gap_limit_samples) status |= heave_gap;
      detector_.restart_window();
      watch_.add(u, false);
    } else {
      u_filter = u - corrector_.input_offset();
      last_good_u_ = u_filter;
      if (consecutive_ >= o_.recovery_min_samples) recovery_left_ = o_.recovery_cycles / design_.omega_c_rad_s * o_.sample_rate_hz;
      consecutive_ = 0;
      const BiasStepDetection<T> step = detector_.add(u);
      BiasStepDetection<T> small = watch_.add(u, true);
      if (step.detected) {
        watch_.take_step(step.size_m_s2, step.samples_since_step);
        start_bias_step(step, T(1.5) / o_.bias_steps.block_rate_hz);
      } else if (small.detected) {
        // A step the acceleration alone could see is left to it: it times a large step to a
        // block, the innovations only to a second or so.
        if (std::fabs(small.size_m_s2) >= detector_.last_threshold_m_s2()) {
          watch_.restart();
        } else {
          watch_.take_step(small.size_m_s2, small.samples_since_step);
          // The step that opened the correction running, or before it, or any within
          // small_step_young_episode_s of a step's correction: what is left of that step is
          // its fit's to refine (taken again as a new step, a 0.1 m/s² step's 6 mm residual
          // was corrected twice, 2 m; on a 20 s sea a 0.02 m/s² step's residual read as
          // −0.025 then +0.075 m/s², 7 m, measured). The watch alone takes it as known.
          const bool refining = corrector_.active() && (small.samples_since_step / o_.sample_rate_hz > corrector_.elapsed_s() - small_step_same_s ||
                                                        (bias_step_episode_ && corrector_.elapsed_s() < small_step_young_episode_s));
          if (!refining) {
            detector_.restart_window();  // the step is in its window too
            // Found where it first crosses the threshold, its size reads large (the noise that
            // carried it over is in it: −0.0186 for a −0.01 m/s² step under σn² 1e-4,
            // measured): one σ is taken off, and it is uncertain by half itself at least (it
            // once read 2.2× the truth, innovation_step_test.h). The corrector refines it.
            const T shrink = std::fmin(small.size_sd_m_s2, T(0.5) * std::fabs(small.size_m_s2));
            small.size_sd_m_s2 = std::fmax(small.size_sd_m_s2, T(0.5) * std::fabs(small.size_m_s2));
            small.size_m_s2 -= std::copysign(shrink, small.size_m_s2);
            start_bias_step(small, small_step_time_sd_s);
          }
        }
      }
    }
    if (recovery_left_ > T(0)) {
      recovery_left_ -= T(1);
      status |= heave_recovering;
    }
    const bool estimator_updated = estimator_.add(u);
    if (estimator_updated && o_.adapt) {
      // A calm sea holds ωp but is designed for the calm threshold: the held amplitude
      // would keep a cutoff tuned to a sea that has gone, and let noise dominate.
      T amplitude = estimator_.amplitude_m();
      if (estimator_.status() & sea_state_calm) amplitude = std::fmin(amplitude, o_.sea.calm_amplitude_m);
      if (moved(estimator_.omega_p_rad_s(), amplitude)) redesign(estimator_.omega_p_rad_s(), amplitude);
      if (power_on_.running() && power_on_.select(double(estimator_.omega_p_rad_s()))) power_on_small_ = 0;
      estimator_settling_ = (estimator_.status() & sea_state_settling) != 0;
    }
    if (estimator_updated && !power_on_unfirm()) watch_.follow(double(estimator_.omega_p_rad_s()), double(estimator_.amplitude_m()), corrector_.bias_m_s2());
    filter_.step(coefficients_, u_filter);
    corrector_.after_step(coefficients_, filter_, designed_amplitude_ * designed_amplitude_ / T(2), designed_omega_p_);
    HeaveOutput<T> out = filter_.output();
    if (pending_ && !(shadow_left_ > T(0)) && !bias_step_correcting()) {  // a warm-up held back by a correction
      pending_ = false;
      if (moved(pending_omega_p_, pending_amplitude_)) redesign(pending_omega_p_, pending_amplitude_);
    }
    if (bias_step_left_ > T(0)) {
      bias_step_left_ -= T(1);
      status |= heave_bias_step;
    } else if (bias_step_open_ && corrector_.active() && corrector_.correction_sd_m() > firm_limit_m()) {
      status |= heave_bias_step;
    } else {
      bias_step_open_ = false;
    }
    if (shadow_left_ > T(0)) {
      status |= heave_redesigning;
      const HeaveOutput<T> next = shadow_.step(shadow_coefficients_, u_filter);
      const T d = next.heave_m - out.heave_m;  // what the take-over will move the output by
      if (std::isfinite(d)) take_over_ms_m2_ += take_over_alpha_ * (d * d - take_over_ms_m2_);
      shadow_left_ -= T(1);
      if (shadow_left_ < fade_samples_) {  // fading over, linearly
        const T w = T(1) - shadow_left_ / fade_samples_;
        out = {out.heave_m + w * (next.heave_m - out.heave_m), out.heave_rate_m_s + w * (next.heave_rate_m_s - out.heave_rate_m_s)};
      }
      if (!(shadow_left_ > T(0))) take_over();
    }
    if (power_on_.running()) blend_power_on(out, u_measured, verdict == SampleVerdict::ok);
    if (!std::isfinite(out.heave_m) || !std::isfinite(out.heave_rate_m_s)) {  // last-resort guard
      filter_.reset();
      shadow_left_ = T(0);
      drift_[0] = drift_[1] = {};
      samples_since_start_ = 0;  // the next sample starts a power-on correction
      out = {T(0), T(0)};
    }
    heave_ms_m2_ += heave_ms_alpha_ * (out.heave_m * out.heave_m - heave_ms_m2_);
    drift_[0].add(drift_alpha_ * (out.heave_m - drift_[0].value));
    drift_[1].add(drift_alpha_ * (drift_[0].value - drift_[1].value));
    if (std::fabs(drift_[1].value) > drift_limit_) status |= heave_drift;
    ++samples_since_start_;
    const unsigned sea = estimator_.status();
    if (settling(sea)) status |= heave_settling;
    if (sea & sea_state_calm) status |= heave_calm_sea;
    if (lookup_status_ & ~unsigned(spectral_unavailable | higher_order_unavailable | family_unavailable)) status |= heave_out_of_table;
    if (refused_) status |= heave_design_refused;
    return {out.heave_m, out.heave_rate_m_s, status};
  }

  std::size_t rejected_samples() const noexcept { return rejected_; }
  std::size_t bias_steps_detected() const noexcept { return bias_steps_detected_; }
  T last_bias_step_m_s2() const noexcept { return last_bias_step_m_s2_; }
  // The bias the runtime has estimated and removes from the input (turn-on bias plus steps).
  T bias_estimate_m_s2() const noexcept { return corrector_.bias_m_s2(); }
  // 1σ of the transient correction now in the output (0 when none is running) [m].
  T correction_sd_m() const noexcept { return corrector_.correction_sd_m(); }
  // The input sample, counted from the start, at which the last detected bias step happened.
  T last_bias_step_sample() const noexcept { return last_bias_step_sample_; }
  const SeaStateEstimator<T, N>& sea_state_estimator() const noexcept { return estimator_; }
  const AdaptiveOptions<T>& options() const noexcept { return o_; }
  T omega_p_rad_s() const noexcept { return estimator_.omega_p_rad_s(); }
  T amplitude_m() const noexcept { return estimator_.amplitude_m(); }
  const FilterDesign<T>& design() const noexcept { return design_; }

 private:
  static AdaptiveOptions<T> with_sea_rate_and_noise(AdaptiveOptions<T> o) noexcept {
    o.sea.sample_rate_hz = o.sample_rate_hz;
    o.sea.sigma2 = o.sigma2;
    if (o.higher_order_lowest_peak && o.family == FilterFamily::higher_order) o.sea.peak_choice = PeakChoice::lowest_significant;
    return o;
  }

  // The input that stands in for a rejected sample: the filter's low-pass estimate of bias
  // plus residual gravity, plus the acceleration of a free harmonic oscillation at the
  // design's ωp started from the heave and rate at the gap's start,
  //     a(τ) = −ωp² (p̂₀ cos ωp τ + (v̂₀/ωp) sin ωp τ) · exp(−τ / (coast_fade_periods · 2π/ωp)).
  // The estimate keeps oscillating through a short gap as the sea does, instead of flying
  // off along its last rate. Open loop (it never feeds the estimate back), and fading, so
  // a long gap cannot drive the filter: bounded by construction.
  T coasting_input() noexcept {
    const T w = designed_omega_p_;
    if (consecutive_ == 1) {
      coast_heave_ = filter_.output().heave_m;
      coast_rate_ = filter_.output().heave_rate_m_s;
      // The last measured acceleration is not quite the harmonic one: start from it and let
      // the difference fade within about a radian of the wave, shaped (1 − ωτ)e^{−ωτ} so
      // that it integrates to zero: no net velocity, so no drift over a long gap.
      coast_offset_ = (last_good_u_ - filter_.input_lowpass()) + w * w * coast_heave_;
    }
    const T tau = T(consecutive_ - 1) / o_.sample_rate_hz;
    const T fade = std::exp(-tau * w / (T(2) * T(pi) * o_.coast_fade_periods));
    const T a = (-w * w * (coast_heave_ * std::cos(w * tau) + coast_rate_ / w * std::sin(w * tau)) +
                 coast_offset_ * (T(1) - tau * w) * std::exp(-tau * w)) *
                fade;
    return filter_.input_lowpass() + (std::isfinite(a) ? a : T(0));
  }

  // Power-on: heave, heave rate, the past's next moment and the turn-on bias all unknown;
  // priors a few times the sea's defaults (the fit, not the prior, decides within a minute).
  // out ← out + w (estimate − out), w = trust · v_f / (v_f + v_k): v_f the family's
  // correction's variance, v_k the estimate's (its own and the model's floor). It stops once
  // w has stayed below 2 % for 5 s, or after power_on_max_s (later while held, below, to
  // power_on_hold_max_s) and its fade (PowerOnOptions):
  // in software double on an M4F it is 0.3 M instructions a sample while it runs.
  void blend_power_on(HeaveOutput<T>& out, T u, bool good) noexcept {
    // Its fade waits while the family's own fit is not firm by heave_settling's rule, or while
    // the family's heave is apart from the estimate's by over settling_take_over_fraction of
    // the spec (their difference's mean square over a wave period, while the estimate is
    // trusted): faded at a fixed time it handed the output to a fit that was not there yet.
    // Pole-zero on paper-table1: its fit's 1σ read 0.04–0.2 m over 100–190 s where its heave
    // was 0.2–0.46 m off (the start-up retunes leave what the fit does not model), and the
    // output's first 300 s 0.228 m; held, 0.199 m, and its largest error over 100–300 s 0.44 →
    // 0.25 m (measured).
    const bool apart = hand_over_ms_m2_ > double(take_over_limit_m2());
    const PowerOnEstimate::Estimate e = power_on_.step(double(u), good, power_on_unsettled() || apart);
    const double sd = double(corrector_.active() ? corrector_.correction_sd_m() : T(0));
    const double floor = double(o_.power_on_floor_fraction) * double(designed_amplitude_);
    const double vf = sd * sd, vk = e.heave_var_m2 + floor * floor;
    const double w = vf > 0.0 ? e.trust * vf / (vf + vk) : 0.0;
    if (!(w >= 0.0) || !std::isfinite(e.heave_m)) return power_on_.stop();
    if (e.trust > 0.5) {
      const double d = double(out.heave_m) - e.heave_m, a = double(take_over_alpha_);
      hand_over_ms_m2_ += a * (d * d - hand_over_ms_m2_);
    }
    out.heave_m += T(w * (e.heave_m - double(out.heave_m)));
    out.heave_rate_m_s += T(w * (e.heave_rate_m_s - double(out.heave_rate_m_s)));
    // The blend's own 1σ, the inverse-variance combination's (the two errors independent),
    // with the family's 1σ checked against its fit's misfit: what heave_settling reads while
    // the estimate runs (output_unsettled).
    const double family_sd = double(corrector_.active() ? corrector_.checked_correction_sd_m() : T(0));
    blended_sd_m_ = T(std::sqrt((1.0 - w) * (1.0 - w) * family_sd * family_sd + w * w * vk));
    power_on_small_ = w < 0.02 ? power_on_small_ + 1 : 0;
    // With several models, a default sea's model its innovations disown does not stop the
    // bank before the sea's first estimate has chosen one (power_on_bank.h: on a 20-s swell it
    // stopped at 35 s, before any could be). One they trust, with a weight that small, says
    // the family is as good: it stops as the single estimate did.
    const bool chosen = PowerOnModels == 1 || estimator_.estimates() > 0 || e.trust > 0.5;
    if (double(power_on_small_) > 5.0 * double(o_.sample_rate_hz) && chosen) power_on_.stop();
  }

  void start_power_on() noexcept {
    power_on_.start();
    power_on_small_ = 0;
    hand_over_ms_m2_ = double(spec_m() * spec_m());
    blended_sd_m_ = spec_m();
    const T a = o_.transients.power_on_prior_amplitudes * o_.sea.default_amplitude_m, w = o_.sea.default_omega_p_rad_s;
    const T mean[TransientCorrector<T>::K] = {T(0), T(0), T(0), T(0)};
    const T sd[TransientCorrector<T>::K] = {o_.transients.bias_prior_m_s2, a * w, a, a / w};
    corrector_.start(mean, sd, slowest_time_constant_s(design_));
    bias_step_episode_ = false;
  }

  // A detected step Δb, τ ago. The filter is linear: what the step has done to it so far is
  // Δb times its own state τ after a unit step from rest, subtracted here exactly (τ filter
  // steps on a copy); from now on the corrector removes Δb from the input and fits what the
  // estimate of Δb and τ missed (transient_correction.h), with priors from their 1σ: the
  // box of Δb over the last τ has moments about now Δb τ, Δb τ²/2, Δb τ³/6. (Folded through
  // those moments instead, a 1 mg step found 11.5 s late swung the output by 1.4 m within
  // 1.5 s: an 11.5-s box is no δ at ωp; and a 0.1 m/s² step found within 1 s peaked at
  // 0.20 m, not 0.17 m, measured.) time_sd_s: 1σ of the step's time.
  void start_bias_step(const BiasStepDetection<T>& d, T time_sd_s) noexcept {
    estimator_.note_bias_step();
    ++bias_steps_detected_;
    last_bias_step_m_s2_ = d.size_m_s2;
    last_bias_step_sample_ = T(samples_since_start_) - d.samples_since_step;
    const T tau = d.samples_since_step / o_.sample_rate_hz, db = d.size_m_s2;
    const T dt = time_sd_s;
    const T sb = d.size_sd_m_s2;
    if (o_.transients.enabled) {  // else no corrector removes Δb from the input after
      DiscreteHeaveFilter<T> unit;
      const std::size_t past = std::size_t(std::lround(double(d.samples_since_step)));
      for (std::size_t i = 0; i < past && i < max_exact_past_samples; ++i) unit.step(coefficients_, T(1));
      filter_.add_scaled(unit, -db);
    }
    const T mean[TransientCorrector<T>::K] = {db, T(0), T(0), T(0)};
    const T sd[TransientCorrector<T>::K] = {sb, sb * tau + std::fabs(db) * dt, sb * tau * tau / T(2) + std::fabs(db) * tau * dt,
                                            sb * tau * tau * tau / T(6) + std::fabs(db) * tau * tau * dt / T(2)};
    if (shadow_left_ > T(0)) {  // the warm-up restarts after the correction, on the corrected filter
      shadow_left_ = T(0);
      pending_ = true;
      pending_omega_p_ = shadow_omega_p_, pending_amplitude_ = shadow_amplitude_;
    }
    corrector_.start(mean, sd, slowest_time_constant_s(design_));
    bias_step_left_ = o_.bias_step_firm_s * o_.sample_rate_hz;
    bias_step_open_ = true;
    bias_step_episode_ = true;
  }

  bool bias_step_correcting() const noexcept { return corrector_.active() && bias_step_episode_; }
  // The power-on fit still beyond its firm limit: its bias is not yet an answer.
  bool power_on_unfirm() const noexcept { return power_on_fit_over(corrector_.correction_sd_m(), firm_limit_m()); }
  // For heave_settling: the fit's 1σ scaled by its own misfit (checked_correction_sd_m) within
  // settling_firm_fraction of the spec. power_on_unfirm() above starts the small-step watch.
  bool power_on_unsettled() const noexcept {
    return power_on_fit_over(corrector_.checked_correction_sd_m(), o_.settling_firm_fraction * spec_m());
  }
  // The output's, for heave_settling: while the power-on estimate runs, the output is the
  // blend, and its 1σ is the blend's; then the family's fit alone. Read from the fit alone
  // throughout, the bit was held to 142 s on constant-bias and 143 s on paper-table1 (the
  // higher order) with the output in spec from 75 and 81 s (measured).
  bool output_unsettled() const noexcept {
    if (!power_on_.running()) return power_on_unsettled();
    return power_on_fit_over(blended_sd_m_, o_.settling_firm_fraction * spec_m());
  }
  bool power_on_fit_over(T sd_m, T limit_m) const noexcept { return !bias_step_episode_ && corrector_.active() && sd_m > limit_m; }
  static constexpr std::size_t max_exact_past_samples = 1u << 14;
  static constexpr T small_step_time_sd_s = T(1);
  static constexpr T small_step_same_s = T(3);            // a step found this near an episode's start is its own
  static constexpr T small_step_young_episode_s = T(40);  // and any found this soon after a step's

  // heave_settling. With the transient correction, on the runtime's own evidence: a sea
  // state estimated (not the defaults) or a calm sea seen, the power-on fit firm (its 1σ in
  // the output, checked against its misfit, within half of max(5 cm, 5 % Ap); while the
  // power-on estimate runs, the blend's 1σ: output_unsettled) after at least
  // two wave periods, and no start-up design warming up whose take-over would move the
  // output. Without it, the fixed time of settling_cycles/ωc and the estimator's six spectra.
  bool settling(unsigned sea) const noexcept {
    if (!o_.transients.enabled) return (sea & sea_state_settling) || T(samples_since_start_) < settling_samples_;
    if (estimator_.estimates() == 0 && !(sea & sea_state_calm)) return true;  // a calm sea is an answer too
    if (output_unsettled() || (!bias_step_episode_ && corrector_.active() && corrector_.elapsed_s() < T(4) * T(pi) / designed_omega_p_))
      return true;
    // A start-up design warming up (the higher order's) whose take-over would move the output
    // (settling_take_over_fraction): on the first full spectrum it left 0.1 m for a minute on
    // 16–20 s seas and on the bimodal one (measured), and there the shadow's heave is that far
    // from the output's. Held through every such warm-up instead, the bit waited out the
    // estimator's six spectra (704 s) on every sea. Not a jumped design's warm-up in a family
    // that otherwise retunes: the design in use serves meanwhile (held, pole-zero's bit cleared
    // at 634 s on `transients`, not 205 s).
    // Only once the shadow has run a slowest time constant of its design (or all its warm-up):
    // before that the difference is mostly the shadow's own retune transient, not the output's
    // error. On constant-bias it rose to 0.064–0.076 m 15–30 s into a warm-up and was 0.01 m at
    // the take-over, on paper-table1 to 0.16 m (0.10 m 40 s in, 0.07 m a time constant in), and
    // it held the bit for 6–45 s long after power-on (measured).
    return shadow_left_ > T(0) && shadow_left_ <= shadow_evidence_left_ && estimator_settling_ && shadow_always() &&
           take_over_ms_m2_ > take_over_limit_m2();
  }

  T take_over_limit_m2() const noexcept {
    const T limit = o_.settling_take_over_fraction * spec_m();
    return limit * limit;
  }

  T spec_m() const noexcept { return std::fmax(T(0.05), T(0.05) * designed_amplitude_); }
  T firm_limit_m() const noexcept { return T(0.25) * spec_m(); }

  bool shadow_always() const noexcept {
    return o_.redesign == Redesign::shadow || (o_.redesign == Redesign::automatic && o_.family == FilterFamily::higher_order);
  }

  // How far a design's sea is from another, in the units of jumped(): log ωp, and log Ap at half weight.
  static T sea_distance(T omega_p, T amplitude, T from_omega_p, T from_amplitude) noexcept {
    return std::fabs(std::log(omega_p / from_omega_p)) + T(0.5) * std::fabs(std::log(amplitude / from_amplitude));
  }

  bool jumped(T omega_p, T amplitude, T from_omega_p, T from_amplitude) const noexcept {
    return std::fabs(omega_p - from_omega_p) > o_.jump_fraction * from_omega_p ||
           std::fabs(amplitude - from_amplitude) > T(2) * o_.jump_fraction * from_amplitude;
  }

  // jump_retune_agreement: a jump, in a family that warms up, that the output's heave agrees
  // with. (Before the filter counts as settled every design is retuned to anyway: redesign.)
  bool retunes_on_jump(T omega_p, T amplitude) const noexcept {
    if (!(o_.jump_retune_agreement > T(0)) || !shadow_always() || o_.redesign != Redesign::automatic || !o_.bumpless ||
        !o_.sea_retune_map || samples_since_start_ == 0 || bias_step_correcting() ||
        !jumped(omega_p, amplitude, designed_omega_p_, designed_amplitude_))
      return false;
    const T sea_ms = amplitude * amplitude / T(2), k2 = o_.jump_retune_agreement * o_.jump_retune_agreement;
    return heave_ms_m2_ * k2 > sea_ms && heave_ms_m2_ < sea_ms * k2;
  }

  // The warm-up a re-design's map needs: 0 when its predicted transient over the first minute
  // is within retune_transient_fraction × Ap/√2, else the minutes until it is (to warm_up_max_s).
  T transient_warm_up_s(const RetuneMap& map, const FilterDesign<T>& to, T omega_p, T amplitude) const noexcept {
    if (!(o_.retune_transient_fraction > T(0)) || !map.valid || !shadow_always() || samples_since_start_ == 0 || !filter_.started())
      return T(0);
    constexpr int blocks = 10;
    const T block_s = T(60), limit = o_.retune_transient_fraction * amplitude / std::sqrt(T(2));
    double rms[blocks];
    if (!retune_transient_rms(map, to, omega_p, block_s, double(limit), rms)) return T(0);
    int b = 0;
    while (b < blocks && rms[b] > double(limit)) ++b;
    return T(b) * block_s;
  }

  bool moved(T omega_p, T amplitude) const noexcept {
    return std::fabs(omega_p - designed_omega_p_) > o_.redesign_tolerance * designed_omega_p_ ||
           std::fabs(amplitude - designed_amplitude_) > o_.redesign_tolerance * designed_amplitude_;
  }

  void redesign(T omega_p, T amplitude) noexcept {
    const TableLookup<T> looked_up = lookup_design(table_, o_.family, omega_p, amplitude, o_.sigma2, o_.spectral);
    const FilterCoefficients<T> c = make_coefficients(looked_up.design, T(1) / o_.sample_rate_hz, omega_p);
    refused_ = !c.valid || (looked_up.status & (spectral_unavailable | higher_order_unavailable | family_unavailable));
    if (!c.valid) return;
    // The state map, and the warm-up its transient needs (0: none; retune_transient_fraction).
    const bool sea_map = o_.bumpless && o_.sea_retune_map;
    const RetuneMap map = sea_map ? sea_retune_map(design_, looked_up.design, omega_p, amplitude, o_.transients.bias_prior_m_s2)
                                  : RetuneMap{};
    const T fragile_s = sea_map ? transient_warm_up_s(map, looked_up.design, omega_p, amplitude) : T(0);
    // While a warm-up runs, every request waits for it or abandons it: a retune then would be
    // lost at the take-over.
    const bool retune_now = fragile_s <= T(0) && retunes_on_jump(omega_p, amplitude);
    bool warming = shadow_left_ > T(0);
    if (retune_now && warming) shadow_left_ = T(0), warming = false, pending_ = false;  // the warm-up is left
    const bool shadow = fragile_s > T(0) || (!retune_now &&
                        (warming || shadow_always() ||
                         (o_.redesign == Redesign::automatic && jumped(omega_p, amplitude, designed_omega_p_, designed_amplitude_))));
    // Not while settling: the design in use is then a start-up guess (the sea's defaults or a
    // first estimate), and waiting minutes on it costs more than a transient that settling covers.
    // With the power-on correction the start-up estimate is good within minutes: the sea
    // estimate's own settling (six full spectra) is no reason to retune the higher order then.
    const bool corrected_start = o_.transients.enabled && !bias_step_correcting() && corrector_.elapsed_s() > T(30);
    const bool settled = samples_since_start_ > 0 && T(samples_since_start_) >= settling_samples_ &&
                         (!estimator_settling_ || corrected_start);
    if (shadow && (settled || warming || fragile_s > T(0))) {
      // One warm-up at a time, and none while a bias step's correction runs (it corrects the
      // filter in use; a power-on fit ends at a take-over instead): the latest request follows.
      // A sea that has jumped since the warm-up began (ωp by jump_fraction, Ap by twice
      // that) abandons it, unless it is already fading over or the design warming up is still
      // nearer the new sea than the one in use. A sea that grows from calm to a storm moves
      // every estimate by a jump: abandoning each warm-up for the next kept the higher order
      // on its calm design for 380 s, at 1-1.7 m RMS (measured); finished, each moves it closer.
      const bool abandon = shadow_left_ > fade_samples_ && !bias_step_correcting() &&
                           jumped(omega_p, amplitude, shadow_omega_p_, shadow_amplitude_) &&
                           sea_distance(omega_p, amplitude, shadow_omega_p_, shadow_amplitude_) >=
                               sea_distance(omega_p, amplitude, designed_omega_p_, designed_amplitude_);
      if ((shadow_left_ > T(0) && !abandon) || bias_step_correcting()) {
        pending_ = true;
        pending_omega_p_ = omega_p, pending_amplitude_ = amplitude;
        return;
      }
      shadow_ = filter_;
      if (sea_map)
        apply_retune_map(map, shadow_, c);
      else if (o_.bumpless)
        shadow_.retune(design_, looked_up.design, c, omega_p);
      shadow_design_ = looked_up.design;
      shadow_coefficients_ = c;
      shadow_omega_p_ = omega_p, shadow_amplitude_ = amplitude, shadow_status_ = looked_up.status;
      fade_samples_ = std::fmax(T(1), o_.fade_s * o_.sample_rate_hz);
      // After a jump the design in use costs more than a new one's transient: a short warm-up.
      const T constants = jumped(omega_p, amplitude, designed_omega_p_, designed_amplitude_) ? o_.jump_warm_up_time_constants
                                                                                              : o_.warm_up_time_constants;
      const T warm_up_s = std::fmin(std::fmax(constants * slowest_time_constant_s(looked_up.design), fragile_s), o_.warm_up_max_s);
      shadow_left_ = warm_up_s * o_.sample_rate_hz + fade_samples_;
      shadow_evidence_left_ = shadow_left_ - std::fmin(slowest_time_constant_s(looked_up.design), warm_up_s) * o_.sample_rate_hz;
      return;
    }
    if (sea_map) {
      apply_retune_map(map, filter_, c);
      corrector_.retune(map, c);
    } else if (o_.bumpless) {
      filter_.retune(design_, looked_up.design, c, omega_p);
      corrector_.retune(design_, looked_up.design, c, omega_p);
    }
    adopt(looked_up.design, c, omega_p, amplitude, looked_up.status);
    settling_samples_ = o_.settling_cycles / design_.omega_c_rad_s * o_.sample_rate_hz;
  }

  void adopt(const FilterDesign<T>& d, const FilterCoefficients<T>& c, T omega_p, T amplitude, unsigned status) noexcept {
    design_ = d;
    coefficients_ = c;
    designed_omega_p_ = omega_p;
    designed_amplitude_ = amplitude;
    drift_alpha_ = T(0.5) * design_.omega_c_rad_s / o_.sample_rate_hz;
    take_over_alpha_ = omega_p / (T(2) * T(pi) * o_.sample_rate_hz);
    drift_limit_ = std::fmax(o_.drift_limit_m, o_.drift_limit_fraction * amplitude);
    lookup_status_ = status;
  }

  // The warmed-up shadow becomes the filter (its settling is over: it has seen the input).
  void take_over() noexcept {
    filter_ = shadow_;
    corrector_.finish();  // its basis followed the old filter: its fit so far stays, it ends here
    adopt(shadow_design_, shadow_coefficients_, shadow_omega_p_, shadow_amplitude_, shadow_status_);
    if (pending_) {
      pending_ = false;
      if (moved(pending_omega_p_, pending_amplitude_)) redesign(pending_omega_p_, pending_amplitude_);
    }
  }

  // 1/σ of the design's slowest mode: the pole pairs' 1/(ζω), and the pole-zero's 1/|p|.
  static T slowest_time_constant_s(const FilterDesign<T>& d) noexcept {
    T sigma = d.zeta * d.omega_c_rad_s;
    if (d.family == FilterFamily::pole_zero) sigma = std::fmin(sigma, -d.pole_rad_s);
    if (d.family == FilterFamily::lead_lag) sigma = std::fmin(sigma, std::fabs(d.v * d.w_rad_s));
    if (d.family == FilterFamily::higher_order)
      for (int k = 0; k < d.pole_pairs && k < max_pole_pairs; ++k) sigma = std::fmin(sigma, d.pole_zeta[k] * d.pole_omega_rad_s[k]);
    return sigma > T(0) ? T(1) / sigma : T(0);
  }

  DesignTableView table_;
  AdaptiveOptions<T> o_;
  SampleScreen<T> screen_;
  SeaStateEstimator<T, N> estimator_;
  DiscreteHeaveFilter<T> filter_;
  FilterDesign<T> design_;
  FilterCoefficients<T> coefficients_;
  DiscreteHeaveFilter<T> shadow_;  // Redesign::shadow: the next design, warming up
  FilterDesign<T> shadow_design_;
  FilterCoefficients<T> shadow_coefficients_;
  T shadow_omega_p_ = T(0), shadow_amplitude_ = T(0), shadow_left_ = T(0), fade_samples_ = T(1);
  T shadow_evidence_left_ = T(0);  // from shadow_left_ at or below this, the shadow's difference from the output is evidence
  unsigned shadow_status_ = lookup_ok;
  bool pending_ = false, estimator_settling_ = true;
  T pending_omega_p_ = T(0), pending_amplitude_ = T(0);
  unsigned lookup_status_ = lookup_ok;
  T designed_omega_p_ = T(0), designed_amplitude_ = T(0);
  T settling_samples_ = T(1e30);  // until a valid design exists
  T recovery_left_ = T(0);        // samples
  T coast_heave_ = T(0), coast_rate_ = T(0), coast_offset_ = T(0);  // at the start of the current gap
  T last_good_u_ = T(0);
  CompensatedState<T> drift_[2];  // the heave estimate, low-passed twice at ωc/2
  static constexpr T heave_ms_time_constant_s = T(60);
  T heave_ms_m2_ = T(0), heave_ms_alpha_ = T(1);  // the output's mean square over the last minute (jump_retune_agreement)
  T drift_alpha_ = T(0), drift_limit_ = T(1e30);  // set with each design
  std::size_t rejected_ = 0, consecutive_ = 0, samples_since_start_ = 0;
  bool refused_ = false;
  TransientCorrector<T> corrector_;
  PowerOnBank<PowerOnModels> power_on_;
  std::size_t power_on_small_ = 0;
  T blended_sd_m_ = T(0);            // the output's 1σ while the power-on estimate runs
  double hand_over_ms_m2_ = 0.0;  // (family − power-on estimate)², over a wave period
  BiasStepDetector<T> detector_;
  SmallStepWatch<T> watch_;
  std::size_t bias_steps_detected_ = 0;
  T bias_step_left_ = T(0), last_bias_step_m_s2_ = T(0), last_bias_step_sample_ = T(0);  // samples
  bool bias_step_open_ = false, bias_step_episode_ = false;  // the episode running is a bias step's
  T take_over_ms_m2_ = T(0), take_over_alpha_ = T(0);  // (shadow − output)², averaged over a wave period [m²]
};

}  // namespace heavekit::runtime
