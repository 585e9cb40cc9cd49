// Power-on and bias steps (issue 16): the transient correction's algebra, the bias-step
// detector on a simulated sea, and the corrected filters against the uncorrected ones on
// the `transients` scenario (docs/transients.md).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "codegen/higher_order_writer.h"
#include "heavekit/runtime/adaptive_heave_filter.h"
#include "heavekit/runtime/bias_step_detector.h"
#include "heavekit/runtime/transient_correction.h"
#include "sim/evaluation.h"
#include "sim/events.h"
#include "sim/scenario.h"

using namespace heavekit;

namespace {

template <class T>
runtime::FilterCoefficients<T> pole_zero_coefficients() {
  runtime::FilterDesign<T> d;
  d.family = runtime::FilterFamily::pole_zero;
  d.omega_c_rad_s = T(0.08), d.gain = T(1.3), d.zero_rad_s = T(-0.05), d.pole_rad_s = T(-0.12);
  return runtime::make_coefficients(d, T(0.01), T(0.6));
}

}  // namespace

TEMPLATE_TEST_CASE("transient correction: a fold is exact superposition, so a known bias leaves no transient at all",
                   "", double, float) {
  using T = TestType;
  const auto c = pole_zero_coefficients<T>();
  REQUIRE(c.valid);
  runtime::TransientCorrector<T> corrector;
  corrector.configure(runtime::TransientOptions<T>{}, T(100));
  // A prior this tight is the fit: θ̂ stays the known bias, the rest zero.
  const T bias = T(0.05), mean[4] = {bias, T(0), T(0), T(0)}, sd[4] = {T(1e-9), T(1e-9), T(1e-9), T(1e-9)};
  corrector.start(mean, sd, T(30));
  runtime::DiscreteHeaveFilter<T> corrected, reference;
  double worst = 0.0, largest = 0.0;
  for (int k = 0; k < 60000; ++k) {
    const T wave = T(0.8) * std::sin(T(0.6) * T(k) * T(0.01));
    corrected.step(c, wave + bias - corrector.input_offset());
    corrector.after_step(c, corrected, T(0.5), T(0.6));
    const T expected = reference.step(c, wave).heave_m;
    worst = std::max(worst, double(std::fabs(corrected.output().heave_m - expected)));
    largest = std::max(largest, double(std::fabs(expected)));
  }
  INFO("largest difference " << worst << " m, largest heave " << largest << " m");
  CHECK(worst < (sizeof(T) == 8 ? 1e-9 : 2e-3));
  CHECK(corrector.bias_m_s2() == Approx(double(bias)));
  // Uncorrected, the same bias leaves the filter's step response: metres.
  runtime::DiscreteHeaveFilter<T> biased;
  double step_response = 0.0;
  for (int k = 0; k < 60000; ++k) step_response = std::max(step_response, double(std::fabs(biased.step(c, bias).heave_m)));
  CHECK(step_response > 1.0);
}

TEST_CASE("bias-step detector: on the transients sea it finds the 0.1 m/s² step within 1.5 s, its size within 10 %, its time within 0.1 s, and nothing else") {
  const sim::Scenario s = sim::scenario("transients");
  const sim::Trial trial = sim::run_trial(s);
  runtime::BiasStepDetector<double> detector;
  detector.configure(runtime::BiasStepOptions<double>{}, s.sample_rate_hz, s.imu.sigma2_m2_s3);
  int detections = 0;
  for (std::size_t k = 0; k < trial.accelerometer_m_s2.size(); ++k) {
    const auto d = detector.add(trial.accelerometer_m_s2[k] - 9.80665);
    if (!d.detected) continue;
    ++detections;
    const double t = double(k) / s.sample_rate_hz, t0 = t - d.samples_since_step / s.sample_rate_hz;
    INFO("detected at " << t << " s: " << d.size_m_s2 << " m/s² at " << t0 << " s");
    CHECK(t0 == Approx(1300.0).margin(0.1));
    CHECK(t - 1300.0 < 1.5);
    CHECK(d.size_m_s2 == Approx(0.1).epsilon(0.1));
  }
  // The 1 mg step at 1900 s is below what a second of acceleration shows under a 4 m sea
  // (the wave's share of J is about 0.013 m/s² RMS here): not detected, and not claimed.
  CHECK(detections == 1);
}

