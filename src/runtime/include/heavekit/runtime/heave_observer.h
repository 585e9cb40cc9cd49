#pragma once
// The observer family: a Kalman filter on a model of the heave spectrum as it was measured,
// re-designed on the controller at the sea-state estimator's spectra (docs/observer.md).
//
//   a_z − g ─► sample screen ─┬─► sea-state estimator ─► S_η on 64 log nodes (spectrum_nodes.h)
//                             │     ─► fit F(s) (sea_model_fit.h) ─► Φ, Qd, Riccati gain (observer_design.h)
//                             └─► x⁻ = Φ x;  x = x⁻ + K (u − H x⁻) (steady_kalman.h) ─► heave Cp x, rate Cv x
//
// The state holds the sea (12: a low-pass and five resonators) and the bias (1, a random
// walk): the turn-on bias, a step and slow drift are estimated, not filtered out, and no
// highpass waits for them to decay. Steady, K is the Riccati gain. From power-on, after a
// bias step, through a gap and after a model switch the gain is time-varying (P propagated
// in double) and returns to the steady one once P is there:
//   - power-on: x = 0, P = diag(the default sea's stationary covariance, bias_prior²);
//   - a bias step, found in the acceleration (bias_step_detector.h) or in the filter's own
//     innovations (innovation_step_test.h), τ ago: the filter goes back to the last snapshot
//     before it, adds the step to the bias state there and filters the samples since again
//     (a ring of them); P's bias variance is widened by the step's own;
//   - a rejected sample is no measurement: the prediction coasts as the model's wave,
//     decaying, and P grows, so the first good samples after a gap count for more.
// A new model takes over bumplessly: the new state is the conditional mean, under the new
// sea's stationary covariance, given the old estimate of heave, heave rate and acceleration.
// A sea that outgrows its model (innovations far above their predicted variance) scales the
// model up at once (watch_innovations). A re-design (its fits and Riccati solve) may run in
// the background (background_design, observer_redesign.h). No heap, no exceptions; fixed storage.
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "heavekit/runtime/adaptive_heave_filter.h"
#include "heavekit/runtime/design_handoff.h"
#include "heavekit/runtime/innovation_step_test.h"
#include "heavekit/runtime/observer_design.h"
#include "heavekit/runtime/observer_redesign.h"
#include "heavekit/runtime/observer_switch.h"
#include "heavekit/runtime/power_on_bank.h"
#include "heavekit/runtime/sea_model_fit.h"
#include "heavekit/runtime/spectrum_nodes.h"
#include "heavekit/runtime/steady_kalman.h"
#include "heavekit/runtime/time_varying_kalman.h"

namespace heavekit::runtime {

// Status: the HeaveStatus bits, and one of its own.
enum ObserverStatus : unsigned {
  heave_model_misfit = 1u << 13,  // the fit's RMS log error against the measured spectrum is beyond fit_error_limit
};

// What a delayed output fed from inside the observer implements (fixed_lag_smoother.h): it
// is told of every design and of every filtered sample, the replayed ones again, in order.
// A chain: attach() puts one in front of those already attached.
template <class T>
struct ObserverListener {
  virtual void on_design(const ObserverDesign& d) noexcept = 0;
  // index: the input sample; heave_m its filtered heave; innovation a − H x⁻ (0 when rejected);
  // firm: a model fitted to a whole window's spectrum, and the steady gain or one near it.
  virtual void on_sample(std::size_t index, T heave_m, T innovation, bool firm) noexcept = 0;
  ObserverListener* next_listener = nullptr;

