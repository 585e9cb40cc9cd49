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
// coefficients is refused and the previous one kept. No heap, no exceptions.
#include <cmath>
#include <cstddef>

#include "heavekit/runtime/design_table.h"
#include "heavekit/runtime/discrete_filter.h"
#include "heavekit/runtime/sample_screen.h"
#include "heavekit/runtime/sea_state_estimator.h"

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
};

// How a new design takes over. retune maps the running filter's states (bumpless at ωp,
// DiscreteHeaveFilter::retune). shadow starts a second filter from that mapping, runs it
// beside the first for warm_up_time_constants slowest time constants 1/σ of the new design
// (its transient decays unseen), then fades over to it: for designs whose states mean
// different things (the higher order's neighbouring table points can be different local
// optima; retuned on a broadband sea they leave metre-sized transients, measured).
// automatic: shadow for the higher order, retune for the others.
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
  bool bumpless = true;           // map the states across a re-design (DiscreteHeaveFilter::retune)
  Redesign redesign = Redesign::automatic;
  T warm_up_time_constants = T(5);  // shadow: warm-up length in slowest time constants of the new design
  T warm_up_max_s = T(600);
  T fade_s = T(4);                  // shadow: the output fades from the old filter to the new over this
  bool adapt = true;              // false: keep the design for the sea's defaults (a fixed filter);
                                  // the sea state is still estimated and reported
  // The higher order designs for the lowest significant spectral peak (PeakChoice): on a
  // bimodal sea its design for the faster system amplifies the slower (docs/limit.md).
  bool higher_order_lowest_peak = true;
  SeaStateOptions<T> sea;         // sample_rate_hz and sigma2 are taken from above
};

template <class T>
struct AdaptiveOutput {
  T heave_m = T(0);
  T heave_rate_m_s = T(0);
  unsigned status = heave_settling;
};

template <class T, std::size_t N = 2048>
class AdaptiveHeaveFilter {
 public:
  AdaptiveHeaveFilter(const DesignTableView& table, const AdaptiveOptions<T>& options) noexcept
      : table_(table),
        o_(with_sea_rate_and_noise(options)),
        screen_({o_.saturation_m_s2, o_.stuck_limit_samples, o_.spike_limit_m_s2}, o_.sigma2, o_.sample_rate_hz),
        estimator_(o_.sea) {
    reset();
  }

  // In place: no temporary estimator (tens of kB) on the caller's stack.
  void reset() noexcept {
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
    redesign(o_.sea.default_omega_p_rad_s, o_.sea.default_amplitude_m);
  }

  AdaptiveOutput<T> step(T a_z) noexcept {
    T u = a_z - o_.gravity_m_s2;
    unsigned status = 0;
    const SampleVerdict verdict = screen_.check(a_z, u);
    if (verdict != SampleVerdict::ok) {
      if (verdict == SampleVerdict::stuck) status |= heave_sensor_stuck;
      if (verdict == SampleVerdict::spike) status |= heave_spike;
      if (verdict == SampleVerdict::saturated) status |= heave_saturated;
      ++rejected_;
      ++consecutive_;
      u = coasting_input();
      status |= heave_sample_rejected;
      if (consecutive_ > o_.gap_limit_samples) status |= heave_gap;
    } else {
      last_good_u_ = u;
      if (consecutive_ >= o_.recovery_min_samples) recovery_left_ = o_.recovery_cycles / design_.omega_c_rad_s * o_.sample_rate_hz;
      consecutive_ = 0;
    }
    if (recovery_left_ > T(0)) {
      recovery_left_ -= T(1);
      status |= heave_recovering;
    }
    if (estimator_.add(u) && o_.adapt) {
      // A calm sea holds ωp but is designed for the calm threshold: the held amplitude
      // would keep a cutoff tuned to a sea that has gone, and let noise dominate.
      T amplitude = estimator_.amplitude_m();
      if (estimator_.status() & sea_state_calm) amplitude = std::fmin(amplitude, o_.sea.calm_amplitude_m);
      if (moved(estimator_.omega_p_rad_s(), amplitude)) redesign(estimator_.omega_p_rad_s(), amplitude);
      estimator_settling_ = (estimator_.status() & sea_state_settling) != 0;
    }
    HeaveOutput<T> out = filter_.step(coefficients_, u);
    if (shadow_left_ > T(0)) {
      status |= heave_redesigning;
      const HeaveOutput<T> next = shadow_.step(shadow_coefficients_, u);
      shadow_left_ -= T(1);
      if (shadow_left_ < fade_samples_) {  // fading over, linearly
        const T w = T(1) - shadow_left_ / fade_samples_;
        out = {out.heave_m + w * (next.heave_m - out.heave_m), out.heave_rate_m_s + w * (next.heave_rate_m_s - out.heave_rate_m_s)};
      }
      if (!(shadow_left_ > T(0))) take_over();
    }
    if (!std::isfinite(out.heave_m) || !std::isfinite(out.heave_rate_m_s)) {  // last-resort guard
      filter_.reset();
      shadow_left_ = T(0);
      drift_[0] = drift_[1] = {};
      samples_since_start_ = 0;
      out = {T(0), T(0)};
    }
    drift_[0].add(drift_alpha_ * (out.heave_m - drift_[0].value));
    drift_[1].add(drift_alpha_ * (drift_[0].value - drift_[1].value));
    if (std::fabs(drift_[1].value) > drift_limit_) status |= heave_drift;
    ++samples_since_start_;
    const unsigned sea = estimator_.status();
    if ((sea & sea_state_settling) || T(samples_since_start_) < settling_samples_) status |= heave_settling;
    if (sea & sea_state_calm) status |= heave_calm_sea;
    if (lookup_status_ & ~unsigned(spectral_unavailable | higher_order_unavailable)) status |= heave_out_of_table;
    if (refused_) status |= heave_design_refused;
    return {out.heave_m, out.heave_rate_m_s, status};
  }