#ifndef HEAVEKIT_SANITIZED  // minutes under the sanitizers; CI's Release run covers it
namespace {

// The committed tables, the higher order's included: loaded once for every case here.
const codegen::LoadedDesignTables& design_tables() {
  static const codegen::LoadedDesignTables tables = codegen::load_design_tables(
      std::string(HEAVEKIT_SOURCE_DIR) + "/tables/heave_tables.json", std::string(HEAVEKIT_SOURCE_DIR) + "/tables/heave_higher_order.json");
  return tables;
}

// Pole-zero and the higher order, at the scenario's σn².
sim::RunOptions both_families(const sim::Scenario& s) {
  sim::RunOptions o;
  o.families = {Family::pole_zero};
  o.higher_order = true;
  o.sigma2_m2_s3 = s.imu.sigma2_m2_s3;
  return o;
}

double rms(const std::vector<double>& est, const std::vector<double>& ref, double from_s, double to_s, double rate) {
  double sum = 0.0;
  const auto a = std::size_t(from_s * rate), b = std::size_t(to_s * rate);
  for (std::size_t k = a; k < b; ++k) sum += (est[k] - ref[k]) * (est[k] - ref[k]);
  return std::sqrt(sum / double(b - a));
}

double peak(const std::vector<double>& est, const std::vector<double>& ref, double from_s, double to_s, double rate) {
  double m = 0.0;
  for (auto k = std::size_t(from_s * rate); k < std::size_t(to_s * rate); ++k) m = std::max(m, std::fabs(est[k] - ref[k]));
  return m;
}

}  // namespace

