// The observer family (runtime/heave_observer.h): its fit, its Riccati solve and its steady
// error against independent references (the plain Riccati recursion, the design side's
// Wiener limit of the same model), and its scores on simulated seas against the causal limit
// and the higher order.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>

#include "../tables/heave_higher_order.hpp"
#include "../tables/heave_tables.hpp"
#include "heavekit/runtime/heave_observer.h"
#include "heavekit/runtime/observer_switch.h"
#include "limit/wiener.h"
#include "observer_support.h"
#include "sim/evaluation.h"
#include "sim/events.h"
#include "sim/scenario.h"
#include "sea/spectra.h"

using namespace heavekit;

namespace {

double jonswap_phi(double w, double gamma) {  // π S at ωp = 1, as heave_observer.h fits it
  const double sigma = w <= 1.0 ? 0.07 : 0.09, r = std::exp(-(w - 1.0) * (w - 1.0) / (2.0 * sigma * sigma));
  return M_PI * std::pow(w, -5.0) * std::exp(-1.25 / std::pow(w, 4.0)) * std::pow(gamma, r);
}

}  // namespace

TEST_CASE("the runtime fit follows a JONSWAP spectrum over its flanks and tail, for γ 1 to 7") {
  for (double gamma : {1.0, 3.3, 7.0}) {
    const runtime::SeaModel m = runtime::jonswap_shape(gamma);
    // The fit is in log (sea_model_fit.h): the flanks count as much as the peak.
    double log_error = 0.0, weights = 0.0, m0_fit = 0.0, m0 = 0.0;
    for (double w = 0.7; w < 4.0; w *= 1.01) {
      const double t = jonswap_phi(w, gamma), f = m.power(w), dw = 0.01 * w;
      log_error += dw * std::pow(std::log(f / t), 2.0), weights += dw, m0_fit += dw * f, m0 += dw * t;
    }
    INFO("γ " << gamma);
    WARN("γ " << gamma << ": RMS log error " << std::sqrt(log_error / weights));
    CHECK(std::sqrt(log_error / weights) < 0.3);
    CHECK(m0_fit / m0 == Approx(1.0).margin(0.05));
    CHECK(m.power(3.0) / jonswap_phi(3.0, gamma) == Approx(1.0).margin(0.3));  // the tail, where a pure peak fit fails
  }
}

// A spectrum no fit of the model's form passes (observer_redesign.h): one narrow band, as a
// short window of a flume's narrow peak reads. With no model to keep, the re-design adopts the
// JONSWAP shape at the estimated ωp and Ap, not the model in use (the default sea's); with one,
// it keeps that.
TEST_CASE("a spectrum the fit cannot follow: the JONSWAP shape at the estimated sea, unless there is a model to keep") {
  using Job = runtime::ObserverRedesign<double, runtime::observer_nodes>;
  const double omega_p = 1.37, amplitude = 0.9;
  Job job;
  job.nodes.low_rad_s = 0.2 * omega_p, job.nodes.high_rad_s = 6.0;
  runtime::fill_log_nodes(job.nodes, [&](double w) { return std::fabs(w / omega_p - 1.0) < 0.02 ? 1.0 : 0.0; });
  job.omega_p = omega_p, job.amplitude = amplitude;
  runtime::RedesignSettings settings;
  settings.shape = runtime::jonswap_shape_default();
  const runtime::SeaModel in_use = runtime::shape_at(settings.shape, 0.63, 1.0);  // the default sea's
  job.model = in_use;
  runtime::SeaModelFitter<runtime::observer_nodes> fitter;
  job.run(fitter, settings);
  INFO("fit misfit " << job.fit.misfit << ", m0 ratio of the best fit refused");
  REQUIRE(job.outcome == Job::adopt);
  REQUIRE(job.design.valid);
  CHECK(job.shape_fallback);  // the observer refits it at the next spectrum, not keeps it as a fit
  // The adopted model is the shape moved to ωp, with the heave variance Ap²/2.
  CHECK(job.design.heave_rms_m == Approx(amplitude / std::sqrt(2.0)).epsilon(0.02));
  const runtime::SeaModel expected = runtime::shape_at(settings.shape, omega_p, 1.0);
  for (int k = 0; k < runtime::SeaModel::pairs; ++k) CHECK(job.model.log_omega[k] == Approx(expected.log_omega[k]));
  CHECK(job.fit.misfit > 0.0);  // its own misfit on these nodes, reported (heave_model_misfit)
  // A model to keep (measured, the sea not jumped): the spectrum is refused and the model stays.
  Job keeping = job;
  keeping.model = in_use;
  keeping.keep_possible = true;
  keeping.adopted_misfit = 1e-3;
  keeping.run(fitter, settings);
  CHECK(keeping.outcome != Job::adopt);
  CHECK_FALSE(keeping.shape_fallback);
}

