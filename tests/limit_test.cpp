// The causal limit: the figures, the FIR check, an independent NumPy/SciPy
// computation, the ordering of the bounds, and the discretization's direction.
#include <catch2/catch.hpp>
#include <cmath>

#include <memory>
#include <numeric>
#include <stdexcept>

#include "heavekit/runtime/heave_observer.h"
#include "limit/from_start.h"
#include "limit/wiener.h"
#include "sea/spectra.h"
#include "sim/events.h"
#include "sim/realized_limit.h"
#include "sim/scenario.h"
#include "test_support.h"

using namespace heavekit;
using heavekit::test::rel_diff;

namespace {
limit::LimitOptions paper_sea(double sigma2) {
  limit::LimitOptions o;
  o.heave_density = [](double w) { return sea::jonswap(w, 6.0, 0.63, 3.3); };
  o.sigma2 = sigma2;
  return o;
}
}  // namespace

TEST_CASE("the causal limit on the paper's sea: 0.0196 m at σn² = 1e-6 and 0.1028 m at 1e-4, within 1 %") {
  for (const auto& [sigma2, expected, numpy] : {std::tuple{1e-6, 0.0196, 0.01955}, std::tuple{1e-4, 0.1028, 0.10235}}) {
    INFO("σn² " << sigma2);
    const limit::LimitResult r = limit::causal_limit(paper_sea(sigma2));
    CHECK(rel_diff(r.causal_rms_m, expected) < 0.01);  // the independent figures
    CHECK(rel_diff(r.causal_rms_m, numpy) < 2e-3);     // tests/data/causal_limit_reference.py
    CHECK(r.parseval_rel_error < 1e-9);
    REQUIRE(r.fir.checked);
    CHECK(r.fir.rel_diff > -0.005);  // the FIR Wiener filter with zero DC gain, 500 s at the grid's 16 Hz
    CHECK(r.fir.rel_diff < 0.01);
    CHECK(r.check == limit::CheckStatus::passed);
    CHECK(r.signal_rms_m == Approx(1.5).epsilon(0.002));
  }
}

TEST_CASE("non-causal ≤ delayed ≤ causal, the delayed error falls with the delay, and matches NumPy") {
  limit::LimitOptions o = paper_sea(1e-6);
  o.fir_check = false;
  const double numpy_delayed[] = {0.01696, 0.00841};  // D = 1 s, 5 s
  double previous = INFINITY;
  for (double d : {0.0, 1.0, 5.0, 20.0}) {
    o.delay_s = d;
    const limit::LimitResult r = limit::causal_limit(o);
    CHECK(r.delayed_rms_m <= previous);
    CHECK(r.delayed_rms_m >= r.noncausal_rms_m);
    if (d == 0.0) CHECK(r.delayed_rms_m == r.causal_rms_m);
    if (d == 1.0) CHECK(rel_diff(r.delayed_rms_m, numpy_delayed[0]) < 3e-3);
    if (d == 5.0) CHECK(rel_diff(r.delayed_rms_m, numpy_delayed[1]) < 3e-3);
    previous = r.delayed_rms_m;
  }
  CHECK(rel_diff(limit::causal_limit(o).noncausal_rms_m, 0.00170) < 3e-3);
}

TEST_CASE("the FIR check: longer filters approach the limit from above - a ramp costs more at finite length") {
  limit::LimitOptions o = paper_sea(1e-6);
  o.fir_taps = o.fir_taps_max = 4000;
  const auto short_fir = limit::causal_limit(o);
  o.fir_taps = o.fir_taps_max = 16000;
  const auto long_fir = limit::causal_limit(o);
  CHECK(short_fir.fir.rel_diff > long_fir.fir.rel_diff);
  CHECK(long_fir.fir.rel_diff > 0.0);
  CHECK(long_fir.fir.rel_diff < 0.004);
  o.fir_taps = o.fir_taps_max = 8000;
  o.bias = limit::Bias::ramp;
  const auto ramp = limit::causal_limit(o);
  o.bias = limit::Bias::constant;
  const auto constant = limit::causal_limit(o);
  o.bias = limit::Bias::none;
  const auto none = limit::causal_limit(o);
  CHECK(ramp.fir.rms_m > constant.fir.rms_m);
  CHECK(constant.fir.rms_m > none.fir.rms_m);
  CHECK(ramp.causal_rms_m == constant.causal_rms_m);  // free in the limit (limit/wiener.h)
}