 protected:
  ~ObserverListener() = default;
};

template <class T>
struct ObserverOptions {
  T sample_rate_hz = T(100);
  T gravity_m_s2 = T(9.80665);
  T saturation_m_s2 = T(50);
  std::size_t stuck_limit_samples = 200;
  T spike_limit_m_s2 = T(3);
  std::size_t gap_limit_samples = 100;
  T sigma2 = T(1e-4);               // σn² [(m/s²)²·s], two-sided (core/units.h)
  T bias_walk_m2_s5 = T(0);         // qb of the sensor; the model takes max(qb, bias_walk_floor_m2_s5)
  // A floor on the modelled walk: with none, the steady gain would stop learning the bias. At
  // σn² 1e-6 it lets the bias estimate follow at about (qb/σn²)^½ = 0.01 rad/s.
  T bias_walk_floor_m2_s5 = T(1e-10);
  T bias_prior_m_s2 = T(0.05);      // 1σ of the unknown turn-on bias
  T default_omega_p_rad_s = T(0.63), default_amplitude_m = T(1);  // the model until a spectrum is measured
  // The power-on bank (PowerOnModels > 1): the default model's estimate beside those of the same
  // shape at the default ωp times spread^±1 (Tp 18 and 5.6 s), run from power-on; the switch to
  // the first fitted model maps from the one nearest its ωp (power_on_bank.h's rule). 0 or 1: none.
  T power_on_model_spread = T(1.8);
  T jonswap_gamma = T(3.3);         // the default model's shape, and the cold start of every fit
  std::size_t redesign_every = 4;   // estimates between re-designs once settled (4: 128 s), unless the sea jumps
  T jump_fraction = T(0.1);         // ωp by this, or Ap by twice this: re-design at once
  T fit_error_limit = T(2);          // RMS log error (set_fit_error): 0.3–1.5 on every scenario, measured
  T refit_ratio = T(1.3);           // once settled, fit again only when the model's error has grown by this since adopted
  std::size_t cold_starts = 3;      // starts of a cold fit (young spectra, a jump)
  T switch_gain = T(1.5);           // a new model must cut the fit's error by this factor to take over (unless the sea jumped)
  T time_varying_max_s = T(900);    // the time-varying gain's longest run
  T bias_settle_factor = T(4);      // steady again when P's bias variance is within this of the steady one
  // heave_settling clears at a 1σ below this × max(5 cm, 5 % Ap). At 0.5 it never cleared on
  // long-swell at Tp 16 s or bimodal (1σ about 3 cm against 6.3 cm), whose RMS is inside that.
  T firm_fraction = T(0.75);
  T bias_step_firm_s = T(20);       // heave_bias_step stays at least this long after a detection
  T innovation_test_sigmas = T(5);
  T innovation_gate = T(2);
  T grow_window_s = T(3);           // watch_innovations: their variance over this
  T grow_ratio = T(6);              // beyond this × the model's, the sea has outgrown the model
  bool adapt = true;                // false: the model stays the default's (or use_model's)
  // true: step() does not fit or solve. It hands each re-design (the fits and the Riccati
  // solve: 10⁷ instructions on an M7, 3·10⁸ on an M4F in software double) to
  // run_pending_design(), which a lower-priority context calls (design_handoff.h), and the
  // result takes over at the first step() after it is ready. false: step() runs it at once.
  bool background_design = false;
  SeaStateOptions<T> sea;           // sample_rate_hz and sigma2 are taken from above
  BiasStepOptions<T> bias_steps;
  SeaModelFitOptions fit;
};

// PowerOnModels: the power-on bank's models (ObserverOptions::power_on_model_spread), 1 for
// none (10.3 kB and a time-varying Kalman step a sample each, until the first fit).
template <class T, std::size_t N = 2048, std::size_t ReplaySamples = 2048, std::size_t PowerOnModels = 3>
class HeaveObserver {
  static constexpr std::size_t n = ObserverDesign::states, ns = ObserverDesign::sea_states, Nodes = observer_nodes;
  // Estimates re-designed at every spectrum (provisional ones, then the first full windows).
  static constexpr std::size_t young_estimates = 8;
  static constexpr std::size_t snapshot_every = 64, snapshots = ReplaySamples / snapshot_every;
  static_assert(ReplaySamples % snapshot_every == 0 && snapshots >= 2, "HeaveObserver: ReplaySamples a multiple of 64, ≥ 128");

 public:
  explicit HeaveObserver(const ObserverOptions<T>& options) noexcept
      : o_(with_sea_rate_and_noise(options)),
        screen_({o_.saturation_m_s2, o_.stuck_limit_samples, o_.spike_limit_m_s2}, o_.sigma2, o_.sample_rate_hz),
        estimator_(o_.sea) {
    reset();
  }

  // Not while run_pending_design() runs: call it from the same context, or with the worker held.
  void reset() noexcept {
    handoff_.set(DesignHandoff::idle);
    estimator_.reset();
    screen_.reset();
    detector_.configure(o_.bias_steps, o_.sample_rate_hz, o_.sigma2);
    design_options_.sample_rate_hz = double(o_.sample_rate_hz);
    design_options_.sigma2 = double(o_.sigma2);
    design_options_.bias_walk_m2_s5 = std::fmax(double(o_.bias_walk_m2_s5), double(o_.bias_walk_floor_m2_s5));
    shape_ = jonswap_shape_for(double(o_.jonswap_gamma));
    SeaModel m = shape_at(shape_, double(o_.default_omega_p_rad_s), 1.0);
    ObserverDesign d = design_observer(m, design_options_);
    if (d.valid && d.heave_rms_m > 0.0) {  // scaled to the default amplitude
      m.log_gain += 0.5 * std::log(amplitude_variance_scale(double(o_.default_amplitude_m), d.heave_rms_m));
      d = design_observer(m, design_options_);
    }
    model_ = m;
    adopt(d);
    for (double& v : x_) v = 0.0;
    for (T& v : xt_) v = T(0);
    start_time_varying(double(o_.bias_prior_m_s2) * double(o_.bias_prior_m_s2), true);
    samples_ = consecutive_ = rejected_ = estimates_used_ = fits_ = 0;
    bias_steps_detected_ = 0;
    last_bias_step_m_s2_ = last_bias_step_sample_ = T(0);
    measured_model_ = full_window_model_ = refused_ = misfit_ = false;
    fit_error_ = adopted_misfit_ = HUGE_VAL;
    bias_step_left_ = 0;
    snapshot_count_ = 0;
    sea_growths_ = 0;
    grow_alpha_ = 1.0 / std::fmax(1.0, double(o_.grow_window_s) * double(o_.sample_rate_hz));
    grow_wait_samples_ = std::size_t(2.0 / grow_alpha_);
    designed_omega_p_ = double(o_.default_omega_p_rad_s), designed_amplitude_ = double(o_.default_amplitude_m);
    start_bank();
  }