TEST_CASE("the compiled-in default JONSWAP shape is the runtime fit's, to the bit") {
  const runtime::SeaModel fitted = runtime::jonswap_shape(3.3), compiled = runtime::jonswap_shape_default();
  for (int i = 0; i < runtime::SeaModel::parameters; ++i) CHECK(compiled.parameter(i) == fitted.parameter(i));
  CHECK(compiled.omega_lowpass == fitted.omega_lowpass);
}

TEST_CASE("the doubling Riccati solve agrees with the plain recursion, and the steady error with the Wiener limit of the model") {
  const runtime::SeaModel shape = runtime::jonswap_shape(3.3);
  runtime::SeaModel m = shape;
  for (int k = 0; k < runtime::SeaModel::pairs; ++k) m.log_omega[k] += std::log(0.63);
  m.log_omega_zero += std::log(0.63);
  runtime::ObserverDesignOptions o;
  o.sample_rate_hz = 20.0;  // the plain recursion needs as many steps as the slowest mode has samples
  o.sigma2 = 1e-6;
  o.bias_walk_m2_s5 = 1e-8;
  const runtime::ObserverDesign d = runtime::design_observer(m, o);
  REQUIRE(d.valid);
  CHECK(d.riccati_iterations < 40);
  runtime::ObserverDesign::Square P = d.Qd;
  for (int k = 0; k < 200000; ++k) {  // P ← Φ (P − P Hᵀ H P / (H P Hᵀ + R)) Φᵀ + Qd
    const auto PH = P * runtime::transpose(d.H);
    const double s = (d.H * PH)(0, 0) + d.R;
    P = d.Phi * (P + (-1.0 / s) * (PH * runtime::transpose(PH))) * runtime::transpose(d.Phi) + d.Qd;
    runtime::symmetrize(P);
  }
  const auto PH = P * runtime::transpose(d.H);
  const double s = (d.H * PH)(0, 0) + d.R;
  double diff = 0.0, norm = 0.0;  // the gain as a vector: its entries span four decades
  for (std::size_t i = 0; i < runtime::ObserverDesign::states; ++i)
    diff += std::pow(PH(i, 0) / s - d.K(i, 0), 2.0), norm += d.K(i, 0) * d.K(i, 0);
  WARN("doubling against 200 000 steps of the recursion: relative gain difference " << std::sqrt(diff / norm));
  CHECK(std::sqrt(diff / norm) < 1e-3);

  // The Kalman filter is the optimal causal estimator for its model: its own steady error is
  // the Wiener-Kolmogorov limit of |F|² (limit/wiener.h, by spectral factorization).
  runtime::ObserverDesignOptions fast = o;
  fast.sample_rate_hz = 100.0;
  fast.bias_walk_m2_s5 = 1e-14;  // the limit's bias: constant
  const runtime::ObserverDesign d100 = runtime::design_observer(m, fast);
  REQUIRE(d100.valid);
  const double wiener = limit::causal_limit(test::model_limit_options(m, fast.sigma2)).causal_rms_m;
  WARN("Kalman steady 1σ " << d100.heave_sd_m << " m, Wiener limit of its model " << wiener << " m");
  // 1.5 % above it, measured (the sampled filter, the walk against a constant bias). Before the
  // model's low-pass it was 8 %: the acceleration tail's alias (docs/observer.md).
  CHECK(d100.heave_sd_m >= 0.99 * wiener);
  CHECK(d100.heave_sd_m == Approx(wiener).epsilon(0.03));
}

