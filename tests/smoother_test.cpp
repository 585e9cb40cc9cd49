// The observer's delayed heave (runtime/fixed_lag_smoother.h): its own error against the
// delayed Wiener limit of the same model (limit/wiener.h, by spectral factorization: an
// independent computation), and its scores on simulated seas against the delayed limit and
// the FIR delayed output (runtime/delayed_heave.h) run beside it on the same record.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>

#include "../tables/heave_tables.hpp"
#include "heavekit/runtime/fixed_lag_smoother.h"
#include "observer_support.h"
#include "limit/wiener.h"
#include "sim/evaluation.h"
#include "sim/events.h"
#include "sim/scenario.h"

using namespace heavekit;

TEST_CASE("the smoother's own error falls with the lag, to the delayed Wiener limit of its model") {
  runtime::SeaModel m = runtime::jonswap_shape(3.3);
  for (int k = 0; k < runtime::SeaModel::pairs; ++k) m.log_omega[k] += std::log(0.63);
  m.log_omega_zero += std::log(0.63);
  m.omega_lowpass *= 0.63;
  runtime::ObserverDesignOptions o;
  o.sample_rate_hz = 100.0;
  o.sigma2 = 1e-6;
  // The observer's floor on the walk, in the limit too: with a near-constant bias (1e-14) the
  // steady filter's bias mode takes 10⁴ s to settle, and a Monte Carlo run reads 7 % above
  // the gains' 1σ after 2·10⁴ s; at 1e-10, 1.3 % (2.34 against 2.31 mm at D = 30 s, measured).
  o.bias_walk_m2_s5 = 1e-10;
  const runtime::ObserverDesign d = runtime::design_observer(m, o);
  REQUIRE(d.valid);
  limit::LimitOptions lim = test::model_limit_options(m, o.sigma2, o.bias_walk_m2_s5);
  double previous = d.heave_sd_m;
  for (double delay : {1.0, 2.0, 5.0, 10.0, 30.0, 60.0}) {
    static runtime::FixedLagSmoother<double, 6000> smoother(1.0, 100.0);
    smoother = runtime::FixedLagSmoother<double, 6000>(delay, 100.0);
    smoother.on_design(d);
    lim.delay_s = delay - 0.25;  // the sums reach D less one stride (fixed_lag_smoother.h)
    const limit::LimitResult bounds = limit::causal_limit(lim);
    const double wiener = bounds.delayed_rms_m;
    WARN("non-causal " << bounds.noncausal_rms_m);
    WARN("D " << delay << " s: smoother 1σ " << smoother.heave_sd_m() << " m, delayed Wiener limit of its model " << wiener
              << " m, filter 1σ " << d.heave_sd_m << " m");
    INFO("D " << delay);
    CHECK(smoother.heave_sd_m() < previous);
    CHECK(smoother.heave_sd_m() >= 0.97 * wiener);
    CHECK(smoother.heave_sd_m() == Approx(wiener).epsilon(0.05));
    previous = smoother.heave_sd_m();
  }
}

TEST_CASE("on constant-bias the smoother beats the FIR delayed output at D = 2 and 5 s, near the delayed limit, in double and float") {
  const sim::Scenario scenario = sim::scenario("constant-bias");
  const sim::Trial trial = sim::run_trial(scenario);
  const double rate = scenario.sample_rate_hz;
  sim::RunOptions o;
  o.sigma2_m2_s3 = scenario.imu.sigma2_m2_s3;
  o.bias_walk_m2_s5 = scenario.imu.bias_random_walk_m2_s5;
  o.families = {};
  o.observer = true;
  o.delays_s = {2.0, 5.0};
  const runtime::DesignTableView view = runtime::view_of<tables::Table>();
  const auto runs = sim::run_filters(view, trial.accelerometer_m_s2, rate, o);
  REQUIRE(runs.size() == 1);
  REQUIRE(runs[0].delayed.size() == 4);  // the FIR at 2 and 5 s, then the smoother at 2 and 5 s
  const sim::Window window = sim::fixed_window(sim::events_of(scenario), scenario.duration_s);
  // Measured (docs/observer.md): FIR 1.49× and 1.42×, the smoother 1.23× and 1.31× the delayed limit.
  for (std::size_t i = 0; i < 2; ++i) {
    const sim::DelayedRun& fir = runs[0].delayed[i];
    const sim::DelayedRun& smoothed = runs[0].delayed[2 + i];
    REQUIRE(fir.method == "fir");
    REQUIRE(smoothed.method == "fixed_lag");
    limit::LimitOptions lim = sim::limit_options(scenario);
    lim.delay_s = fir.delay_s;
    lim.fir_check = false;
    const double limit = limit::causal_limit(lim).delayed_rms_m;
    const double fir_m = sim::rms_over_produced(fir.heave_m, trial.truth.heave_m, rate, window, true);
    const double smoothed_m = sim::rms_over_produced(smoothed.heave_m, trial.truth.heave_m, rate, window, true);
    WARN("D " << fir.delay_s << " s: FIR " << fir_m / limit << "×, smoother " << smoothed_m / limit << "× the delayed limit");
    INFO("D " << fir.delay_s);
    CHECK(smoothed_m < fir_m);
    CHECK(smoothed_m < 1.4 * limit);
    CHECK(smoothed_m > limit);
  }
  // The same record in float, the observer and its smoother as on a controller.
  runtime::ObserverOptions<float> fo;
  fo.sigma2 = float(o.sigma2_m2_s3);
  fo.bias_walk_m2_s5 = float(o.bias_walk_m2_s5);
  auto observer = std::make_unique<runtime::HeaveObserver<float>>(fo);
  auto smoother = std::make_unique<runtime::FixedLagSmoother<float, 1024>>(5.0f, float(rate));
  observer->attach(*smoother);
  double worst = 0.0;
  bool finite = true;
  const std::vector<double>& twin = runs[0].delayed[3].heave_m;
  const std::size_t lag = std::size_t(std::lround(5.0 * rate));
  for (std::size_t k = 0; k < trial.accelerometer_m_s2.size(); ++k) {
    const auto late = smoother->step(observer->step(float(trial.accelerometer_m_s2[k])));
    finite = finite && std::isfinite(late.heave_m);
    if (k >= lag && double(k) / rate > window.begin_s) worst = std::max(worst, std::fabs(double(late.heave_m) - twin[k - lag]));
  }
  WARN("float against double, D = 5 s: largest difference " << worst << " m");
  CHECK(finite);
  CHECK(worst < 0.005);
}