  AdaptiveOutput<T> step(T a_z) noexcept {
    if (handoff_.state() == DesignHandoff::ready) {  // a background re-design, done
      finish_job();
      handoff_.set(DesignHandoff::idle);
    }
    const T u = a_z - o_.gravity_m_s2;
    unsigned status = 0;
    const SampleVerdict verdict = screen_.check(a_z, u);
    const bool good = verdict == SampleVerdict::ok;
    ring_[samples_ % ReplaySamples] = good ? u : T(NAN);
    if (samples_ % snapshot_every == 0) take_snapshot();
    T estimator_input = u;
    if (!good) {
      if (verdict == SampleVerdict::stuck) status |= heave_sensor_stuck;
      if (verdict == SampleVerdict::spike) status |= heave_spike;
      if (verdict == SampleVerdict::saturated) status |= heave_saturated;
      status |= heave_sample_rejected;
      ++rejected_;
      if (++consecutive_ > o_.gap_limit_samples) status |= heave_gap;
      if (!time_varying_) start_time_varying(P_(n - 1, n - 1), false);  // P grows through the gap
      detector_.restart_window();
      estimator_input = T(predicted_acceleration());  // the model's own acceleration stands in
    } else {
      if (consecutive_ >= 10) recovering_ = true;  // a gap's end: the time-varying gain re-acquires
      consecutive_ = 0;
    }
    const T innovation = advance(good ? u : T(0), good, samples_);
    if constexpr (PowerOnModels > 1)  // the default model is the observer's own until the first fit
      if (bank_.running()) bank_.step_others(double(u), good, true);
    if (good) watch_innovations(innovation);
    if (good) {
      const BiasStepDetection<T> d = detector_.add(u);
      if (d.detected) bias_step(d);
      else if (o_.bias_steps.enabled) {
        const BiasStepDetection<T> small = step_test_.add(innovation);
        if (small.detected) {
          detector_.restart_window();  // the step is in its window too: it must not find it again
          bias_step(small);
        }
      }
    } else {
      step_test_.restart();
    }
    if (estimator_.add(estimator_input)) on_estimate();
    ++samples_;
    T heave = T(0), rate = T(0);
    heave = gains_.heave(xt_), rate = gains_.rate(xt_);
    if (!std::isfinite(heave) || !std::isfinite(rate)) {  // last resort: start again from the prior
      for (double& v : x_) v = 0.0;
      for (T& v : xt_) v = T(0);
      start_time_varying(double(o_.bias_prior_m_s2) * double(o_.bias_prior_m_s2), true);
      heave = rate = T(0);
    }
    if (bias_step_left_ > 0) --bias_step_left_, status |= heave_bias_step;
    else if (bias_step_open_ && time_varying_) status |= heave_bias_step;
    else bias_step_open_ = false;
    if (settling()) status |= heave_settling;
    if (time_varying_ && consecutive_ == 0 && recovering_) status |= heave_recovering;
    if (!time_varying_) recovering_ = false;
    const unsigned sea = estimator_.status();
    if (sea & sea_state_calm) status |= heave_calm_sea;
    if (refused_) status |= heave_design_refused;
    if (misfit_) status |= heave_model_misfit;
    return {heave, rate, status};
  }

  // Runs on `m` from now on, as a re-design would (bumpless); with adapt false it stays.
  bool use_model(const SeaModel& m) noexcept {
    const ObserverDesign d = design_observer(m, design_options_);
    if (!d.valid) return false;
    switch_to(m, d);
    measured_model_ = full_window_model_ = true;
    return true;
  }

