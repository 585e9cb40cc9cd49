#pragma once
// The observer family: a Kalman filter on a model of the heave spectrum as it was measured,
// re-designed on the controller at the sea-state estimator's spectra (docs/observer.md).
//
//   a_z − g ─► sample screen ─┬─► sea-state estimator ─► S_η on 64 log nodes ─► fit F(s) (sea_model_fit.h)
//                             │                                   ─► Φ, Qd, Riccati gain (observer_design.h)
//                             └─► x⁻ = Φ x;  x = x⁻ + K (u − H x⁻) ─► heave Cp x, rate Cv x
//
// The state holds the sea (8) and the bias (1, a random walk): the turn-on bias, a step and
// slow drift are estimated, not filtered out, and no highpass waits for them to decay.
// Steady, K is the Riccati gain. From power-on, after a bias step and through a gap the gain
// is time-varying (P propagated in double) and returns to the steady one once P is there:
//   - power-on: x = 0, P = diag(the default sea's stationary covariance, bias_prior²);
//   - a bias step the detector reports (bias_step_detector.h) τ ago: the filter goes back to
//     the last snapshot before it, adds the step to the bias state there, and runs the
//     samples since again (a ring of them); P's bias variance is widened by the step's own;
//   - a rejected sample is no measurement: the prediction coasts as the model's wave,
//     decaying, and P grows, so the first good samples after a gap count for more.
// A new model takes over bumplessly: the new state is the conditional mean, under the new
// sea's stationary covariance, given the old estimate of heave, heave rate and acceleration.
// No heap, no exceptions; fixed storage chosen at compile time.
#include <cmath>
#include <cstddef>

#include "heavekit/runtime/adaptive_heave_filter.h"
#include "heavekit/runtime/observer_design.h"
#include "heavekit/runtime/sea_model_fit.h"

namespace heavekit::runtime {

// Status: the HeaveStatus bits, and one of its own.
enum ObserverStatus : unsigned {
  heave_model_misfit = 1u << 13,  // the fitted spectrum is further than fit_error_limit from the measured one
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
  T jonswap_gamma = T(3.3);         // the default model's shape, and the cold start of every fit
  std::size_t redesign_every = 4;   // estimates between re-designs once settled (4: 128 s), unless the sea jumps
  T jump_fraction = T(0.1);         // ωp by this, or Ap by twice this: re-design at once
  T fit_error_limit = T(0.35);      // relative RMS spectral error beyond which heave_model_misfit is raised
  T time_varying_max_s = T(900);    // the time-varying gain's longest run
  T bias_settle_factor = T(4);      // steady again when P's bias variance is within this of the steady one
  T firm_fraction = T(0.5);
  T bias_step_firm_s = T(20);       // heave_bias_step stays at least this long after a detection         // heave_settling clears at a 1σ below this × max(5 cm, 5 % Ap)
  bool adapt = true;                // false: the model stays the default's (or use_model's)
  SeaStateOptions<T> sea;           // sample_rate_hz and sigma2 are taken from above
  BiasStepOptions<T> bias_steps;
  SeaModelFitOptions fit;
};

template <class T, std::size_t N = 2048, std::size_t ReplaySamples = 512>
class HeaveObserver {
  static constexpr std::size_t n = ObserverDesign::states, ns = ObserverDesign::sea_states, Nodes = 64;
  static constexpr std::size_t snapshot_every = 64, snapshots = ReplaySamples / snapshot_every;
  static_assert(ReplaySamples % snapshot_every == 0 && snapshots >= 2, "HeaveObserver: ReplaySamples a multiple of 64, ≥ 128");

 public:
  explicit HeaveObserver(const ObserverOptions<T>& options) noexcept
      : o_(with_sea_rate_and_noise(options)),
        screen_({o_.saturation_m_s2, o_.stuck_limit_samples, o_.spike_limit_m_s2}, o_.sigma2, o_.sample_rate_hz),
        estimator_(o_.sea) {
    reset();
  }