TEST_CASE("transients scenario: pole-zero and the higher order in spec within minutes of power-on, the 0.1 m/s² step below 0.5 m, and nothing lost once settled") {
  const codegen::LoadedDesignTables& tables = design_tables();
  const sim::Scenario s = sim::scenario("transients");
  const sim::Trial trial = sim::run_trial(s);
  const auto& truth = trial.truth.heave_m;
  sim::RunOptions o = both_families(s);
  const auto corrected = sim::run_filters(tables.view(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
  o.small_step_watch = false;
  const auto without_watch = sim::run_filters(tables.view(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
  o.small_step_watch = true;
  o.power_on_estimate = false;
  const auto correction_alone = sim::run_filters(tables.view(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
  o.transient_correction = false;
  const auto uncorrected = sim::run_filters(tables.view(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
  REQUIRE(corrected.size() == 2);
  const double rate = s.sample_rate_hz;
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& now = corrected[i].heave_m;
    const auto& before = uncorrected[i].heave_m;
    INFO(corrected[i].name());
    const double first = rms(now, truth, 0, 300, rate), first_before = rms(before, truth, 0, 300, rate);
    const double step = peak(now, truth, 1300, 1360, rate), step_before = peak(before, truth, 1300, 1360, rate);
    const double after_step = rms(now, truth, 1360, 1420, rate);
    const double settled = rms(now, truth, 1000, 1300, rate), settled_before = rms(before, truth, 1000, 1300, rate);
    WARN(corrected[i].name() << ": first 300 s " << first << " m (uncorrected " << first_before << "), +0.1 step peak " << step
                             << " m (" << step_before << "), the minute after " << after_step << " m, settled " << settled
                             << " m (" << settled_before << ")");
    // Issue 16's power-on goal: the higher order under 0.15 m, pole-zero under 0.25 m; with the
    // power-on estimate 0.113 and 0.124 m, the correction alone 0.189 and 0.195 m (measured).
    const double first_alone = rms(correction_alone[i].heave_m, truth, 0, 300, rate);
    WARN(corrected[i].name() << ": first 300 s with the correction alone " << first_alone << " m");
    CHECK(first < (corrected[i].higher_order ? 0.15 : 0.25));
    CHECK(first < 0.8 * first_alone);
    CHECK(first < 0.3 * first_before);
    CHECK(step < 0.5);
    CHECK(step < 0.05 * step_before);
    CHECK(after_step < 0.15);
    CHECK(settled < 1.03 * settled_before);
    CHECK(corrected[i].bias_steps_detected == 2);
    CHECK(uncorrected[i].bias_steps_detected == 0);
    // The −0.01 m/s² (1 mg) step at 1900 s: under this sea only the innovations show it
    // (small_step_watch.h), 13.3 s after it. Peak 0.66 and 0.58 m, 0.17 and 0.15 m over
    // the minute after; without the watch 1.65 and 0.86 m, 1.10 and 0.51 m (measured).
    const double small = peak(now, truth, 1900, 1960, rate), small_before = peak(without_watch[i].heave_m, truth, 1900, 1960, rate);
    const double small_minute = rms(now, truth, 1900, 1960, rate), small_minute_before = rms(without_watch[i].heave_m, truth, 1900, 1960, rate);
    WARN(corrected[i].name() << ": -0.01 step peak " << small << " m (without the watch " << small_before << "), the minute after "
                             << small_minute << " m (" << small_minute_before << ")");
    CHECK(small < 0.75);
    CHECK(small < 0.8 * small_before);
    CHECK(small_minute < 0.5 * small_minute_before);
    CHECK(without_watch[i].bias_steps_detected == 1);
    CHECK(std::fabs(corrected[i].last_bias_step_m_s2 + 0.01) < 0.003);
  }
}

// The power-on estimate's fade waits for a ready family (adaptive_heave_filter.h,
// blend_power_on). On paper-table1 pole-zero's fit called itself firm while its heave was
// 0.2-0.46 m off after the start-up retunes; faded at 120 s regardless, the output's first
// 300 s read 0.228 m and its largest error over 100-300 s 0.44 m; held, 0.199 and 0.25 m. The
// higher order, firm sooner, moves by under 1 mm (measured 2026-12-22). Since the retunes map
// the states for the sea (retune_map.h) most of that error is gone before the fade: faded,
// 0.199 and 0.280 m; held, 0.194 and 0.249 m (measured the same day).
TEST_CASE("power-on: the estimate's fade waits for a ready family - pole-zero's start on paper-table1 loses a tenth of its worst error") {
  const codegen::LoadedDesignTables& tables = design_tables();
  const sim::Scenario s = sim::scenario("paper-table1");
  const sim::Trial trial = sim::run_trial(s);
  const auto& truth = trial.truth.heave_m;
  sim::RunOptions o = both_families(s);
  const auto held = sim::run_filters(tables.view(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
  o.power_on_hold = false;
  const auto faded = sim::run_filters(tables.view(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
  REQUIRE(held.size() == 2);
  const double rate = s.sample_rate_hz;
  for (std::size_t i = 0; i < 2; ++i) {
    INFO(held[i].name());
    const double first = rms(held[i].heave_m, truth, 0, 300, rate), first_faded = rms(faded[i].heave_m, truth, 0, 300, rate);
    const double worst = peak(held[i].heave_m, truth, 100, 300, rate), worst_faded = peak(faded[i].heave_m, truth, 100, 300, rate);
    WARN(held[i].name() << ": first 300 s " << first << " m (faded at 120 s: " << first_faded << "), largest error over 100-300 s "
                        << worst << " m (" << worst_faded << ")");
    CHECK(first <= 1.005 * first_faded);
    CHECK(worst <= 1.005 * worst_faded);
    if (!held[i].higher_order) CHECK(worst < 0.95 * worst_faded);
    // Nothing after the start: the hour's last half the same to the micrometre.
    CHECK(std::fabs(rms(held[i].heave_m, truth, 1800, 3600, rate) - rms(faded[i].heave_m, truth, 1800, 3600, rate)) < 1e-6);
  }
}

// Changing seas (issue 16, item 3). sea-state-change: the estimator finds the change in its
// newest half window (SeaStateEstimator::following_change) about 100 s before the full
// window's test, and follows it. A calm sea (Hs 0.3 m) growing to Hs 8 m within 60 s: every
// estimate jumps; the higher order keeps a warm-up that moves it nearer the new sea instead
// of abandoning each one (it stayed on its calm design for 380 s, at 0.82 m RMS over the
// change and the 600 s after), and pole-zero warms a jumped design up in the shadow instead
// of retuning (0.31 m RMS before). No bias step is declared in either.
TEST_CASE("changing seas: followed from the newest half window - a calm sea growing to Hs 8 m in a minute costs decimetres, not metres") {
  const codegen::LoadedDesignTables& tables = design_tables();
  sim::RunOptions o;
  o.families = {Family::pole_zero};
  o.higher_order = true;
  {
    const sim::Scenario s = sim::scenario("sea-state-change");
    const sim::Trial trial = sim::run_trial(s);
    o.sigma2_m2_s3 = s.imu.sigma2_m2_s3;
    const auto followed = sim::run_filters(tables.view(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
    o.follow_sea_changes = false;
    const auto full_only = sim::run_filters(tables.view(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
    o.follow_sea_changes = true;
    o.jump_retune = false;
    const auto warmed_up = sim::run_filters(tables.view(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
    o.jump_retune = true;
    for (std::size_t i = 0; i < 2; ++i) {
      const double now = rms(followed[i].heave_m, trial.truth.heave_m, 1800, 2700, s.sample_rate_hz);
      const double before = rms(full_only[i].heave_m, trial.truth.heave_m, 1800, 2700, s.sample_rate_hz);
      WARN("sea-state-change, " << followed[i].name() << ": " << now << " m RMS over 1800-2700 s (" << before
                                << " m with the full window's test alone)");
      CHECK(now < before);
      if (followed[i].higher_order) CHECK(now < 0.9 * before);  // 0.079 against 0.129 m (measured)
      CHECK(followed[i].bias_steps_detected == 0);
      CHECK(followed[i].sea_changes_followed == 1);
      CHECK(full_only[i].sea_changes_followed == 0);
    }
    // The higher order retunes on the jumps its output agrees with, where it warmed each design
    // up (AdaptiveOptions::jump_retune_agreement): 0.079 / 0.36 m against 0.121 / 0.52 m, RMS /
    // peak over 1800-2700 s (pole-zero, which retunes anyway: 0.075 / 0.26 m; measured).
    REQUIRE(followed[1].higher_order);
    const double retuned = rms(followed[1].heave_m, trial.truth.heave_m, 1800, 2700, s.sample_rate_hz);
    const double warmed = rms(warmed_up[1].heave_m, trial.truth.heave_m, 1800, 2700, s.sample_rate_hz);
    const double retuned_peak = peak(followed[1].heave_m, trial.truth.heave_m, 1800, 2700, s.sample_rate_hz);
    const double warmed_peak = peak(warmed_up[1].heave_m, trial.truth.heave_m, 1800, 2700, s.sample_rate_hz);
    WARN("sea-state-change, the higher order retuned on jumps: " << retuned << " m RMS, peak " << retuned_peak << " m (warmed up: "
                                                                << warmed << ", " << warmed_peak << " m)");
    CHECK(retuned < 0.8 * warmed);
    CHECK(retuned_peak < 0.8 * warmed_peak);
    CHECK(rms(followed[1].heave_m, trial.truth.heave_m, 3000, 5400, s.sample_rate_hz) <
          1.02 * rms(warmed_up[1].heave_m, trial.truth.heave_m, 3000, 5400, s.sample_rate_hz));
    CHECK(std::fabs(rms(followed[0].heave_m, trial.truth.heave_m, 0, 5400, s.sample_rate_hz) -
                    rms(warmed_up[0].heave_m, trial.truth.heave_m, 0, 5400, s.sample_rate_hz)) < 1e-9);  // pole-zero untouched
  }
  sim::Scenario s = sim::scenario("paper-table1");
  s.sea.systems[0] = {0.3, 2 * M_PI / 8.0, 3.3};
  s.changes = {sim::SeaStateChange{{}, 1200.0, 60.0}};
  s.changes[0].to.systems[0] = {8.0, 2 * M_PI / 11.0, 3.3};
  s.duration_s = 3000.0;
  s.vessel = {};
  s.imu.sigma2_m2_s3 = 1e-6;
  REQUIRE(s.validate().empty());
  const sim::Trial trial = sim::run_trial(s);
  o.sigma2_m2_s3 = 1e-6;
  const auto runs = sim::run_filters(tables.view(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
  for (const auto& run : runs) {
    const double over = rms(run.heave_m, trial.truth.heave_m, 1200, 1860, s.sample_rate_hz);
    WARN("calm to Hs 8 m in 60 s, " << run.name() << ": " << over << " m RMS over 1200-1860 s, peak "
                                    << peak(run.heave_m, trial.truth.heave_m, 1200, 1860, s.sample_rate_hz) << " m");
    CHECK(over < (run.higher_order ? 0.5 : 0.28));  // 0.36 and 0.17 m (measured; 0.82 and 0.31 before)
    CHECK(run.bias_steps_detected == 0);
  }
}
// A slow ramp in bias (a sensor warming up): 0.01 m/s² over 1000 s on the transients sea,
// after it has settled. Neither detector may read it as a run of steps that costs more than the
// ramp itself: the acceleration's cubics fit a ramp exactly, and the watch's Kalman filter
// follows it in its bias state (qb) or, where it lags by enough, finds it as a small step,
// which is then a real correction of the bias (measured: none found; the peak error over the
// ramp equals the run's without the watch).
TEST_CASE("a slow ramp in bias: no run of false steps, no error the ramp alone would not leave") {
  const codegen::LoadedDesignTables& tables = design_tables();
  sim::Scenario s = sim::scenario("transients");
  s.imu.bias_steps.clear();
  REQUIRE(s.validate().empty());
  const sim::Trial trial = sim::run_trial(s);
  std::vector<double> a = trial.accelerometer_m_s2;
  const double rate = s.sample_rate_hz;
  for (std::size_t k = std::size_t(1000 * rate); k < a.size(); ++k) a[k] += 0.01 * std::min(1.0, (double(k) / rate - 1000.0) / 1000.0);
  sim::RunOptions o = both_families(s);
  const auto runs = sim::run_filters(tables.view(), a, rate, o);
  o.small_step_watch = false;
  const auto without = sim::run_filters(tables.view(), a, rate, o);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const double over = peak(runs[i].heave_m, trial.truth.heave_m, 1000, 2400, rate);
    const double over_without = peak(without[i].heave_m, trial.truth.heave_m, 1000, 2400, rate);
    WARN("bias ramp, " << runs[i].name() << ": " << runs[i].bias_steps_detected << " steps found, peak error over 1000-2400 s " << over
                       << " m (without the watch " << over_without << " m)");
    CHECK(runs[i].bias_steps_detected <= 2);
    CHECK(over < 1.1 * over_without + 0.02);
  }
}

// heave_settling on the runtime's evidence (issue 16, item 4). The bit holds while the
// power-on fit's 1σ in the output, scaled by the fit's own misfit, is over half the spec
// max(5 cm, 5 % Ap), and through a start-up warm-up (the higher order's) whose take-over
// would move the output by ¾ of it, counted from a slowest time constant into the warm-up.
// Before 2026-12-22: a quarter of the spec and the plain 1σ, and every moment of a warm-up;
// the bits were last set at 258, 180, 593 and 237 s (higher order) and 205, 211, 215 and 264 s
// (pole-zero) on the four records below (measured).
TEST_CASE("heave_settling: clears on evidence, minutes sooner - while clear the 60-s RMS is within spec, a 16 s sea included") {
  const codegen::LoadedDesignTables& tables = design_tables();
  sim::RunOptions o;
  o.families = {Family::pole_zero};
  o.higher_order = true;
  // Last set (higher order, pole-zero) at 98 / 146, 92 / 147, 64 / 153 and 163 / 229 s
  // (measured 2026-12-22, the blend's 1σ read while the power-on estimate runs; 106 / 162,
  // 111 / 170, 143 / 175 and 163 / 229 s from the family's fit alone). The 16 s sea is where the plain 1σ, at half the spec, cleared the
  // higher order's bit at 64 s before a minute of 0.61 m: the misfit scaling holds it.
  const struct {
    const char* name;
    double tp_s;  // 0: the scenario's own
    double last_set_below_s;
  } cases[] = {{"transients", 0.0, 200.0}, {"realistic-mems", 0.0, 200.0}, {"paper-table1", 0.0, 250.0}, {"constant-bias", 16.0, 300.0}};
  for (const auto& c : cases) {
    INFO(c.name << (c.tp_s > 0.0 ? " at Tp 16 s" : ""));
    sim::Scenario s = sim::scenario(c.name);
    if (c.tp_s > 0.0) s.sea.systems[0].omega_p_rad_s = sea::omega_p_from_period(c.tp_s);
    const sim::Trial trial = sim::run_trial(s);
    o.sigma2_m2_s3 = s.imu.sigma2_m2_s3;
    const auto runs = sim::run_filters(tables.view(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
    REQUIRE(runs.size() == 2);
    double end_s = s.duration_s;
    for (const sim::Event& e : sim::events_of(s))
      if (e.t_s > 0.0) end_s = std::min(end_s, e.t_s);
    for (const auto& run : runs) {
      INFO(run.name());
      const sim::Score score = sim::score(run, trial.truth.heave_m, s.sample_rate_hz, true);
      // Every 60-s window of the start-up (its first 720 s: past the estimator's six spectra)
      // that starts while the bit is clear is within spec, or no worse than the filter's own
      // worst 60 s once settled (from 720 s to the next event): pole-zero's settled 60-s RMS
      // exceeds the spec at times, by up to 0.155 against 0.108 m at Tp 16 s (measured).
      const double rate = s.sample_rate_hz;
      double worst_clear = 0.0, worst_settled = 0.0;
      for (double t = 0.0; t + 60.0 <= end_s; t += 1.0) {
        const double r = rms(run.heave_m, trial.truth.heave_m, t, t + 60.0, rate);
        if (t >= 720.0) worst_settled = std::max(worst_settled, r);
        else if (!(run.status[std::size_t(t * rate)] & runtime::heave_settling)) worst_clear = std::max(worst_clear, r);
      }
      WARN(c.name << ", " << run.name() << ": heave_settling last set at " << score.settling_time_s << " s; worst 60-s RMS of the start-up while clear "
                  << worst_clear << " m, settled " << worst_settled << " m, spec " << score.spec_tolerance_m << " m");
      CHECK(score.settling_time_s < c.last_set_below_s);
      CHECK(worst_clear < std::max(score.spec_tolerance_m, worst_settled));
    }
  }
}

// Bimodal: the higher order's design for one peak takes over from a first guess that misses
// the other; the bit holds through those take-overs (last set at 647 s, measured), and the
// settled 60-s RMS itself exceeds the spec at times, so only the hold is checked.
TEST_CASE("heave_settling: on the bimodal sea the higher order's bit holds through its first full spectrum's take-over") {
  const codegen::LoadedDesignTables& tables = design_tables();
  sim::RunOptions o;
  o.families = {};
  o.higher_order = true;
  const sim::Scenario s = sim::scenario("bimodal");
  const sim::Trial trial = sim::run_trial(s);
  o.sigma2_m2_s3 = s.imu.sigma2_m2_s3;
  const auto runs = sim::run_filters(tables.view(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
  REQUIRE(runs.size() == 1);
  const sim::Score score = sim::score(runs[0], trial.truth.heave_m, s.sample_rate_hz, true);
  WARN("bimodal: the higher order's heave_settling last set at " << score.settling_time_s << " s");
  CHECK(score.settling_time_s > 544.0);  // the first full spectrum's design, warming up
  CHECK(score.settling_time_s < 704.0);  // not the estimator's six spectra
}
#endif