  // With background_design: a re-design is waiting for run_pending_design().
  bool design_pending() const noexcept { return handoff_.state() == DesignHandoff::requested; }
  // The worker's side: runs the waiting re-design, if any (fits and the Riccati solve; no
  // heap, no exceptions), and returns whether it ran one. It touches only the job and the
  // fitter, so step() may interrupt it at any point.
  bool run_pending_design() noexcept {
    if (handoff_.state() != DesignHandoff::requested) return false;
    run_job();
    handoff_.set(DesignHandoff::ready);
    return true;
  }

  // Feeds `listener` from now on: the design in use at once, then every sample and design.
  void attach(ObserverListener<T>& listener) noexcept {
    listener.next_listener = listeners_;
    listeners_ = &listener;
    listener.on_design(design_);
  }

  // What the delayed output (delayed_heave.h) and the harness read, as from AdaptiveHeaveFilter.
  const SeaStateEstimator<T, N>& sea_state_estimator() const noexcept { return estimator_; }
  const ObserverOptions<T>& options() const noexcept { return o_; }
  std::size_t rejected_samples() const noexcept { return rejected_; }
  std::size_t bias_steps_detected() const noexcept { return bias_steps_detected_; }
  T last_bias_step_m_s2() const noexcept { return last_bias_step_m_s2_; }
  T last_bias_step_sample() const noexcept { return last_bias_step_sample_; }
  T omega_p_rad_s() const noexcept { return estimator_.omega_p_rad_s(); }
  T amplitude_m() const noexcept { return estimator_.amplitude_m(); }
  T bias_estimate_m_s2() const noexcept { return xt_[n - 1]; }
  // The fitted model, its design, and the fit's RMS log spectral error against the latest
  // spectrum (set_fit_error; inf before the first fit).
  const SeaModel& model() const noexcept { return model_; }
  const ObserverDesign& design() const noexcept { return design_; }
  double fit_error() const noexcept { return fit_error_; }
  std::size_t fits() const noexcept { return fits_; }
  std::size_t sea_growths() const noexcept { return sea_growths_; }  // watch_innovations' re-scalings
  // 1σ of the heave estimate the filter's own covariance gives [m].
  double heave_sd_m() const noexcept { return time_varying_ ? std::sqrt(std::fmax(heave_var_, 0.0)) : design_.heave_sd_m; }
  bool time_varying() const noexcept { return time_varying_; }

 private:
  static ObserverOptions<T> with_sea_rate_and_noise(ObserverOptions<T> o) noexcept {
    o.sea.sample_rate_hz = o.sample_rate_hz;
    o.sea.sigma2 = o.sigma2;
    o.sea.default_omega_p_rad_s = o.default_omega_p_rad_s;
    o.sea.default_amplitude_m = o.default_amplitude_m;
    return o;
  }

  static double quadratic(const double (&c)[n], const ObserverDesign::Square& P) noexcept {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) s += c[i] * P(i, j) * c[j];
    return s;
  }
  // The posterior covariance: P while time-varying, else the steady P⁻ − P⁻Hᵀ H P⁻ / (H P⁻ Hᵀ + R).
  ObserverDesign::Square P_post() const noexcept {
    if (time_varying_) return P_;
    const Matrix<n, 1> ph = design_.P_prior * transpose(design_.H);
    const double s = (design_.H * ph)(0, 0) + design_.R;
    return design_.P_prior + (-1.0 / s) * (ph * transpose(ph));
  }

  // signature: the design's step signature when it was computed with it (a job's), else here.
  void adopt(const ObserverDesign& d, const typename InnovationStepTest<T>::Signature* signature = nullptr) noexcept {
    design_ = d;
    gains_.set(d);
    if (signature) step_test_.configure(*signature, double(o_.sample_rate_hz), step_test_options());
    else step_test_.configure(d, double(o_.sample_rate_hz), step_test_options());
    innovation_var_ = (d.H * d.P_prior * transpose(d.H))(0, 0) + d.R;
    fast_var_ = 0.0;
    fast_samples_ = 0;
    for (std::size_t i = 0; i < n; ++i) {
      cp_d_[i] = d.Cp(0, i), h_d_[i] = d.H(0, i);
    }
    designed_amplitude_m_ = std::sqrt(2.0) * d.heave_rms_m;
    snapshot_count_ = 0;  // the states mean other things now
    for (ObserverListener<T>* l = listeners_; l; l = l->next_listener) l->on_design(d);
  }

  void start_time_varying(double bias_var, bool from_prior) noexcept {
    if (from_prior) {
      P_ = ObserverDesign::Square::zero();
      for (std::size_t i = 0; i < ns; ++i)
        for (std::size_t j = 0; j < ns; ++j) P_(i, j) = design_.sea_covariance(i, j);
    } else {
      P_ = design_.P_prior;
    }
    P_(n - 1, n - 1) = std::fmax(bias_var, design_.P_prior(n - 1, n - 1));
    for (std::size_t i = 0; i < n; ++i) x_[i] = double(xt_[i]);
    time_varying_ = true;
    time_varying_samples_ = 0;
    heave_var_ = quadratic(cp_d_, P_);
    switching_ = false;
  }

