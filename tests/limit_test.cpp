// The causal limit: the figures, the FIR check, an independent NumPy/SciPy
// computation, the ordering of the bounds, and the discretization's direction.
#include <catch2/catch.hpp>

#include "limit/wiener.h"
#include "sea/spectra.h"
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
    REQUIRE(r.fir_checked);
    CHECK(std::abs(r.fir_rel_diff) < 0.005);  // the FIR Wiener filter with zero DC gain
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

TEST_CASE("the FIR check: longer filters approach the limit from above; a ramp costs more at finite length") {
  limit::LimitOptions o = paper_sea(1e-6);
  o.fir_taps = 2000;
  const auto short_fir = limit::causal_limit(o);
  o.fir_taps = 8000;
  const auto long_fir = limit::causal_limit(o);
  CHECK(short_fir.fir_rel_diff > long_fir.fir_rel_diff);
  CHECK(long_fir.fir_rel_diff > 0.0);
  CHECK(long_fir.fir_rel_diff < 0.002);
  o.fir_taps = 4000;
  o.bias = limit::Bias::ramp;
  const auto ramp = limit::causal_limit(o);
  o.bias = limit::Bias::constant;
  const auto constant = limit::causal_limit(o);
  o.bias = limit::Bias::none;
  const auto none = limit::causal_limit(o);
  CHECK(ramp.fir_rms_m > constant.fir_rms_m);
  CHECK(constant.fir_rms_m > none.fir_rms_m);
  CHECK(ramp.causal_rms_m == constant.causal_rms_m);  // free in the limit (limit/wiener.h)
}

TEST_CASE("the sampled FIR model approaches the continuous limit from below as its rate grows") {
  // Sampled white noise of per-sample variance σn²·fs ignores the averaging such a sample
  // implies, so the unconstrained discrete filter is slightly optimistic, by O(Ts).
  limit::LimitOptions o = paper_sea(1e-6);
  o.bias = limit::Bias::none;
  o.fir_taps = 4000;
  o.fir_rate_hz = 4.0;
  const auto slow = limit::causal_limit(o);
  o.fir_rate_hz = 16.0;
  o.fir_taps = 8000;
  const auto fast = limit::causal_limit(o);
  CHECK(slow.fir_unconstrained_rms_m < fast.fir_unconstrained_rms_m);
  CHECK(fast.fir_unconstrained_rms_m <= fast.causal_rms_m * (1 + 1e-9));
  CHECK(rel_diff(fast.fir_unconstrained_rms_m, fast.causal_rms_m) < 1e-3);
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