TEST_CASE("the sampled FIR model approaches the grid's limit from below as its rate grows, and meets it at its rate") {
  // Sampled white noise of per-sample variance σn²·fs ignores the averaging such a sample
  // implies, so the unconstrained discrete filter is slightly optimistic, by O(Ts). At the
  // grid's own rate (16 Hz) both solve one problem: the FIR lies just above.
  limit::LimitOptions o = paper_sea(1e-6);
  o.bias = limit::Bias::none;
  o.fir_taps = 4000;
  o.fir_rate_hz = 4.0;
  const auto slow = limit::causal_limit(o);
  o.fir_rate_hz = 16.0;
  o.fir_taps = 8000;
  const auto fast = limit::causal_limit(o);
  CHECK(slow.fir.unconstrained_rms_m < fast.fir.unconstrained_rms_m);
  CHECK(fast.fir.unconstrained_rms_m >= fast.causal_rms_m * (1 - 1e-6));
  CHECK(rel_diff(fast.fir.unconstrained_rms_m, fast.causal_rms_m) < 1e-3);
}

TEST_CASE("limit options are validated with the field and the value") {
  limit::LimitOptions o = paper_sea(1e-6);
  o.sigma2 = -1;
  CHECK_THAT(o.validate(), Catch::Contains("sigma2") && Catch::Contains("-1"));
  o = paper_sea(1e-6);
  o.band_high_rad_s = 0.1;
  CHECK_THAT(o.validate(), Catch::Contains("band"));
  o = paper_sea(1e-6);
  o.fir_rate_hz = 3.0;
  CHECK_THAT(o.validate(), Catch::Contains("fir_rate_hz"));
  CHECK_THROWS_WITH(limit::bias_from_string("linear"), Catch::Contains("linear"));
}

TEST_CASE("the bias walk: the limit rises with qb, the FIR on the walk's own correlation agrees, the corner has converged") {
  // realistic-mems' sensor (60 µg/√Hz, 15 µg at 100 s) under Hs 4 m, Tp 10 s.
  limit::LimitOptions o;
  o.heave_density = [](double w) { return sea::jonswap(w, 4.0, 2.0 * M_PI / 10.0, 3.3); };
  o.sigma2 = 1.731e-7;
  o.log2_points = 20;
  o.fir_taps = o.fir_taps_max = 4000;
  const limit::LimitResult white = limit::causal_limit(o);
  o.bias_random_walk_m2_s5 = 6.492e-10;
  const limit::LimitResult walk = limit::causal_limit(o);
  INFO("white " << white.causal_rms_m << " m, with the walk " << walk.causal_rms_m << " m; FIR " << walk.fir.rms_m << " m");
  CHECK(walk.causal_rms_m > 1.15 * white.causal_rms_m);  // measured: 9.1 → 11.3 mm
  CHECK(walk.noncausal_rms_m >= white.noncausal_rms_m);
  // The FIR solves the sampled problem from the Gauss–Markov correlation in closed form, in
  // the time domain (Levinson, Σh = 0): it cannot beat the factorization, and comes close.
  REQUIRE(walk.fir.checked);
  CHECK(walk.fir.rel_diff > -0.005);
  CHECK(walk.fir.rel_diff < 0.02);
  CHECK(walk.check == limit::CheckStatus::passed);
  // A corner four times lower (a walk correlated four times longer) moves it by under 0.5 %.
  o.walk_corner /= 4.0;
  o.fir_check = false;
  CHECK(rel_diff(limit::causal_limit(o).causal_rms_m, walk.causal_rms_m) < 0.005);
  // The scale error: s·√m0 in quadrature, in every bound.
  o.walk_corner *= 4.0;
  o.scale_error = 1e-3;
  const limit::LimitResult scaled = limit::causal_limit(o);
  CHECK(scaled.scale_floor_rms_m == Approx(1e-3 * walk.signal_rms_m));
  CHECK(scaled.causal_rms_m == Approx(std::hypot(walk.causal_rms_m, scaled.scale_floor_rms_m)).epsilon(1e-9));
  CHECK(scaled.noncausal_rms_m == Approx(std::hypot(walk.noncausal_rms_m, scaled.scale_floor_rms_m)).epsilon(1e-9));
  // Bad values name themselves.
  o.bias_random_walk_m2_s5 = -1e-9;
  CHECK_THAT(o.validate(), Catch::Contains("bias_random_walk_m2_s5") && Catch::Contains("-1e-09"));
  o.bias_random_walk_m2_s5 = 0.0;
  o.scale_error = NAN;
  CHECK_THAT(o.validate(), Catch::Contains("scale_error"));
}


