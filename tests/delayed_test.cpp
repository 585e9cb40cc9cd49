// Delayed heave (issue 18): the fixed-lag Wiener smoother against the delayed limit of
// limit/wiener.h (an independent computation: spectral factorization of the scenario's
// true spectrum, where the runtime knows only its own periodogram), bias rejection, bias
// steps, float against double, and the delay's range (docs/delayed_heave.md).
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>

#include "codegen/higher_order_writer.h"
#include "heavekit/runtime/delayed_heave.h"
#include "limit/wiener.h"
#include "sim/evaluation.h"
#include "sim/offline.h"
#include "sim/scenario.h"

using namespace heavekit;

namespace {

codegen::LoadedDesignTables default_tables() {
  return codegen::load_design_tables(std::string(HEAVEKIT_SOURCE_DIR) + "/tables/heave_tables.json", std::string());
}

}  // namespace

#ifndef HEAVEKIT_SANITIZED  // a 30-minute record through three smoothers: CI's Release run covers it
namespace {
std::vector<sim::FilterRun> run_pole_zero(const sim::Scenario& s, const sim::Trial& trial, std::vector<double> delays) {
  sim::RunOptions o;
  o.families = {Family::pole_zero};
  o.sigma2_m2_s3 = s.imu.sigma2_m2_s3;
  o.delays_s = std::move(delays);
  return sim::run_filters(default_tables().view(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
}

double delayed_limit(const sim::Scenario& s, double delay_s) {
  limit::LimitOptions options = sim::limit_options(s);
  options.fir_check = false;
  options.delay_s = delay_s;
  return limit::causal_limit(options).delayed_rms_m;
}

}  // namespace

TEST_CASE("constant-bias: the delayed heave within 1.5× its delayed limit at D 5 s and 30 s, 1.6× at 150 s, valid once the estimator's window is full") {
  const sim::Scenario s = sim::scenario("constant-bias");
  const sim::Trial trial = sim::run_trial(s);
  const auto runs = run_pole_zero(s, trial, {5.0, 30.0, 150.0});
  REQUIRE(runs.size() == 1);
  REQUIRE(runs[0].delayed.size() == 3);
  // Measured here: 1.44×, 1.41×, 1.48× (docs/delayed_heave.md); the issue asks 1.5× at 5 s and
  // 2× at 30 and 150 s.
  const double bound[3] = {1.5, 1.5, 1.6};
  for (std::size_t i = 0; i < 3; ++i) {
    const sim::DelayedScore score = sim::score_delayed(runs[0].delayed[i], trial.truth.heave_m, s.sample_rate_hz);
    const double limit = delayed_limit(s, score.delay_s);
    INFO("D " << score.delay_s << " s: RMS " << score.rms_m << " m, limit " << limit << " m, settled at "
              << score.settling_time_s << " s, " << 100 * score.within_spec_share << " % within "
              << score.spec_tolerance_m << " m");
    REQUIRE(score.settled);
    // Valid from the first design on a full 512-s window (the estimator's first full estimate
    // comes at 544 s), less the delay: 540, 515 and 449 s measured.
    CHECK(score.settling_time_s < 560.0);
    CHECK(score.settling_time_s > 400.0);  // not before the window is full: its designs are worse
    CHECK(score.rms_m < bound[i] * limit);
    CHECK(score.rms_m > limit);  // no estimator beats the limit: a score below it is a scoring bug
    CHECK(score.within_spec_share > 0.97);
  }
}

TEST_CASE("transients: a detected 0.1 m/s² bias step costs the delayed heave centimetres at most, and is flagged") {
  const sim::Scenario s = sim::scenario("transients");
  const sim::Trial trial = sim::run_trial(s);
  const auto runs = run_pole_zero(s, trial, {30.0});
  const sim::DelayedRun& d = runs[0].delayed[0];
  const double rate = s.sample_rate_hz;
  double peak = 0.0, before = 0.0;
  bool flagged = false;
  for (auto k = std::size_t(1200 * rate); k < std::size_t(1400 * rate); ++k) {
    const double e = std::fabs(d.heave_m[k] - trial.truth.heave_m[k]);
    double& worst = k < std::size_t(1290 * rate) ? before : peak;
    worst = std::max(worst, e);
    flagged = flagged || (d.status[k] & runtime::heave_bias_step);
  }
  INFO("peak error " << peak << " m after the step, " << before << " m before it");
  CHECK(flagged);
  CHECK(peak < 0.03);  // measured 0.012 m; the real-time output's is 0.17-0.43 m
  CHECK(before < 0.01);
}
TEST_CASE("the offline smoother: within 1.5× the non-causal limit on constant-bias and on a 16 s long swell") {
  for (const bool swell : {false, true}) {
    sim::Scenario s = sim::scenario(swell ? "long-swell" : "constant-bias");
    if (swell) s.sea.systems[0].omega_p_rad_s = 2.0 * M_PI / 16.0;
    const sim::Trial trial = sim::run_trial(s);
    std::vector<double> motion(trial.accelerometer_m_s2.size());
    for (std::size_t k = 0; k < motion.size(); ++k) motion[k] = trial.accelerometer_m_s2[k] - 9.80665;
    sim::OfflineSmootherOptions o;
    o.sigma2 = s.imu.sigma2_m2_s3;
    const double peak = sim::dominant_frequency(motion, s.sample_rate_hz, 0.15);
    const sim::OfflineSmoother smoother = sim::offline_smoother(motion, s.sample_rate_hz, peak, o);
    limit::LimitOptions lo = sim::limit_options(s);
    lo.fir_check = false;
    const double bound = limit::causal_limit(lo).noncausal_rms_m;
    double sum = 0.0;
    for (std::size_t k = smoother.valid_begin; k < smoother.valid_end; ++k)
      sum += std::pow(smoother.heave_m[k] - trial.truth.heave_m[k], 2);
    const double rms = std::sqrt(sum / double(smoother.valid_end - smoother.valid_begin));
    INFO(s.name << ": ωp " << peak << " rad/s, RMS " << rms << " m over samples " << smoother.valid_begin << "-"
                << smoother.valid_end << ", non-causal limit " << bound << " m");
    CHECK(rms < 1.5 * bound);  // measured 1.34× and 1.13×
    CHECK(rms > bound);
  }
}
#endif

TEST_CASE("delayed heave: a constant bias changes nothing (zero-sum kernel), and float follows double") {
  sim::Scenario s = sim::scenario("constant-bias");
  s.duration_s = 900.0;
  s.imu.bias_m_s2 = 0.0;
  const sim::Trial clean = sim::run_trial(s);
  s.imu.bias_m_s2 = 0.05;
  const sim::Trial biased = sim::run_trial(s);
  const codegen::LoadedDesignTables tables = default_tables();
  runtime::DelayedOptions<double> options;
  options.delay_s = 30.0;
  auto run = [&](const std::vector<double>& a, auto zero) {
    using T = decltype(zero);
    runtime::AdaptiveOptions<T> ao;
    ao.sigma2 = T(s.imu.sigma2_m2_s3);
    auto filter = std::make_unique<runtime::AdaptiveHeaveFilter<T>>(tables.view(), ao);
    runtime::DelayedOptions<T> o;
    o.delay_s = T(options.delay_s);
    auto delayed = std::make_unique<runtime::DelayedHeave<T, 384, 128>>(o);
    std::vector<double> out;
    for (double x : a) out.push_back(double(delayed->step(*filter, filter->step(T(x))).heave_m));
    return out;
  };
  const auto a = run(clean.accelerometer_m_s2, 0.0), b = run(biased.accelerometer_m_s2, 0.0);
  const auto f = run(clean.accelerometer_m_s2, 0.0f);
  double bias_effect = 0.0, precision = 0.0, largest = 0.0;
  for (std::size_t k = std::size_t(300 * s.sample_rate_hz); k < a.size(); ++k) {
    bias_effect = std::max(bias_effect, std::fabs(a[k] - b[k]));
    precision = std::max(precision, std::fabs(a[k] - f[k]));
    largest = std::max(largest, std::fabs(a[k]));
  }
  INFO("largest heave " << largest << " m; a 0.05 m/s² bias moves it by " << bias_effect << " m at most; float differs by "
                        << precision << " m at most");
  CHECK(largest > 2.0);
  CHECK(bias_effect < 1e-3);
  CHECK(precision < 1e-3);
}

TEST_CASE("delayed heave: a delay outside [1 s, the maximum] is clamped and says so") {
  const codegen::LoadedDesignTables tables = default_tables();
  auto filter = std::make_unique<runtime::AdaptiveHeaveFilter<double>>(tables.view(), runtime::AdaptiveOptions<double>{});
  for (const double requested : {0.2, 1e6, double(NAN)}) {
    runtime::DelayedOptions<double> o;
    o.delay_s = requested;
    auto delayed = std::make_unique<runtime::DelayedHeave<double, 64, 16>>(o);
    const auto out = delayed->step(*filter, filter->step(9.80665));
    INFO("requested " << requested << " s, running " << delayed->delay_s() << " s");
    CHECK((out.status & runtime::heave_design_refused) != 0);
    CHECK((out.status & runtime::heave_settling) != 0);
    CHECK(delayed->delay_s() >= 1.0);
    CHECK(delayed->delay_s() <= (runtime::DelayedHeave<double, 64, 16>::max_delay_s(25, 100.0)));
  }
  runtime::DelayedOptions<double> o;
  o.delay_s = 4.5;
  runtime::DelayedHeave<double, 64, 16> fits(o);
  CHECK((fits.step(*filter, filter->step(9.80665)).status & runtime::heave_design_refused) == 0);
  CHECK(fits.delay_s() == Approx(4.5));
}

TEST_CASE("the offline smoother on a record shorter than its edge zones: no interior, and no error") {
  std::vector<double> a(6000);  // 60 s at 100 Hz of a 10 s wave: 8 periods each side is 160 s
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = -0.4 * std::sin(0.63 * double(k) / 100.0);
  sim::OfflineSmootherOptions o;
  o.sigma2 = 1e-6;
  const sim::OfflineSmoother s = sim::offline_smoother(a, 100.0, 0.63, o);
  CHECK(s.heave_m.size() == a.size());
  CHECK(s.valid_begin == s.valid_end);
  for (double x : s.heave_m) REQUIRE(std::isfinite(x));
  CHECK_THROWS_AS(sim::offline_smoother(std::vector<double>(3, 0.0), 100.0, 0.63, o), std::invalid_argument);
}

// A controller spreads the kernel's design over samples (design_units_per_step, the C
// interface's default 1): no sample holds a whole design, the old kernel serves until the new
// one is done. The heave is the same but for the seconds each new kernel comes later.
TEST_CASE("delayed heave: a design spread over samples gives the heave of a design done at once") {
  sim::Scenario s = sim::scenario("realistic-mems");
  s.duration_s = 1200.0;
  const sim::Trial trial = sim::run_trial(s);
  const codegen::LoadedDesignTables tables = default_tables();
  auto run = [&](std::size_t units, std::size_t& steps_designing) {
    runtime::AdaptiveOptions<float> ao;
    ao.sigma2 = float(s.imu.sigma2_m2_s3);
    auto filter = std::make_unique<runtime::AdaptiveHeaveFilter<float>>(tables.view(), ao);
    runtime::DelayedOptions<float> o;
    o.delay_s = 30.0f;
    o.design_units_per_step = units;
    auto delayed = std::make_unique<runtime::DelayedHeave<float, 384, 128>>(o);
    std::vector<double> out;
    steps_designing = 0;
    for (double x : trial.accelerometer_m_s2) {
      out.push_back(double(delayed->step(*filter, filter->step(float(x))).heave_m));
      steps_designing += delayed->designing();
    }
    return out;
  };
  std::size_t at_once = 0, spread = 0;
  const auto a = run(0, at_once), b = run(1, spread);
  const std::size_t delay = std::size_t(30 * s.sample_rate_hz), begin = std::size_t(600 * s.sample_rate_hz);
  double e_a = 0.0, e_b = 0.0;
  std::size_t n = 0;
  for (std::size_t k = begin; k + delay < trial.truth.heave_m.size(); ++k, ++n) {
    e_a += std::pow(a[k + delay] - trial.truth.heave_m[k], 2);
    e_b += std::pow(b[k + delay] - trial.truth.heave_m[k], 2);
  }
  e_a = std::sqrt(e_a / double(n)), e_b = std::sqrt(e_b / double(n));
  INFO("delayed RMS error at once " << e_a << " m, spread " << e_b << " m; steps spent designing " << spread);
  CHECK(at_once == 0);                       // done within the step that asked for it
  CHECK(spread > 500 * 8);                   // at least eight designs of ~640 units each
  CHECK(spread < trial.accelerometer_m_s2.size() / 10);
  CHECK(std::fabs(e_b / e_a - 1.0) < 0.05);  // the same heave, within 5 %
}