  double predicted_acceleration() const noexcept {
    double a = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double row = 0.0;
      for (std::size_t j = 0; j < n; ++j) row += double(gains_.phi(i, j)) * double(xt_[j]);
      a += h_d_[i] * row;
    }
    return a;
  }

  // One sample: predict, and update with u when it is good.
  // One sample: predict, and update with u when it is good; the innovation is returned
  // (NaN while the gain is time-varying: the step test's signature is the steady gain's).
  T advance(T u, bool good, std::size_t index) noexcept {
    const bool steady = !time_varying_;
    const T innovation = steady ? gains_.step(xt_, u, good) : T(advance_time_varying(double(u), good));
    if (listeners_) {
      // A time-varying gain whose heave variance is near the steady one (a lone rejected
      // sample, most switches) is as good as steady for a listener's sums.
      const double steady_var = design_.heave_sd_m * design_.heave_sd_m;
      const bool firm = full_window_model_ && (steady || heave_var_ <= 1.2 * steady_var);
      const T heave = gains_.heave(xt_);
      for (ObserverListener<T>* l = listeners_; l; l = l->next_listener) l->on_sample(index, heave, innovation, firm);
    }
    return steady ? innovation : T(NAN);
  }

  // In double: x and P, the gain from P. P stays exactly symmetric: its propagation and its
  // update are computed on the upper triangle and mirrored.
  double advance_time_varying(double u, bool good) noexcept {
    const double innovation = TimeVaryingKalman::step(design_, h_d_, x_, P_, workspace_, u, good);
    for (std::size_t i = 0; i < n; ++i) xt_[i] = T(x_[i]);
    ++time_varying_samples_;
    // Steady again once P is: every sea state's variance within 20 % of the steady one (the
    // heave's alone comes down in seconds while directions it does not see stay wrong and
    // ring later), the bias's within bias_settle_factor, or after time_varying_max_s.
    if ((time_varying_samples_ % 16) == 0) heave_var_ = quadratic(cp_d_, P_);  // for heave_settling
    if (good && (time_varying_samples_ % 16) == 0) {
      bool there = P_(n - 1, n - 1) <= double(o_.bias_settle_factor) * design_.P_prior(n - 1, n - 1);
      for (std::size_t i = 0; i < ns && there; ++i) there = P_(i, i) <= 1.2 * design_.P_prior(i, i);
      if (there || double(time_varying_samples_) > double(o_.time_varying_max_s) * double(o_.sample_rate_hz)) time_varying_ = false;
      if (!all_finite(P_)) time_varying_ = false;
    }
    return innovation;
  }

  InnovationStepOptions step_test_options() const noexcept {
    InnovationStepOptions t;
    t.sigmas = double(o_.innovation_test_sigmas);
    t.gate = double(o_.innovation_gate);
    t.learn_s = double(o_.bias_steps.learn_s);
    t.scale_time_constant_s = double(o_.bias_steps.scale_time_constant_s);
    t.min_step_m_s2 = double(o_.bias_steps.min_step_m_s2);
    return t;
  }

  // A sea bigger than the model: the spectrum estimate averages over minutes, and a model of
  // the calm before a storm takes its waves for noise (10 m of error for 100 s when a calm sea
  // turned into Hs 8 m within 10 s, measured). When the innovations' variance over the last
  // few seconds passes grow_ratio × the variance the model predicts (H P Hᵀ + R), the model is
  // scaled up by the ratio at once (its shape kept) and re-designed, the time-varying gain
  // taking over from the conditional mean; the next spectra refit it.
  void watch_innovations(T innovation) noexcept {
    if (!std::isfinite(innovation) || !o_.adapt) return;
    const double v = double(innovation), a = grow_alpha_;
    fast_var_ += a * (v * v - fast_var_);
    if (++fast_samples_ < grow_wait_samples_) return;  // two windows of data first
    if (!(fast_var_ > double(o_.grow_ratio) * innovation_var_)) return;
    // Within the sample even with background_design: here seconds count. The growth's design
    // handed to the worker 4 s late, the default model's waterbed (error gain 2 at half its
    // peak) had grown a 3-m error by then, and the switch carried it for 30 s (realistic-mems
    // at Tp 20 s: power-on peak 8 m against 2.3 m, measured). It is the Riccati solve alone.
    if (handoff_.state() == DesignHandoff::requested) return;  // the worker holds the job: asked again next sample
    SeaModel m = model_;
    m.log_gain += 0.5 * std::log(fast_var_ / innovation_var_);
    const ObserverDesign d = design_observer(m, design_options_);
    if (!d.valid) return;
    ++sea_growths_;
    switch_to(m, d);
  }

  void take_snapshot() noexcept {
    Snapshot& s = snapshot_[(samples_ / snapshot_every) % snapshots];
    for (std::size_t i = 0; i < n; ++i) s.x[i] = xt_[i];
    s.sample = samples_;
    if (snapshot_count_ < snapshots) ++snapshot_count_;
  }

  // A detected step: back to the last snapshot before it, the step added to the bias
  // there, the samples since run again with the steady gain; then the time-varying gain
  // with the step's own variance on the bias, to refine it.
  void bias_step(const BiasStepDetection<T>& d) noexcept {
    estimator_.note_bias_step();
    ++bias_steps_detected_;
    step_test_.restart();  // its innovations carry the step
    last_bias_step_m_s2_ = d.size_m_s2;
    const double since = std::fmax(0.0, double(d.samples_since_step));
    const std::size_t back = std::size_t(std::lround(since));
    last_bias_step_sample_ = T(double(samples_) - since);
    bias_step_left_ = std::size_t(double(o_.bias_step_firm_s) * double(o_.sample_rate_hz));
    bias_step_open_ = true;
    const std::size_t now = samples_ + 1;  // samples already filtered, this one included
    const std::size_t step_at = now > back ? now - back : 0;
    const Snapshot* from = nullptr;
    for (std::size_t k = 0; k < snapshot_count_; ++k) {
      const Snapshot& s = snapshot_[k];
      if (s.sample <= step_at && now - s.sample <= ReplaySamples && (!from || s.sample > from->sample)) from = &s;
    }
    // The size is uncertain by its own σ and, at least, by half itself (the innovation test's
    // size read 2.2× the truth once, measured): the replay is time-varying from the snapshot,
    // so the samples since the step refine it, rather than the step taken as given.
    const double size = double(d.size_m_s2), sd = double(d.size_sd_m_s2);
    const double size_var = std::fmax(sd * sd, 0.25 * size * size);
    if (!from) {  // too long ago to replay: the bias state takes the step from now
      xt_[n - 1] += d.size_m_s2;
      start_time_varying((time_varying_ ? P_(n - 1, n - 1) : 0.0) + size_var, false);
      return;
    }
    const ObserverDesign::Square P = P_post();
    for (std::size_t i = 0; i < n; ++i) xt_[i] = from->x[i];
    start_time_varying(0.0, false);
    P_ = P;
    P_(n - 1, n - 1) += size_var;
    for (std::size_t j = from->sample; j < now; ++j) {
      if (j == step_at) xt_[n - 1] += d.size_m_s2, x_[n - 1] += size;
      const T v = ring_[j % ReplaySamples];
      advance(std::isfinite(v) ? v : T(0), std::isfinite(v), j);
    }
    if (step_at >= now) xt_[n - 1] += d.size_m_s2, x_[n - 1] += size;
    if (!time_varying_) start_time_varying(design_.P_prior(n - 1, n - 1) + size_var, false);
  }

  void on_estimate() noexcept {
    ++estimates_used_;
    if (!o_.adapt) return;
    const double omega_p = double(estimator_.omega_p_rad_s()), amplitude = double(estimator_.amplitude_m());
    if (estimator_.status() & sea_state_calm) return;  // hold the model of the last sea seen
    const bool young = estimates_used_ <= young_estimates, jumped = std::fabs(omega_p - designed_omega_p_) > double(o_.jump_fraction) * designed_omega_p_ ||
                                                      std::fabs(amplitude - designed_amplitude_) > 2.0 * double(o_.jump_fraction) * designed_amplitude_;
    if (!young && !jumped && o_.redesign_every > 1 && estimates_used_ % o_.redesign_every != 0) return;
    if (handoff_.state() != DesignHandoff::idle) return;  // the last one still in the background: this spectrum is skipped
    DesignJob& j = job_;
    j.full_window = estimator_.spectrum_window_samples() == N;
    if (!measured_nodes(estimator_, omega_p, double(o_.sigma2), double(o_.sea.omega_min_rad_s), j.nodes)) {
      j.outcome = DesignJob::nothing, j.fitted = false;
      return finish_job();
    }
    j.omega_p = omega_p, j.amplitude = amplitude;
    j.keep_possible = measured_model_ && !jumped;  // a model to keep, on the sea it was fitted to
    j.warm = j.keep_possible && estimates_used_ > young_estimates;
    j.model = model_;
    j.adopted_misfit = adopted_misfit_;
    submit_job();
  }

  // The fit's own measure, as an RMS of ln(model/measured) over the band (floor included):
  // what the fit minimizes, and the one that stays meaningful on a noisy periodogram (the
  // plain relative error of a good fit there reads 0.4–0.6, measured).
  void set_fit_error(const SeaModelFitResult& r) noexcept {
    fit_error_ = std::sqrt(r.misfit);
    misfit_ = !(fit_error_ <= double(o_.fit_error_limit));
  }

  // A re-design in three parts: the job filled in step() (the spectrum's nodes, the sea
  // state, the model in use), its run (observer_redesign.h: the fits and the Riccati solve,
  // all the cost), and finish_job in step() (the switch). The run reads the job, the fitter
  // and what reset() set, nothing step() changes, so it may run in the background.
  using DesignJob = ObserverRedesign<T, Nodes>;
  RedesignSettings redesign_settings() const noexcept {
    return {o_.fit, double(o_.refit_ratio), double(o_.switch_gain), o_.cold_starts, double(o_.sample_rate_hz), design_options_, shape_};
  }

  void submit_job() noexcept {
    if (o_.background_design) return handoff_.set(DesignHandoff::requested);
    run_job();
    finish_job();
  }

  void run_job() noexcept { job_.run(fitter_, redesign_settings()); }

  void finish_job() noexcept {
    const DesignJob& j = job_;
    if (j.fitted) ++fits_;
    if (j.outcome == DesignJob::keep) set_fit_error(j.fit);
    if (j.outcome == DesignJob::refuse) refused_ = true;
    if (j.outcome == DesignJob::adopt) {
      refused_ = false;
      set_fit_error(j.fit);
      switch_to(j.model, j.design, &j.signature, first_fit_source(j.omega_p));
      stop_bank();
      // A fall-back is no fit to keep unrefitted (the warm path keeps a model that fits as
      // well as when adopted): each later spectrum is fitted again.
      adopted_misfit_ = j.shape_fallback ? 0.0 : j.fit.misfit;
      measured_model_ = true;
      designed_omega_p_ = j.omega_p, designed_amplitude_ = j.amplitude;
    }
    // The model in use has met a full window's spectrum (switched to its fit, or kept as
    // fitting it): from here its own 1σ is evidence for heave_settling.
    if (measured_model_ && !refused_ && j.full_window) full_window_model_ = true;
  }

  // Bumpless (observer_switch.h): the new design's state from the old filter's heave, rate
  // and acceleration (or a power-on model's: `from`), into `x`; its sea covariance given them
  // into `conditional`; the bias's variance into bias_var.
  bool map_state(const ObserverDesign& d, T (&x)[n], Matrix<ns, ns>& conditional, double& bias_var,
                 const PowerOnEstimate* from) const noexcept {
    const ObserverDesign& old = from ? from->design() : design_;
    Matrix<3, n> old_rows;
    for (std::size_t i = 0; i < n; ++i) old_rows(0, i) = old.Cp(0, i), old_rows(1, i) = old.Cv(0, i), old_rows(2, i) = i < ns ? old.H(0, i) : 0.0;
    if (!from) {
      bias_var = P_post()(n - 1, n - 1);
      return map_observer_state(old_rows, xt_, P_post(), d, x, conditional);
    }
    T old_x[n];
    for (std::size_t i = 0; i < n; ++i) old_x[i] = T(from->state()[i]);
    bias_var = from->covariance()(n - 1, n - 1);
    return map_observer_state(old_rows, old_x, from->covariance(), d, x, conditional);
  }

  void switch_to(const SeaModel& m, const ObserverDesign& d, const typename InnovationStepTest<T>::Signature* signature = nullptr,
                 const PowerOnEstimate* from = nullptr) noexcept {
    T x[n];
    Matrix<ns, ns> conditional;
    double bias_var = 0.0;
    const bool mapped = map_state(d, x, conditional, bias_var, from);
    model_ = m;
    adopt(d, signature);
    for (std::size_t i = 0; i < n; ++i) xt_[i] = x[i];
    start_time_varying(bias_var, true);  // P: the sea's stationary covariance, made conditional below
    switching_ = true;
    if (!mapped) return;
    for (std::size_t i = 0; i < ns; ++i)
      for (std::size_t j = 0; j < ns; ++j) P_(i, j) = conditional(i, j);
    symmetrize(P_);
  }

  // The power-on bank. The default model's estimate is the observer's own until the first fit;
  // its own 1σ holds only on the default sea. On a long swell it misreads the heave (acceleration
  // weighs the swell by ω⁴, and a model at Tp 10 s takes an 18-s swell's for less heave) without
  // its innovations telling (they are the sensor's noise), and mapped from it, the first fitted
  // model started metres off: 3.5 m at 70 s on an 18-s swell at σn² 1e-5, where the other
  // families peak at 1.8 m (measured). The bank's models have run since power-on; the first
  // fit's ωp chooses among them, as the highpass families' bank does (power_on_bank.h).
  void start_bank() noexcept {
    if constexpr (PowerOnModels > 1) {
      bank_.stop();
      if (!o_.adapt || !(o_.power_on_model_spread > T(1))) return;
      PowerOnOptions p;
      p.sample_rate_hz = double(o_.sample_rate_hz), p.sigma2 = double(o_.sigma2);
      p.omega_p_rad_s = double(o_.default_omega_p_rad_s), p.amplitude_m = double(o_.default_amplitude_m);
      p.gamma = double(o_.jonswap_gamma);
      p.bias_prior_m_s2 = double(o_.bias_prior_m_s2), p.bias_walk_m2_s5 = design_options_.bias_walk_m2_s5;
      bank_.configure(p, double(o_.power_on_model_spread));
      bank_.start();
    }
  }
  void stop_bank() noexcept {
    if constexpr (PowerOnModels > 1) bank_.stop();
  }
  // For the first fitted model, the bank's model nearest its ωp, unless that is the default's
  // (the observer's own) or has stopped; null: the observer's own state.
  const PowerOnEstimate* first_fit_source(double omega_p) const noexcept {
    if constexpr (PowerOnModels > 1) {
      if (!bank_.running() || measured_model_) return nullptr;
      const std::size_t k = bank_.nearest_model(omega_p);
      if (k >= PowerOnModels || k == PowerOnBank<PowerOnModels>::default_model || !bank_.model(k).running()) return nullptr;
      return &bank_.model(k);
    }
    (void)omega_p;
    return nullptr;
  }

  // A switch's time-varying gain does not count: the estimate is carried across (bumpless),
  // and only the directions it could not carry are learnt again (counting it, realistic-mems
  // at Tp 20 s was settling until 3160 s of its 3600, measured).
  bool settling() const noexcept {
    // A provisional spectrum's model: its own 1σ is not evidence yet. A model held (adapt
    // false) is the caller's, and its 1σ the evidence there is.
    if (o_.adapt && !full_window_model_) return true;
    const double tolerance = std::fmax(0.05, 0.05 * designed_amplitude_m_);
    return (switching_ ? design_.heave_sd_m : heave_sd_m()) > double(o_.firm_fraction) * tolerance;
  }

  struct Snapshot {
    T x[n];
    std::size_t sample = 0;
  };

  struct NoBank {};
  ObserverOptions<T> o_;
  SampleScreen<T> screen_;
  SeaStateEstimator<T, N> estimator_;
  BiasStepDetector<T> detector_;
  SeaModelFitter<Nodes> fitter_;
  DesignJob job_;
  DesignHandoff handoff_;
  ObserverDesignOptions design_options_;
  SeaModel shape_, model_;
  ObserverDesign design_;
  SteadyKalman<T, n> gains_;
  ObserverListener<T>* listeners_ = nullptr;
  double cp_d_[n] = {}, h_d_[n] = {};
  T xt_[n] = {};             // the state the output is read from
  double x_[n] = {};         // the state in double while the gain is time-varying
  ObserverDesign::Square P_ = ObserverDesign::Square::zero();  // posterior covariance while time-varying
  bool time_varying_ = true, recovering_ = false, switching_ = false;  // switching_: the time-varying gain is a switch's
  std::size_t time_varying_samples_ = 0;
  double designed_amplitude_m_ = 1.0, heave_var_ = 0.0;
  double workspace_[n][n] = {};  // the time-varying step's Φ P
  InnovationStepTest<T> step_test_;
  double innovation_var_ = 1.0, fast_var_ = 0.0;  // watch_innovations
  std::size_t fast_samples_ = 0, sea_growths_ = 0;
  double grow_alpha_ = 1.0 / 300.0;       // 1 / (grow_window_s · fs), set at reset
  std::size_t grow_wait_samples_ = 600;   // two of those windows
  T ring_[ReplaySamples] = {};
  Snapshot snapshot_[snapshots] = {};
  std::size_t snapshot_count_ = 0;
  std::size_t samples_ = 0, consecutive_ = 0, rejected_ = 0, estimates_used_ = 0, fits_ = 0;
  std::size_t bias_steps_detected_ = 0, bias_step_left_ = 0;
  bool bias_step_open_ = false;
  T last_bias_step_m_s2_ = T(0), last_bias_step_sample_ = T(0);
  bool measured_model_ = false, full_window_model_ = false, refused_ = false, misfit_ = false;
  double fit_error_ = HUGE_VAL, adopted_misfit_ = HUGE_VAL;
  double designed_omega_p_ = 0.63, designed_amplitude_ = 1.0;
  std::conditional_t<(PowerOnModels > 1), PowerOnBank<PowerOnModels>, NoBank> bank_;
};

}  // namespace heavekit::runtime