#ifndef HEAVEKIT_SANITIZED  // 2^21-2^23 grids and 16 000-tap FIRs: tens of seconds under ASan
namespace {
limit::LimitOptions long_swell(double lo, double hi, double taper) {  // limit --hs 4 --omega-p 0.2513 --sigma2 1.73e-7
  limit::LimitOptions o;
  o.heave_density = [](double w) { return sea::jonswap(w, 4.0, 0.2513, 3.3); };
  o.band_low_rad_s = lo;
  o.band_high_rad_s = hi;
  o.edge_taper = taper;
  o.sigma2 = 1.73e-7;
  o.delay_s = 150.0;
  return o;
}
}  // namespace

TEST_CASE("the default band follows the peak: the issue's long swell gets the figures of --band 0.1,3, checked") {
  const limit::Band band = limit::default_band(0.2513);
  CHECK(band.low_rad_s == Approx(0.35 * 0.2513));
  CHECK(band.high_rad_s == 3.0);
  CHECK(limit::default_band(0.63).low_rad_s == 0.2);
  CHECK(limit::default_band(2.1).high_rad_s == Approx(4.8 * 2.1));
  const limit::LimitResult by_default = limit::causal_limit(long_swell(band.low_rad_s, band.high_rad_s, 0.01));
  const limit::LimitResult wide = limit::causal_limit(long_swell(0.1, 3.0, 0.01));
  CHECK(rel_diff(by_default.causal_rms_m, wide.causal_rms_m) < 0.02);
  CHECK(rel_diff(by_default.delayed_rms_m, wide.delayed_rms_m) < 0.02);
  CHECK(by_default.check == limit::CheckStatus::passed);
  REQUIRE(by_default.delayed_fir.checked);
  CHECK(by_default.delayed_fir.rel_diff > -0.005);  // the FIR of lag D solves the same problem: above the limit
  CHECK(by_default.delayed_fir.rel_diff < 0.05);
  CHECK(by_default.delayed_rms_m < 1.1 * by_default.noncausal_rms_m);  // was 8x it with the sharp band
}
#endif

#ifndef HEAVEKIT_SANITIZED  // 2^21-2^23 grids and 16 000-tap FIRs: tens of seconds under ASan
TEST_CASE("a sharp band edge near the peak fails the check - the taper mends it") {
  // The case: the band 0.2-3 rad/s cuts at 0.8 ωp. Untapered, the cepstrum cannot
  // resolve the cut and the limit lands 10 % above a causal FIR: the check must say so.
  const limit::LimitResult sharp = limit::causal_limit(long_swell(0.2, 3.0, 0.0));
  CHECK(sharp.check == limit::CheckStatus::failed);
  CHECK(sharp.fir.rel_diff < -0.05);
  CHECK_THAT(sharp.check_reason, Catch::Contains("below the causal limit"));
  const limit::LimitResult tapered = limit::causal_limit(long_swell(0.2, 3.0, 0.01));
  CHECK(tapered.check == limit::CheckStatus::passed);
  CHECK(tapered.fir.rel_diff > -0.005);
  // Against a grid four times finer (2^23 points): the tapered limit has converged.
  limit::LimitOptions fine = long_swell(0.2, 3.0, 0.01);
  fine.log2_points = 23;
  fine.fir_check = false;
  CHECK(rel_diff(limit::causal_limit(fine).causal_rms_m, tapered.causal_rms_m) < 2e-3);
}
#endif