namespace {

struct ObserverScore {
  double observer_m = 0.0, higher_order_m = 0.0, limit_m = 0.0;
};

ObserverScore score_against_limit(const std::string& name) {
  const sim::Scenario scenario = sim::scenario(name);
  const sim::Trial trial = sim::run_trial(scenario);
  sim::RunOptions o;
  o.sigma2_m2_s3 = scenario.imu.sigma2_m2_s3;
  o.bias_walk_m2_s5 = scenario.imu.bias_random_walk_m2_s5;
  o.families = {};
  o.higher_order = true;
  o.observer = true;
  const runtime::DesignTableView view = runtime::view_with_higher_order<tables::Table, tables::higher_order::Table>();
  const auto runs = sim::run_filters(view, trial.accelerometer_m_s2, scenario.sample_rate_hz, o);
  REQUIRE(runs.size() == 2);
  REQUIRE(runs[1].name() == "observer");
  const sim::Window window = sim::fixed_window(sim::events_of(scenario), scenario.duration_s);
  ObserverScore s;
  s.higher_order_m = sim::rms_over(runs[0].heave_m, trial.truth.heave_m, scenario.sample_rate_hz, window, true);
  s.observer_m = sim::rms_over(runs[1].heave_m, trial.truth.heave_m, scenario.sample_rate_hz, window, true);
  s.limit_m = limit::causal_limit(sim::limit_options(scenario)).causal_rms_m;
  for (double h : runs[1].heave_m) REQUIRE(std::isfinite(h));
  return s;
}

}  // namespace

TEST_CASE("the observer beats the higher order on a JONSWAP sea and on a bimodal one, near the causal limit") {
  // Measured (docs/observer.md): constant-bias 1.53×, bimodal 1.24×, wind-sea 1.31× the limit.
  for (const char* name : {"constant-bias", "bimodal", "wind-sea"}) {
    const ObserverScore s = score_against_limit(name);
    WARN(name << ": observer " << s.observer_m / s.limit_m << "× the limit, higher order " << s.higher_order_m / s.limit_m << "×");
    INFO(name);
    CHECK(s.observer_m < s.higher_order_m);
    CHECK(s.observer_m < 1.7 * s.limit_m);
  }
}