  void reset() noexcept {
    estimator_.reset();
    screen_.reset();
    detector_.configure(o_.bias_steps, o_.sample_rate_hz, o_.sigma2);
    design_options_.sample_rate_hz = double(o_.sample_rate_hz);
    design_options_.sigma2 = double(o_.sigma2);
    design_options_.bias_walk_m2_s5 = std::fmax(double(o_.bias_walk_m2_s5), double(o_.bias_walk_floor_m2_s5));
    shape_ = jonswap_shape(double(o_.jonswap_gamma));
    SeaModel m = shape_at(double(o_.default_omega_p_rad_s), 1.0);
    ObserverDesign d = design_observer(m, design_options_);
    if (d.valid && d.heave_rms_m > 0.0) {  // scaled to the default amplitude: Ap = √2 · RMS
      m.log_gain += std::log(double(o_.default_amplitude_m) / (std::sqrt(2.0) * d.heave_rms_m));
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
    measured_model_ = refused_ = misfit_ = false;
    fit_error_ = INFINITY;
    bias_step_left_ = 0;
    snapshot_count_ = 0;
    designed_omega_p_ = double(o_.default_omega_p_rad_s), designed_amplitude_ = double(o_.default_amplitude_m);
  }

  AdaptiveOutput<T> step(T a_z) noexcept {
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
    advance(good ? u : T(0), good);
    if (good) {
      const BiasStepDetection<T> d = detector_.add(u);
      if (d.detected) bias_step(d);
    }
    if (estimator_.add(estimator_input)) on_estimate();
    ++samples_;
    T heave = T(0), rate = T(0);
    for (std::size_t i = 0; i < n; ++i) heave += cp_[i] * xt_[i], rate += cv_[i] * xt_[i];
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
    measured_model_ = true;
    return true;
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
  // The fitted model, its design, and the fit's relative RMS spectral error (inf before the first fit).
  const SeaModel& model() const noexcept { return model_; }
  const ObserverDesign& design() const noexcept { return design_; }
  double fit_error() const noexcept { return fit_error_; }
  std::size_t fits() const noexcept { return fits_; }
  // 1σ of the heave estimate the filter's own covariance gives [m].
  double heave_sd_m() const noexcept { return std::sqrt(std::fmax(quadratic(cp_d_, P_post()), 0.0)); }
  bool time_varying() const noexcept { return time_varying_; }

  // The JONSWAP shape at ωp = 1 rad/s fitted by the runtime's own fitter from the design's
  // start with a generous budget: every cold fit starts from it, scaled to the measured peak.
  static SeaModel jonswap_shape(double gamma) noexcept {
    SpectrumNodes<Nodes> nodes;
    nodes.low_rad_s = 0.3, nodes.high_rad_s = 6.0;
    fill_log_nodes(nodes, [gamma](double w) {
      const double sigma = w <= 1.0 ? 0.07 : 0.09, r = std::exp(-(w - 1.0) * (w - 1.0) / (2.0 * sigma * sigma));
      return pi * std::pow(w, -5.0) * std::exp(-1.25 / (w * w * w * w)) * std::pow(gamma, r);
    });
    SeaModelFitter<Nodes> fitter;
    SeaModelFitOptions fo;
    fo.evaluations = 400;
    fo.floor_fraction = 1e-7;
    return fitter.fit(nodes, start_around_peak(1.0, nodes_peak(nodes)), fo).model;
  }

 private:
  static ObserverOptions<T> with_sea_rate_and_noise(ObserverOptions<T> o) noexcept {
    o.sea.sample_rate_hz = o.sample_rate_hz;
    o.sea.sigma2 = o.sigma2;
    o.sea.default_omega_p_rad_s = o.default_omega_p_rad_s;
    o.sea.default_amplitude_m = o.default_amplitude_m;
    return o;
  }

  template <class Density>
  static void fill_log_nodes(SpectrumNodes<Nodes>& nodes, Density density) noexcept {
    const double a = std::log(nodes.low_rad_s), b = std::log(nodes.high_rad_s);
    nodes.count = Nodes;
    for (std::size_t i = 0; i < Nodes; ++i) {
      const double w = std::exp(a + (b - a) * (double(i) + 0.5) / double(Nodes));
      nodes.omega[i] = w;
      nodes.weight[i] = std::exp(a + (b - a) * double(i + 1) / double(Nodes)) - std::exp(a + (b - a) * double(i) / double(Nodes));
      nodes.target[i] = density(w);
    }
  }

  static double nodes_peak(const SpectrumNodes<Nodes>& nodes) noexcept {
    double p = 0.0;
    for (std::size_t i = 0; i < nodes.count; ++i) p = std::fmax(p, nodes.target[i]);
    return p;
  }

  SeaModel shape_at(double omega_p, double peak_value) const noexcept {
    SeaModel m = shape_;
    const double log_scale = std::log(omega_p);
    for (int k = 0; k < SeaModel::pairs; ++k) m.log_omega[k] += log_scale;
    m.log_omega_zero += log_scale;
    m.log_gain = 0.0;
    m.log_gain = 0.5 * std::log(std::fmax(peak_value, 1e-300) / m.power(omega_p));
    return m;
  }

  static double quadratic(const double (&c)[n], const ObserverDesign::Square& P) noexcept {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) s += c[i] * P(i, j) * c[j];
    return s;
  }
  ObserverDesign::Square P_post() const noexcept { return time_varying_ ? P_ : design_.P_prior; }

  void adopt(const ObserverDesign& d) noexcept {
    design_ = d;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) phi_[i][j] = T(d.Phi(i, j));
      k_[i] = T(d.K(i, 0)), h_[i] = T(d.H(0, i)), cp_[i] = T(d.Cp(0, i)), cv_[i] = T(d.Cv(0, i));
      cp_d_[i] = d.Cp(0, i), h_d_[i] = d.H(0, i);
    }
    steady_heave_var_ = d.heave_sd_m * d.heave_sd_m;
    designed_amplitude_m_ = std::sqrt(2.0) * d.heave_rms_m;
    snapshot_count_ = 0;  // the states mean other things now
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
  }