TEST_CASE("a FIR below the grid's rate cannot judge the limit, and says so") {
  limit::LimitOptions o = paper_sea(1e-2);
  o.fir_rate_hz = 2.0;
  const limit::LimitResult r = limit::causal_limit(o);
  CHECK(r.fir.rel_diff < -0.005);  // the coarser problem beats the 16 Hz limit...
  CHECK(r.check == limit::CheckStatus::skipped);  // ...which proves nothing
  CHECK_THAT(r.check_reason, Catch::Contains("coarser problem"));
}

#ifndef HEAVEKIT_SANITIZED  // 2^21-2^23 grids and 16 000-tap FIRs: tens of seconds under ASan
TEST_CASE("from power-on: the Kalman yardstick settles on the fitted sea's causal limit, and never rises") {
  limit::FromStartOptions o;
  const double wp = sea::omega_p_from_period(11.0);
  o.sea.heave_density = [wp](double w) { return sea::jonswap(w, 4.0, wp, 3.3); };
  o.sea.band_low_rad_s = 0.2;
  o.sea.band_high_rad_s = 3.0;
  o.sea.omega_p_rad_s = wp;
  o.sea.sigma2 = 1e-6;
  o.duration_s = 600.0;
  const limit::FromStartResult r = limit::error_from_start(o);
  // Two independent methods on one spectrum: the Riccati recursion against the cepstrum.
  CHECK(rel_diff(r.settled_rms_m, r.limit_of_fit_rms_m) < 0.01);
  CHECK(r.settled_rms_m >= r.limit_of_fit_rms_m * (1 - 1e-3));
  for (std::size_t i = 1; i < r.heave_rms_m.size(); ++i) CHECK(r.heave_rms_m[i] <= r.heave_rms_m[i - 1] * (1 + 1e-9));
  CHECK(r.heave_rms_m.front() < 1.0);           // below the heave's own RMS (1.0 m)
  CHECK(r.bias_rms_m_s2.front() == Approx(0.03).epsilon(0.02));
  CHECK(r.bias_rms_m_s2[120] < 5e-4);           // the bias known to 0.5 mm/s² within two minutes
  CHECK(r.time_to_within_10pct_s < 180.0);
  o.bias_prior_m_s2 = -1.0;
  CHECK_THAT(o.validate(), Catch::Contains("bias_prior_m_s2"));
}
#endif