  std::size_t rejected_samples() const noexcept { return rejected_; }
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
    const T fade = std::exp(-tau * w / (T(2) * T(M_PI) * o_.coast_fade_periods));
    const T a = (-w * w * (coast_heave_ * std::cos(w * tau) + coast_rate_ / w * std::sin(w * tau)) +
                 coast_offset_ * (T(1) - tau * w) * std::exp(-tau * w)) *
                fade;
    return filter_.input_lowpass() + (std::isfinite(a) ? a : T(0));
  }

  bool moved(T omega_p, T amplitude) const noexcept {
    return std::fabs(omega_p - designed_omega_p_) > o_.redesign_tolerance * designed_omega_p_ ||
           std::fabs(amplitude - designed_amplitude_) > o_.redesign_tolerance * designed_amplitude_;
  }

  void redesign(T omega_p, T amplitude) noexcept {
    const TableLookup<T> looked_up = lookup_design(table_, o_.family, omega_p, amplitude, o_.sigma2, o_.spectral);
    const FilterCoefficients<T> c = make_coefficients(looked_up.design, T(1) / o_.sample_rate_hz, omega_p);
    refused_ = !c.valid || (looked_up.status & (spectral_unavailable | higher_order_unavailable));
    if (!c.valid) return;
    const bool shadow = o_.redesign == Redesign::shadow ||
                        (o_.redesign == Redesign::automatic && o_.family == FilterFamily::higher_order);
    // Not while settling: the design in use is then a start-up guess (the sea's defaults or a
    // first estimate), and waiting minutes on it costs more than a transient that settling covers.
    const bool settled = samples_since_start_ > 0 && T(samples_since_start_) >= settling_samples_ && !estimator_settling_;
    if (shadow && settled) {
      if (shadow_left_ > T(0)) {  // one warm-up at a time: the latest request follows it
        pending_ = true;
        pending_omega_p_ = omega_p, pending_amplitude_ = amplitude;
        return;
      }
      shadow_ = filter_;
      if (o_.bumpless) shadow_.retune(design_, looked_up.design, c, omega_p);
      shadow_design_ = looked_up.design;
      shadow_coefficients_ = c;
      shadow_omega_p_ = omega_p, shadow_amplitude_ = amplitude, shadow_status_ = looked_up.status;
      fade_samples_ = std::fmax(T(1), o_.fade_s * o_.sample_rate_hz);
      shadow_left_ = std::fmin(o_.warm_up_time_constants * slowest_time_constant_s(looked_up.design), o_.warm_up_max_s) *
                         o_.sample_rate_hz + fade_samples_;
      return;
    }
    if (o_.bumpless) filter_.retune(design_, looked_up.design, c, omega_p);
    adopt(looked_up.design, c, omega_p, amplitude, looked_up.status);
    settling_samples_ = o_.settling_cycles / design_.omega_c_rad_s * o_.sample_rate_hz;
  }

  void adopt(const FilterDesign<T>& d, const FilterCoefficients<T>& c, T omega_p, T amplitude, unsigned status) noexcept {
    design_ = d;
    coefficients_ = c;
    designed_omega_p_ = omega_p;
    designed_amplitude_ = amplitude;
    drift_alpha_ = T(0.5) * design_.omega_c_rad_s / o_.sample_rate_hz;
    drift_limit_ = std::fmax(o_.drift_limit_m, o_.drift_limit_fraction * amplitude);
    lookup_status_ = status;
  }

  // The warmed-up shadow becomes the filter (its settling is over: it has seen the input).
  void take_over() noexcept {
    filter_ = shadow_;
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
  T drift_alpha_ = T(0), drift_limit_ = T(1e30);  // set with each design
  std::size_t rejected_ = 0, consecutive_ = 0, samples_since_start_ = 0;
  bool refused_ = false;
};

}  // namespace heavekit::runtime