  double predicted_acceleration() const noexcept {
    double a = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double row = 0.0;
      for (std::size_t j = 0; j < n; ++j) row += double(phi_[i][j]) * double(xt_[j]);
      a += h_d_[i] * row;
    }
    return a;
  }

  // One sample: predict, and update with u when it is good.
  void advance(T u, bool good) noexcept {
    if (time_varying_) return advance_time_varying(double(u), good);
    T next[n];
    for (std::size_t i = 0; i < n; ++i) {
      T s = T(0);
      for (std::size_t j = 0; j < n; ++j) s += phi_[i][j] * xt_[j];
      next[i] = s;
    }
    if (good) {
      T innovation = u;
      for (std::size_t i = 0; i < n; ++i) innovation -= h_[i] * next[i];
      for (std::size_t i = 0; i < n; ++i) next[i] += k_[i] * innovation;
    }
    for (std::size_t i = 0; i < n; ++i) xt_[i] = next[i];
  }

  // In double: x and P, the gain from P (Joseph's form keeps P symmetric and positive).
  void advance_time_varying(double u, bool good) noexcept {
    double next[n];
    for (std::size_t i = 0; i < n; ++i) {
      double s = 0.0;
      for (std::size_t j = 0; j < n; ++j) s += design_.Phi(i, j) * x_[j];
      next[i] = s;
    }
    P_ = design_.Phi * P_ * transpose(design_.Phi) + design_.Qd;
    if (good) {
      double ph[n], innovation = u, hph = design_.R;
      for (std::size_t i = 0; i < n; ++i) {
        ph[i] = 0.0;
        for (std::size_t j = 0; j < n; ++j) ph[i] += P_(i, j) * h_d_[j];
        innovation -= h_d_[i] * next[i];
        hph += h_d_[i] * ph[i];
      }
      for (std::size_t i = 0; i < n; ++i) next[i] += ph[i] / hph * innovation;
      for (std::size_t i = 0; i < n; ++i)  // P − PHᵀHP/S: exact for the optimal gain
        for (std::size_t j = 0; j < n; ++j) P_(i, j) -= ph[i] * ph[j] / hph;
      symmetrize(P_);
    }
    for (std::size_t i = 0; i < n; ++i) x_[i] = next[i], xt_[i] = T(next[i]);
    ++time_varying_samples_;
    // Steady again once P is: every sea state's variance within 20 % of the steady one (the
    // heave's alone comes down in seconds while directions it does not see stay wrong and
    // ring later), the bias's within bias_settle_factor, or after time_varying_max_s.
    if (good && (time_varying_samples_ % 16) == 0) {
      bool there = P_(n - 1, n - 1) <= double(o_.bias_settle_factor) * design_.P_prior(n - 1, n - 1);
      for (std::size_t i = 0; i < ns && there; ++i) there = P_(i, i) <= 1.2 * design_.P_prior(i, i);
      if (there || double(time_varying_samples_) > double(o_.time_varying_max_s) * double(o_.sample_rate_hz)) time_varying_ = false;
      if (!all_finite(P_)) time_varying_ = false;
    }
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
    ++bias_steps_detected_;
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
    const double size_var = double(d.size_sd_m_s2) * double(d.size_sd_m_s2);
    if (!from) {  // too long ago to replay: the bias state takes the step from now
      xt_[n - 1] += d.size_m_s2;
    } else {
      const bool was_time_varying = time_varying_;
      time_varying_ = false;
      for (std::size_t i = 0; i < n; ++i) xt_[i] = from->x[i];
      for (std::size_t j = from->sample; j < now; ++j) {
        if (j == step_at) xt_[n - 1] += d.size_m_s2;
        const T v = ring_[j % ReplaySamples];
        advance(std::isfinite(v) ? v : T(0), std::isfinite(v));
      }
      if (step_at >= now) xt_[n - 1] += d.size_m_s2;
      time_varying_ = was_time_varying;
    }
    start_time_varying((time_varying_ ? P_(n - 1, n - 1) : 0.0) + size_var, false);
  }

  void on_estimate() noexcept {
    ++estimates_used_;
    if (!o_.adapt) return;
    const double omega_p = double(estimator_.omega_p_rad_s()), amplitude = double(estimator_.amplitude_m());
    if (estimator_.status() & sea_state_calm) return;  // hold the model of the last sea seen
    const bool young = estimates_used_ <= 8, jumped = std::fabs(omega_p - designed_omega_p_) > double(o_.jump_fraction) * designed_omega_p_ ||
                                                      std::fabs(amplitude - designed_amplitude_) > 2.0 * double(o_.jump_fraction) * designed_amplitude_;
    if (!young && !jumped && o_.redesign_every > 1 && estimates_used_ % o_.redesign_every != 0) return;
    redesign(omega_p, amplitude, jumped);
  }

  // S_η on log nodes from the estimator's averaged acceleration spectrum: the anti-alias
  // undone, σn²/π (one-sided) removed, ÷ ω⁴; Φ = π S_η.
  bool measured_nodes(double omega_p, SpectrumNodes<Nodes>& nodes) const noexcept {
    const double dw = double(estimator_.bin_width_rad_s()), dt = double(estimator_.analysis_dt_s());
    const std::size_t length = estimator_.spectrum_window_samples() ? estimator_.spectrum_window_samples() : N;
    const double lowest = std::fmax(double(o_.sea.omega_min_rad_s), 6.0 * pi / (double(length) * dt));
    nodes.low_rad_s = std::fmax(lowest, 0.2 * omega_p);
    nodes.high_rad_s = std::fmin(6.0, std::fmax(6.0 * omega_p, 3.0));
    if (!(nodes.high_rad_s > 2.0 * nodes.low_rad_s)) return false;
    const auto& S = estimator_.acceleration_psd();
    const double noise = double(o_.sigma2) / pi, a = std::log(nodes.low_rad_s), b = std::log(nodes.high_rad_s);
    nodes.count = Nodes;
    for (std::size_t i = 0; i < Nodes; ++i) {
      const double lo = std::exp(a + (b - a) * double(i) / double(Nodes)), hi = std::exp(a + (b - a) * double(i + 1) / double(Nodes));
      const double w = std::sqrt(lo * hi);
      nodes.omega[i] = w, nodes.weight[i] = hi - lo;
      double sum = 0.0;
      std::size_t count = 0;
      for (std::size_t k = std::size_t(std::ceil(lo / dw)); double(k) * dw < hi && k < N / 2; ++k) sum += double(S[k]), ++count;
      double s_a;
      if (count) s_a = sum / double(count);
      else {  // a node narrower than a bin: between the two bins around it
        const double f = w / dw;
        const std::size_t k = std::size_t(f);
        if (k + 1 >= N / 2) return false;
        s_a = double(S[k]) + (f - double(k)) * (double(S[k + 1]) - double(S[k]));
      }
      const double l2 = std::norm(estimator_.anti_alias_response(w));
      nodes.target[i] = pi * std::fmax(0.0, s_a / std::fmax(l2, 1e-6) - noise) / (w * w * w * w);
    }
    return nodes_peak(nodes) > 0.0;
  }

  void redesign(double omega_p, double amplitude, bool jumped) noexcept {
    SpectrumNodes<Nodes> nodes;
    if (!measured_nodes(omega_p, nodes)) return;
    const double peak = nodes_peak(nodes);
    SeaModelFitResult best = fitter_.fit(nodes, shape_at(omega_p, peak), o_.fit);
    if (measured_model_ && !jumped) {  // warm: from the model in use as well
      const SeaModelFitResult warm = fitter_.fit(nodes, model_, o_.fit);
      if (warm.misfit < best.misfit) best = warm;
    }
    ++fits_;
    refused_ = !(best.misfit < INFINITY) || !(best.m0_ratio > 0.5 && best.m0_ratio < 2.0);
    if (refused_) return;
    const ObserverDesign d = design_observer(best.model, design_options_);
    if (!d.valid) {
      refused_ = true;
      return;
    }
    fit_error_ = best.spectrum_rel_rms_error;
    misfit_ = fit_error_ > double(o_.fit_error_limit);
    switch_to(best.model, d);
    measured_model_ = true;
    designed_omega_p_ = omega_p, designed_amplitude_ = amplitude;
  }

  // Bumpless: the new sea state is E[x | heave, rate, sea acceleration] under its stationary
  // covariance Σ: x = G m, G = Σ Cᵀ (C Σ Cᵀ)⁻¹, C the three rows, m the old filter's values;
  // its covariance Σ − G C Σ + G E Gᵀ (E: m's own error covariance, from the old filter's P)
  // starts the time-varying gain, which then learns fast what the mapping could not carry over
  // (a steady gain on the mapped state left 0.1–0.25 m for minutes at each switch, measured).
  void switch_to(const SeaModel& m, const ObserverDesign& d) noexcept {
    Matrix<3, n> old_rows;
    for (std::size_t i = 0; i < n; ++i)
      old_rows(0, i) = cp_d_[i], old_rows(1, i) = design_.Cv(0, i), old_rows(2, i) = i < ns ? h_d_[i] : 0.0;
    double values[3] = {0.0, 0.0, 0.0};
    for (int r = 0; r < 3; ++r)
      for (std::size_t i = 0; i < n; ++i) values[r] += old_rows(std::size_t(r), i) * double(xt_[i]);
    const Matrix<3, 3> E = old_rows * P_post() * transpose(old_rows);
    Matrix<3, ns> C;
    for (std::size_t j = 0; j < ns; ++j) C(0, j) = d.Cp(0, j), C(1, j) = d.Cv(0, j), C(2, j) = d.H(0, j);
    const Matrix<ns, 3> SC = d.sea_covariance * transpose(C);
    Matrix<3, ns> Gt = transpose(SC);  // Gᵀ = (C Σ Cᵀ)⁻¹ C Σ
    const bool mapped = solve(C * SC, Gt);
    const double bias = double(xt_[n - 1]), bias_var = P_post()(n - 1, n - 1);
    model_ = m;
    adopt(d);
    for (std::size_t i = 0; i < ns; ++i) {
      double s = 0.0;
      if (mapped)
        for (int k = 0; k < 3; ++k) s += Gt(std::size_t(k), i) * values[k];
      xt_[i] = T(s);
    }
    xt_[n - 1] = T(bias);
    start_time_varying(bias_var, true);  // P: the sea's stationary covariance, made conditional below
    if (!mapped) return;
    const Matrix<ns, 3> G = transpose(Gt);
    const Matrix<ns, ns> conditional = d.sea_covariance + (-1.0) * (G * transpose(SC)) + G * E * Gt;
    for (std::size_t i = 0; i < ns; ++i)
      for (std::size_t j = 0; j < ns; ++j) P_(i, j) = conditional(i, j);
    symmetrize(P_);
  }

  bool settling() const noexcept {
    if (!measured_model_) return true;
    const double tolerance = std::fmax(0.05, 0.05 * designed_amplitude_m_);
    return heave_sd_m() > double(o_.firm_fraction) * tolerance;
  }

  struct Snapshot {
    T x[n];
    std::size_t sample = 0;
  };

  ObserverOptions<T> o_;
  SampleScreen<T> screen_;
  SeaStateEstimator<T, N> estimator_;
  BiasStepDetector<T> detector_;
  SeaModelFitter<Nodes> fitter_;
  ObserverDesignOptions design_options_;
  SeaModel shape_, model_;
  ObserverDesign design_;
  T phi_[n][n] = {}, k_[n] = {}, h_[n] = {}, cp_[n] = {}, cv_[n] = {};
  double cp_d_[n] = {}, h_d_[n] = {};
  T xt_[n] = {};             // the state the output is read from
  double x_[n] = {};         // the state in double while the gain is time-varying
  ObserverDesign::Square P_ = ObserverDesign::Square::zero();  // posterior covariance while time-varying
  bool time_varying_ = true, recovering_ = false;
  std::size_t time_varying_samples_ = 0;
  double steady_heave_var_ = 0.0, designed_amplitude_m_ = 1.0;
  T ring_[ReplaySamples] = {};
  Snapshot snapshot_[snapshots] = {};
  std::size_t snapshot_count_ = 0;
  std::size_t samples_ = 0, consecutive_ = 0, rejected_ = 0, estimates_used_ = 0, fits_ = 0;
  std::size_t bias_steps_detected_ = 0, bias_step_left_ = 0;
  bool bias_step_open_ = false;
  T last_bias_step_m_s2_ = T(0), last_bias_step_sample_ = T(0);
  bool measured_model_ = false, refused_ = false, misfit_ = false;
  double fit_error_ = INFINITY;
  double designed_omega_p_ = 0.63, designed_amplitude_ = 1.0;
};

}  // namespace heavekit::runtime