TEST_CASE("from power-on exactly: the least-squares FIR since power-on falls to the causal limit, never rises, and beats the Kalman filter on the fitted sea") {
  const double wp = sea::omega_p_from_period(11.0);
  limit::LimitOptions lo;
  lo.heave_density = [wp](double w) { return sea::jonswap(w, 4.0, wp, 3.3); };
  lo.sigma2 = 1e-6;
  const limit::ExactFromStart e = limit::exact_error_from_start(lo, 0.03, 600.0);
  REQUIRE(e.heave_rms_m.size() == 601);
  // Two independent methods on one spectrum: the order-recursive Levinson on the sampled
  // correlations against the cepstral factorization (0.6 % above it at 600 s, measured).
  CHECK(e.settled_rms_m >= e.limit_rms_m * (1 - 1e-3));
  CHECK(rel_diff(e.settled_rms_m, e.limit_rms_m) < 0.015);
  for (std::size_t i = 1; i < e.heave_rms_m.size(); ++i) CHECK(e.heave_rms_m[i] <= e.heave_rms_m[i - 1] * (1 + 1e-9));
  CHECK(e.heave_rms_m.front() < 1.0);  // below the heave's own RMS (1.0 m): one sample already tells
  CHECK(e.time_to_within_10pct_s < 120.0);
#ifndef HEAVEKIT_SANITIZED  // the Kalman yardstick: 4 s, a minute under ASan
  // The Kalman filter on the fitted sea (above) carries that fit's heavier flanks: the exact
  // optimum is below it from power-on on (0.0233 against 0.0278 m at 60 s, 0.0203 against
  // 0.0246 at 600 s, measured).
  limit::FromStartOptions k;
  k.sea.heave_density = lo.heave_density;
  k.sea.band_low_rad_s = 0.2, k.sea.band_high_rad_s = 3.0, k.sea.omega_p_rad_s = wp, k.sea.sigma2 = 1e-6;
  k.duration_s = 300.0;
  const limit::FromStartResult kalman = limit::error_from_start(k);
  for (std::size_t t : {0, 10, 30, 60, 120, 300}) CHECK(e.heave_rms_m[t] < kalman.heave_rms_m[t]);
#endif
  // A known bias is found sooner: without the prior the first 30 s are better.
  const limit::ExactFromStart known = limit::exact_error_from_start(lo, 0.0, 60.0);
  CHECK(known.heave_rms_m[30] < e.heave_rms_m[30]);
  CHECK_THROWS_WITH(limit::exact_error_from_start(lo, -1.0, 60.0), Catch::Contains("bias_prior_m_s2") && Catch::Contains("-1"));
  CHECK_THROWS_WITH(limit::exact_error_from_start(lo, 0.03, 5.0), Catch::Contains("duration_s") && Catch::Contains("5"));
}

namespace {
double mean_of(const std::vector<double>& x) { return std::accumulate(x.begin(), x.end(), 0.0) / double(x.size()); }
double sd_of(const std::vector<double>& x) {
  const double m = mean_of(x);
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / double(x.size()));
}
}  // namespace

TEST_CASE("the limit realized on a record: the limit on average over seeds, beaten by no filter, and a filter's multiple of it steadier than of the expectation") {
  // Measured on constant-bias, seeds 1–12 (sim/realized_limit.h): the FIR realized / expected
  // 1.016 ± 0.060; the observer 1.207 ± 0.059 × the limit, 1.17 ± 0.02 × the limit realized.
#ifdef HEAVEKIT_SANITIZED  // the memory checks need one record, not the statistics
  const int seeds = 1;
#else
  const int seeds = 6;
#endif
  std::vector<double> luck, over_limit, over_realized;
  for (int seed = 1; seed <= seeds; ++seed) {
    sim::Scenario scenario = sim::scenario("constant-bias");
    scenario.seed = std::uint64_t(seed);
    const sim::Trial trial = sim::run_trial(scenario);
    runtime::ObserverOptions<double> o;
    o.sigma2 = scenario.imu.sigma2_m2_s3;
    auto observer = std::make_unique<runtime::HeaveObserver<double>>(o);
    std::vector<double> heave(trial.accelerometer_m_s2.size()), motion(heave.size());
    for (std::size_t k = 0; k < heave.size(); ++k) {
      heave[k] = observer->step(trial.accelerometer_m_s2[k]).heave_m;
      motion[k] = trial.accelerometer_m_s2[k] - o.gravity_m_s2;
    }
    const sim::Window window = sim::fixed_window(sim::events_of(scenario), scenario.duration_s);
    const double observer_m = sim::rms_over(heave, trial.truth.heave_m, scenario.sample_rate_hz, window, false);
    const limit::LimitOptions lo = sim::limit_options(scenario);
    const sim::RealizedLimit r = sim::realized_limit(lo, motion, trial.truth.heave_m, scenario.sample_rate_hz, window.begin_s, window.end_s);
    INFO("seed " << seed << ": FIR " << r.rms_m << " m realized, " << r.expected_rms_m << " m expected; observer " << observer_m << " m");
    CHECK(r.rate_hz == 20.0);
    CHECK(r.begin_s == window.begin_s);
    // The FIR (250 s) within 3 % of the limit on its own grid (1.6 %), and never below it.
    CHECK(r.expected_rms_m >= r.limit_rms_m);
    CHECK(r.expected_rms_m < 1.03 * r.limit_rms_m);
    // The optimum beats the best runtime family on the same waves: a block's misalignment by
    // one sample (10 ms) would cost it 1.3 cm here, against the observer's margin of 0.3 cm.
    CHECK(r.realized_limit_m() < observer_m);
    luck.push_back(r.rms_m / r.expected_rms_m);
    over_limit.push_back(observer_m / r.limit_rms_m);
    over_realized.push_back(observer_m / r.realized_limit_m());
  }
  WARN("realized / expected " << mean_of(luck) << " ± " << sd_of(luck) << "; observer over the limit " << mean_of(over_limit) << " ± "
                              << sd_of(over_limit) << ", over the realized " << mean_of(over_realized) << " ± " << sd_of(over_realized));
  for (double x : luck) CHECK((x > 0.85 && x < 1.2));
#ifndef HEAVEKIT_SANITIZED
  CHECK(std::abs(mean_of(luck) - 1.0) < 0.06);            // 1.021 over seeds 1–6
  CHECK(sd_of(over_realized) < 0.6 * sd_of(over_limit));  // 0.025 against 0.065
#endif
}