TEST_CASE("adapting costs nothing: the observer on its measured spectra against one designed on the exact spectrum") {
  // The reference: the same family fitted (400 evaluations) to the scenario's true heave
  // spectrum and held fixed. On one 900-s window either differs from the ensemble limit by the
  // realization (the exact-spectrum filter reads 1.13–1.38× over seeds 1–6, measured).
  const sim::Scenario scenario = sim::scenario("constant-bias");
  const auto density = sim::limit_options(scenario).heave_density;
  runtime::SpectrumNodes<runtime::observer_nodes> nodes;
  nodes.low_rad_s = 0.2 * 0.63, nodes.high_rad_s = 6.0 * 0.63;
  runtime::fill_log_nodes(nodes, [&](double w) { return M_PI * density(w); });
  runtime::SeaModelFitter<runtime::observer_nodes> fitter;
  runtime::SeaModelFitOptions fo;
  fo.evaluations = 400;
  const runtime::SeaModel exact = fitter.fit(nodes, runtime::start_around_peak(0.63, runtime::nodes_peak(nodes)), fo).model;
  const sim::Trial trial = sim::run_trial(scenario);
  runtime::ObserverOptions<double> o;
  o.sigma2 = scenario.imu.sigma2_m2_s3;
  runtime::ObserverOptions<double> fixed_options = o;
  fixed_options.adapt = false;
  auto adaptive = std::make_unique<runtime::HeaveObserver<double>>(o);
  auto fixed = std::make_unique<runtime::HeaveObserver<double>>(fixed_options);
  REQUIRE(fixed->use_model(exact));
  std::vector<double> a(trial.accelerometer_m_s2.size()), f(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = adaptive->step(trial.accelerometer_m_s2[k]).heave_m, f[k] = fixed->step(trial.accelerometer_m_s2[k]).heave_m;
  const sim::Window window = sim::fixed_window(sim::events_of(scenario), scenario.duration_s);
  const double rms_adaptive = sim::rms_over(a, trial.truth.heave_m, scenario.sample_rate_hz, window, true);
  const double rms_fixed = sim::rms_over(f, trial.truth.heave_m, scenario.sample_rate_hz, window, true);
  WARN("adaptive " << rms_adaptive << " m, fixed on the exact spectrum " << rms_fixed << " m");
  CHECK(rms_adaptive < 1.05 * rms_fixed);
}

TEST_CASE("background design: step() fits nothing, the worker's re-designs take over at the next step, 4 s late they cost nothing measurable") {
  const sim::Scenario scenario = sim::scenario("constant-bias");
  const sim::Trial trial = sim::run_trial(scenario);
  const std::vector<double>& acc = trial.accelerometer_m_s2;
  runtime::ObserverOptions<double> o;
  o.sigma2 = scenario.imu.sigma2_m2_s3;
  auto inline_design = std::make_unique<runtime::HeaveObserver<double>>(o);
  o.background_design = true;
  auto idle_worker = std::make_unique<runtime::HeaveObserver<double>>(o);
  auto late_worker = std::make_unique<runtime::HeaveObserver<double>>(o);
  const long latency = 400;  // 4 s at 100 Hz: an M4F's fit and Riccati solve in software double
  long asked = -1;
  bool applied_at_next_step = true, pending_seen = false;
  std::vector<double> a(acc.size()), b(acc.size());
  for (std::size_t k = 0; k < acc.size(); ++k) {
    a[k] = inline_design->step(acc[k]).heave_m;
    b[k] = late_worker->step(acc[k]).heave_m;
    const bool idle_finite = std::isfinite(idle_worker->step(acc[k]).heave_m);
    if (!idle_finite) FAIL("the observer without its worker gave a non-finite heave at sample " << k);
    if (!late_worker->design_pending()) continue;
    pending_seen = true;
    if (asked < 0) asked = long(k);
    if (long(k) - asked < latency) continue;
    const std::size_t fits = late_worker->fits();
    CHECK(late_worker->run_pending_design());
    CHECK_FALSE(late_worker->run_pending_design());  // one job, done once
    applied_at_next_step = applied_at_next_step && late_worker->fits() == fits;  // not before step() takes it
    asked = -1;
  }
  CHECK(pending_seen);
  CHECK(applied_at_next_step);
  CHECK(idle_worker->fits() == 0);  // everything waited for a worker that never ran
  CHECK(idle_worker->design_pending());
  CHECK(late_worker->fits() > 5);
  const sim::Window window = sim::fixed_window(sim::events_of(scenario), scenario.duration_s);
  const double rms_inline = sim::rms_over(a, trial.truth.heave_m, scenario.sample_rate_hz, window, true);
  const double rms_late = sim::rms_over(b, trial.truth.heave_m, scenario.sample_rate_hz, window, true);
  WARN("inline " << rms_inline << " m, background 4 s late " << rms_late << " m");  // 0.02300 and 0.02300 m, measured
  CHECK(std::fabs(rms_late - rms_inline) < 0.02 * rms_inline);
}

TEST_CASE("the observer in float follows the double one, rides out a gap and NaNs, and reports them") {
  const sim::Scenario scenario = sim::scenario("constant-bias");
  const sim::Trial trial = sim::run_trial(scenario);
  runtime::ObserverOptions<double> od;
  od.sigma2 = scenario.imu.sigma2_m2_s3;
  runtime::ObserverOptions<float> of;
  of.sigma2 = float(od.sigma2);
  auto d = std::make_unique<runtime::HeaveObserver<double>>(od);
  auto f = std::make_unique<runtime::HeaveObserver<float>>(of);
  double diff = 0.0, signal = 0.0;
  std::size_t n = 0, gap_flags = 0, rejected_flags = 0;
  for (std::size_t k = 0; k < trial.accelerometer_m_s2.size(); ++k) {
    double a = trial.accelerometer_m_s2[k];
    if (k >= 120000 && k < 120300) a = NAN;  // a 3-s gap at 1200 s
    const auto x = d->step(a);
    const auto y = f->step(float(a));
    REQUIRE(std::isfinite(x.heave_m));
    REQUIRE(std::isfinite(y.heave_m));
    gap_flags += (x.status & runtime::heave_gap) != 0;
    rejected_flags += (y.status & runtime::heave_sample_rejected) != 0;
    if (k > 60000) diff += (x.heave_m - y.heave_m) * (x.heave_m - y.heave_m), signal += x.heave_m * x.heave_m, ++n;
  }
  CHECK(gap_flags >= 200);  // beyond the 100 samples of gap_limit_samples
  CHECK(gap_flags <= 220);
  CHECK(rejected_flags >= 300);
  CHECK(rejected_flags <= 320);
  WARN("float against double: " << std::sqrt(diff / n) << " m RMS over " << n / 100.0 << " s");
  CHECK(std::sqrt(diff / n) < 0.01);
  CHECK(d->fit_error() < 1.5);  // RMS log error on a periodogram (set_fit_error): 0.3–1.5 on every scenario
}

TEST_CASE("the observer's bias steps: the 0.1 m/s² and the 1 mg step of the transients record found and corrected, none where there is none") {
  struct Found {
    std::vector<double> at_s, size;
    double peak_after_small_m = 0.0, bias_before_m_s2 = 0.0, bias_after_m_s2 = 0.0;
  };
  auto run = [](const sim::Scenario& s) {
    const sim::Trial t = sim::run_trial(s);
    runtime::ObserverOptions<double> o;
    o.sigma2 = s.imu.sigma2_m2_s3;
    o.sample_rate_hz = s.sample_rate_hz;
    auto f = std::make_unique<runtime::HeaveObserver<double>>(o);
    double mean = 0.0;
    for (double v : t.truth.heave_m) mean += v / double(t.truth.heave_m.size());
    Found r;
    for (std::size_t k = 0; k < t.accelerometer_m_s2.size(); ++k) {
      const double e = f->step(t.accelerometer_m_s2[k]).heave_m - (t.truth.heave_m[k] - mean);
      REQUIRE(std::isfinite(e));
      if (f->bias_steps_detected() != r.at_s.size()) r.at_s.push_back(f->last_bias_step_sample() / s.sample_rate_hz), r.size.push_back(f->last_bias_step_m_s2());
      if (k >= std::size_t(1900 * s.sample_rate_hz) && k < std::size_t(2200 * s.sample_rate_hz)) r.peak_after_small_m = std::max(r.peak_after_small_m, std::fabs(e));
      if (k == std::size_t(1890 * s.sample_rate_hz)) r.bias_before_m_s2 = f->bias_estimate_m_s2();
      if (k == std::size_t(1990 * s.sample_rate_hz)) r.bias_after_m_s2 = f->bias_estimate_m_s2();
    }
    return r;
  };
  const Found transients = run(sim::scenario("transients"));
  REQUIRE(transients.at_s.size() == 2);
  CHECK(transients.at_s[0] == Approx(1300.0).margin(0.5));
  CHECK(transients.size[0] == Approx(0.1).epsilon(0.1));
  // The 1 mg step, found in the innovations (the acceleration-only detector cannot) 12 s
  // later (measured: at 1902.4 s, sized −0.022). Its replay from before it, time-varying,
  // refines the size: the bias estimate moves by the step within 25 %.
  CHECK(transients.at_s[1] == Approx(1900.0).margin(5.0));
  CHECK(transients.size[1] < 0.0);
  WARN("1 mg step: the bias estimate moved by " << transients.bias_after_m_s2 - transients.bias_before_m_s2 << " m/s²");
  CHECK(transients.bias_after_m_s2 - transients.bias_before_m_s2 == Approx(-0.01).epsilon(0.25));
  WARN("1 mg step: peak error after it " << transients.peak_after_small_m << " m (1.21 m without the innovation test)");
  CHECK(transients.peak_after_small_m < 0.6);
  for (const char* name : {"sea-state-change", "constant-bias", "bimodal", "long-swell"}) {
    INFO(name);
    CHECK(run(sim::scenario(name)).at_s.empty());
  }
}

TEST_CASE("a calm sea that becomes a storm within 10 s: no false step, the model scaled up, its largest error under 0.45 m from two minutes on") {
  sim::Scenario s = sim::scenario("paper-table1");
  s.sea.systems[0] = {4.0, sea::omega_p_from_period(9.0), 3.3};
  s.omega_min_rad_s = 0.2, s.omega_max_rad_s = 3.0, s.duration_s = 7200.0, s.components = 120;
  sea::SeaSpectrum calm, storm;
  calm.systems[0] = {0.3, sea::omega_p_from_period(6.0), 3.3};
  storm.systems[0] = {8.0, sea::omega_p_from_period(12.0), 3.3};
  s.changes = {{calm, 1800.0, 120.0}, {storm, 5400.0, 10.0}};
  const sim::Trial t = sim::run_trial(s);
  runtime::ObserverOptions<double> o;
  o.sigma2 = 1.08e-6;
  auto f = std::make_unique<runtime::HeaveObserver<double>>(o);
  double mean = 0.0, worst = 0.0, after = 0.0;
  for (double v : t.truth.heave_m) mean += v / double(t.truth.heave_m.size());
  for (std::size_t k = 0; k < t.accelerometer_m_s2.size(); ++k) {
    const double e = std::fabs(f->step(t.accelerometer_m_s2[k]).heave_m - (t.truth.heave_m[k] - mean));
    REQUIRE(std::isfinite(e));
    if (k >= 540000 && k < 552000) worst = std::max(worst, e);
    if (k >= 552000 && k < 600000) after = std::max(after, e);
  }
  WARN("storm onset: worst " << worst << " m in its first 120 s (the higher order 9.9 m, pole-zero 2.7 m on the 24-h record), then " << after << " m");
  CHECK(f->bias_steps_detected() == 0);
  CHECK(f->sea_growths() >= 1);
  CHECK(worst < 12.0);
  CHECK(after < 0.45);  // the largest error over 2–10 min after the onset (measured 0.31–0.38 m; Ap 2.8 m)
}

// The switch's state map (observer_switch.h) is a Kalman update of the new model's prior by the
// old filter's heave, rate and acceleration, read with their own error covariance E. Exact
// values (E = 0) give the exact conditional; as E grows the mean shrinks to the prior's 0 and
// the covariance rises to Σ, never past it (the earlier form, exact in the mean with E added
// to the covariance, passed Σ as soon as E did: 10⁶ × Σ with E scaled so, measured).
TEST_CASE("the observer's switch maps the state by a Kalman update: bounded by the new model's prior however uncertain the old estimate") {
  runtime::ObserverDesignOptions o;
  o.sigma2 = 1e-6;
  const runtime::SeaModel shape = runtime::jonswap_shape(3.3);
  const runtime::ObserverDesign from = runtime::design_observer(runtime::shape_at(shape, 0.63, 1.0), o);
  const runtime::ObserverDesign to = runtime::design_observer(runtime::shape_at(shape, 0.35, 1.5), o);
  REQUIRE((from.valid && to.valid));
  constexpr std::size_t n = runtime::ObserverDesign::states, ns = runtime::ObserverDesign::sea_states;
  runtime::Matrix<3, n> rows;
  for (std::size_t i = 0; i < n; ++i) rows(0, i) = from.Cp(0, i), rows(1, i) = from.Cv(0, i), rows(2, i) = i < ns ? from.H(0, i) : 0.0;
  double x_old[n] = {};
  for (std::size_t i = 0; i < n; ++i) x_old[i] = 0.3 * std::sin(double(i) + 1.0);  // any state: heave, rate, acceleration of it
  runtime::Matrix<3, ns> C;  // the new model's three rows, and their prior covariance
  for (std::size_t j = 0; j < ns; ++j) C(0, j) = to.Cp(0, j), C(1, j) = to.Cv(0, j), C(2, j) = to.H(0, j);
  const runtime::Matrix<3, 3> C_sigma_C = C * to.sea_covariance * runtime::transpose(C);
  for (double scale : {0.0, 1e-2, 1.0, 1e6}) {
    runtime::ObserverDesign::Square P = runtime::ObserverDesign::Square::zero();
    for (std::size_t i = 0; i < ns; ++i)
      for (std::size_t j = 0; j < ns; ++j) P(i, j) = scale * from.sea_covariance(i, j);
    double x[n];
    runtime::Matrix<ns, ns> conditional;
    REQUIRE(runtime::map_observer_state(rows, x_old, P, to, x, conditional));
    // What the map claims of the new heave, against the prior's.
    double heave = 0.0;
    for (std::size_t j = 0; j < ns; ++j) heave += to.Cp(0, j) * x[j];
    const double heave_var = (C * conditional * runtime::transpose(C))(0, 0);
    double old_heave = 0.0;
    for (std::size_t i = 0; i < n; ++i) old_heave += rows(0, i) * x_old[i];
    INFO("E = " << scale << " x the old model's stationary covariance: mapped heave " << heave << " m (old " << old_heave
                << "), its 1σ " << std::sqrt(std::fmax(heave_var, 0.0)) << " m against the prior's " << std::sqrt(C_sigma_C(0, 0)));
    CHECK(heave_var <= C_sigma_C(0, 0) * (1.0 + 1e-9));  // never past the prior
    for (std::size_t i = 0; i < ns; ++i) CHECK(conditional(i, i) <= to.sea_covariance(i, i) * (1.0 + 1e-9) + 1e-300);
    if (scale == 0.0) CHECK(heave == Approx(old_heave).epsilon(1e-6));  // exact values are kept
    if (scale == 1e6) CHECK(std::fabs(heave) < 1e-4 * std::fabs(old_heave));  // and nothing is kept of one known no better than the prior
    CHECK(x[n - 1] == x_old[n - 1]);  // the bias carries over
  }
}

// The power-on bank (HeaveObserver's PowerOnModels, ObserverOptions::power_on_model_spread):
// on an 18-s swell with a noisy sensor (σn² 1e-5) the default model (Tp 10 s) misreads the
// heave without its innovations telling, and the first fitted model, mapped from it at 64 s,
// started metres off: over 60–180 s 1.03 m RMS, 3.46 m at most. Mapped from the bank's Tp-18 s
// model, which has run since power-on: 0.19 m and 1.74 m (measured). An 8-s sea, where the
// default model is the nearest, is not moved at all.
TEST_CASE("the observer's first fit maps from the power-on bank's nearest model: no metre-scale switch on a long swell") {
  auto run = [](double tp_s, double spread) {
    sim::Scenario s = sim::scenario("paper-table1");
    s.sea.systems[0] = {3.0, sea::omega_p_from_period(tp_s), 3.3};
    s.vessel.enabled = false;
    s.imu.sigma2_m2_s3 = 1e-5;
    s.imu.bias_m_s2 = 0.02;
    s.duration_s = 200.0;
    s.seed = 1;
    const sim::Trial t = sim::run_trial(s);
    runtime::ObserverOptions<double> o;
    o.sigma2 = s.imu.sigma2_m2_s3;
    o.power_on_model_spread = spread;
    auto f = std::make_unique<runtime::HeaveObserver<double>>(o);
    double mean = 0.0;
    for (double v : t.truth.heave_m) mean += v / double(t.truth.heave_m.size());
    std::vector<double> e(t.accelerometer_m_s2.size());
    for (std::size_t k = 0; k < e.size(); ++k) e[k] = f->step(t.accelerometer_m_s2[k]).heave_m - (t.truth.heave_m[k] - mean);
    double sum = 0.0, peak = 0.0;
    const std::size_t from = std::size_t(60 * s.sample_rate_hz), to = std::size_t(180 * s.sample_rate_hz);
    for (std::size_t k = from; k < to; ++k) sum += e[k] * e[k], peak = std::max(peak, std::fabs(e[k]));
    return std::pair<double, double>{std::sqrt(sum / double(to - from)), peak};
  };
  const auto bank = run(18.0, 1.8), single = run(18.0, 0.0);
  WARN("18-s swell, 60-180 s: RMS / peak " << bank.first << " / " << bank.second << " m from the bank's model, "
                                           << single.first << " / " << single.second << " m from the default's");
  CHECK(bank.first < 0.5 * single.first);
  CHECK(bank.second < 0.7 * single.second);
  CHECK(bank.second < 2.0);
  const auto bank8 = run(8.0, 1.8), single8 = run(8.0, 0.0);
  CHECK(bank8.first == single8.first);  // the default model is the nearest: the same bits
}