TEST_CASE("the limit realized: bad input names the field and the value") {
  const sim::Scenario scenario = sim::scenario("constant-bias");
  const limit::LimitOptions lo = sim::limit_options(scenario);
  const std::vector<double> a(1000, 0.0), short_heave(999, 0.0);
  auto message = [&](auto call) {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(message([&] { sim::realized_limit(lo, a, short_heave, 100.0, 0.0, 10.0); }),
             Catch::Contains("heave_m") && Catch::Contains("999"));
  sim::RealizedLimitOptions bad;
  bad.rate_hz = 0.5;
  CHECK_THAT(message([&] { sim::realized_limit(lo, a, a, 100.0, 0.0, 10.0, bad); }), Catch::Contains("rate_hz") && Catch::Contains("0.5"));
  bad = {};
  bad.taps = 10;
  CHECK_THAT(message([&] { sim::realized_limit(lo, a, a, 100.0, 0.0, 10.0, bad); }), Catch::Contains("taps") && Catch::Contains("10"));
  // Too short for the shortest FIR (64 taps, 3.2 s at 20 Hz): nothing scored, said as NaN,
  // not a number made up.
  const std::vector<double> second(100, 0.0);
  CHECK(std::isnan(sim::realized_limit(lo, second, second, 100.0, 0.0, 1.0).rms_m));
  // A record slower than the FIR's 20 Hz is taken at its own rate (simulate --rate 5 had
  // stopped with an error here); one faster by a non-integer ratio, at the nearest divisor.
  const std::vector<double> slow(3000, 0.0);
  const sim::RealizedLimit five = sim::realized_limit(lo, slow, slow, 5.0, 300.0, 600.0);
  CHECK(five.rate_hz == 5.0);
  CHECK(five.block_samples == 1);
  CHECK(five.taps == 1501);
  CHECK(sim::realized_limit(lo, a, a, 30.0, 20.0, 33.0).rate_hz == 15.0);                 // m = round(1.5) = 2
  CHECK(sim::realized_limit(lo, a, a, 50.0, 10.0, 20.0).rate_hz == Approx(50.0 / 3.0));  // m = round(2.5) = 3
  CHECK_THAT(message([&] { sim::realized_limit(lo, a, a, 0.0, 0.0, 10.0); }), Catch::Contains("sample_rate_hz"));
  // A window from the start: the FIR is shortened to fit before it, to 64 taps at least.
  CHECK(sim::realized_limit(lo, a, a, 100.0, 0.0, 10.0).taps == 64);
  CHECK(sim::realized_limit(lo, a, a, 100.0, 5.0, 10.0).taps == 101);
}
