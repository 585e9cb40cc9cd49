// Each closed form pinned against its numeric counterpart, at the edges of the range and
// inside it; and every disagreement `verify` reports, so a regression either way fails.
#include <catch2/catch.hpp>
#include <set>

#include "core/step_response.h"
#include "filters/families.h"
#include "laws/lead_lag.h"
#include "laws/numeric.h"
#include "laws/standard.h"
#include "laws/verify.h"
#include "laws/zero_displacement.h"
#include "test_support.h"

using namespace heavekit;
using namespace heavekit::laws;
using heavekit::test::rel_diff;

namespace {
const double kRatios[] = {0.01, 0.127, 0.5, 0.9};
const double kOmegaP[] = {0.2, 0.63, 2.0};
}  // namespace

TEST_CASE("(7) exact form equals the transfer function's error - its asymptote converges at fourth order") {
  for (double wp : kOmegaP)
    for (double r : kRatios) {
      const double e = relative_error(transfer_function(StandardFilter{r * wp}), wp);
      CHECK(rel_diff(standard_error(r * wp, wp), e) < 1e-13);
    }
  const double d1 = rel_diff(standard_error_asymptote(0.01, 1.0), standard_error(0.01, 1.0));
  const double d2 = rel_diff(standard_error_asymptote(0.02, 1.0), standard_error(0.02, 1.0));
  CHECK(d2 / d1 == Approx(16.0).epsilon(0.01));
}

TEST_CASE("(12), (22), (29) minimize (11), (21), (28) as printed, at the edges of the sea-state range") {
  for (double wp : {0.2, 2.0})
    for (double a : {0.1, 8.0})
      for (double s2 : {1e-7, 1e-2}) {
        INFO("wp " << wp << " Ap " << a << " s2 " << s2);
        auto argmin = [&](auto cost) { return minimize_on_log_interval(cost, 1e-5 * wp, 10 * wp); };
        CHECK(rel_diff(standard_optimal_cutoff(wp, a, s2), argmin([&](double wc) { return standard_cost(wc, wp, a, s2); })) < 1e-6);
        CHECK(rel_diff(lead_lag_optimal_cutoff(wp, a, s2, 0.7),
                       argmin([&](double wc) { return lead_lag_cost(wc, wp, a, s2, 0.7); })) < 1e-6);
        CHECK(rel_diff(zd_optimal_cutoff(wp, a, s2), argmin([&](double wc) { return zd_cost(wc, wp, a, s2); })) < 1e-6);
      }
}

TEST_CASE("(12) approaches the optimum of the exact cost only as ωc/ωp → 0") {
  auto exact_optimum = [](double wp, double a, double s2) {
    return minimize_on_log_interval(
        [&](double wc) {
          const double e = relative_error(transfer_function(StandardFilter{wc}), wp);
          return a * a * e * e + standard_noise_variance_numeric(wc, s2);
        },
        1e-4 * wp, 0.99 * wp);
  };
  // Low noise, large waves: ωc/ωp ≈ 0.006, the law is within 1e-6.
  CHECK(rel_diff(standard_optimal_cutoff(1.0, 8.0, 1e-7), exact_optimum(1.0, 8.0, 1e-7)) < 1e-6);
  // High noise, small waves: ωc/ωp ≈ 0.5, the asymptotic law is off by tens of percent.
  CHECK(rel_diff(standard_optimal_cutoff(0.2, 0.1, 1e-2), exact_optimum(0.2, 0.1, 1e-2)) > 0.1);
}

TEST_CASE("(4) is the bias-step response of H - the stated T is the damped period, not a time constant") {
  for (double wc : {0.02, 0.3}) {
    const auto h = transfer_function(StandardFilter{wc});
    std::vector<double> t;
    for (int i = 0; i <= 400; ++i) t.push_back(i * 1.0 / wc);
    const auto y = step_response(h, t);
    double peak = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      peak = std::max(peak, std::abs(y[i]));
      worst = std::max(worst, std::abs(y[i] - standard_bias_step_response(t[i], wc, 1.0)));
    }
    CHECK(worst / peak < 1e-8);
    // T = 2√2π/ωc = 2π/ωn, 2π times the envelope time constant √2/ωc.
    CHECK(standard_time_constant_as_printed(wc) / (std::sqrt(2.0) / wc) == Approx(2 * M_PI));
    // The 2 % settling time is about 1.2 T.
    CHECK(settling_time_s(h) / standard_time_constant_as_printed(wc) == Approx(1.21).margin(0.02));
  }
}

TEST_CASE("(16)-(18) equal the transfer function's error - (19), (20) solve it, and agree with Newton") {
  for (double wp : kOmegaP)
    for (double r : kRatios) {
      INFO("wp " << wp << " ratio " << r);
      const double wc = r * wp;
      const auto hll = transfer_function(LeadLagFilter{wc, 0.7, 0.4});
      CHECK(rel_diff(lead_lag_error(wc, wp, 0.7, 0.4), relative_error(hll, wp)) < 1e-12);
      const LeadLagParameters law = lead_lag_parameters_as_printed(wc, wp);
      const LeadLagParameters newton = lead_lag_parameters_numeric(wc, wp);
      const LeadLagParameters derived = lead_lag_parameters_derived(wc, wp);
      CHECK(rel_diff(law.v, newton.v) < 1e-9);
      CHECK(rel_diff(law.w_rad_s, newton.w_rad_s) < 1e-9);
      CHECK(rel_diff(law.v, derived.v) < 1e-12);
      CHECK(relative_error(transfer_function(LeadLagFilter{wc, law.v, law.w_rad_s}), wp) < 1e-12);
    }
}

TEST_CASE("the printed lead-lag law gives a stable, non-minimum-phase near all-pass with v < 0") {
  for (double r : kRatios) {
    const LeadLagParameters p = lead_lag_parameters_as_printed(r * 0.63, 0.63);
    CHECK(p.v < -0.99);
    CHECK(-p.w_rad_s > 0.0);          // the zero of v(s + w)/(s + vw) is in the right half-plane
    CHECK(-p.v * p.w_rad_s < 0.0);    // its pole is in the left half-plane
    CHECK(transfer_function(LeadLagFilter{r * 0.63, p.v, p.w_rad_s}).stability() == Stability::stable);
  }
}

TEST_CASE("the lead-lag magnitude claim holds at the paper's Fig. 5 example and fails near ωc/ωp = 0.9") {
  auto worst_in_band = [](double wc, double wp) {
    const LeadLagParameters p = lead_lag_parameters_as_printed(wc, wp);
    const auto hll = transfer_function(LeadLagFilter{wc, p.v, p.w_rad_s});
    const auto h = transfer_function(StandardFilter{wc});
    double worst = 0.0;
    for (int i = 0; i <= 20; ++i) {
      const double w = wp * std::pow(4.0, i / 20.0) / 2.0;
      worst = std::max(worst, std::abs(hll.magnitude(w) / h.magnitude(w) - 1.0));
    }
    return worst;
  };
  CHECK(worst_in_band(0.08, 0.63) < 0.1);
  CHECK(worst_in_band(0.9 * 0.63, 0.63) > 0.5);
}

TEST_CASE("the error scale factor R: fixed point converges to a value in (0, 1) on JONSWAP seas") {
  for (double s2 : {1e-7, 1e-4, 1e-2}) {
    const ErrorScaleFactor R = lead_lag_error_scale_factor(0.63, 3.0, s2);
    CHECK(R.converged);
    CHECK(R.R > 0.3);
    CHECK(R.R < 1.0);
    CHECK(rel_diff(R.omega_c_rad_s, lead_lag_optimal_cutoff(0.63, 3.0, s2, R.R)) < 1e-9);
    CHECK(rel_diff(lead_lag_error_ratio(R.omega_c_rad_s, 0.63, 3.3), R.R) < 1e-8);
  }
}

TEST_CASE("(24), (25) against the transfer function - printed (26) disagrees, the corrected form agrees") {
  for (double wp : kOmegaP)
    for (double r : kRatios) {
      INFO("wp " << wp << " ratio " << r);
      const double wc = r * wp;
      for (double a : {-wc, 0.0, 2.5 * wc})
        CHECK(rel_diff(zd_error(wc, wp, a), relative_error(transfer_function(ZeroDisplacementFilter{wc, a}), wp)) < 1e-11);
      const double a_opt = zd_optimal_a(wc, wp);
      const double e_opt = relative_error(transfer_function(ZeroDisplacementFilter{wc, a_opt}), wp);
      const double e_brent = relative_error(transfer_function(ZeroDisplacementFilter{wc, zd_optimal_a_numeric(wc, wp)}), wp);
      CHECK(e_opt <= e_brent * (1 + 1e-12));
      CHECK(rel_diff(zd_min_error_corrected(wc, wp), e_opt) < 1e-10);
    }
  // Printed (26): wrong at finite ratio, right asymptotically.
  CHECK(rel_diff(zd_min_error_as_printed(0.5, 1.0), zd_min_error_corrected(0.5, 1.0)) > 0.05);
  CHECK(rel_diff(zd_min_error_as_printed(0.001, 1.0), zd_min_error_corrected(0.001, 1.0)) < 1e-6);
}

TEST_CASE("(27) is exact at a = 2√2 ωc, nine times (10) - at the exact a_opt it is only asymptotic") {
  for (double wc : {0.01, 0.1, 1.0}) {
    CHECK(rel_diff(zd_noise_variance(wc, 1e-4), zd_noise_variance_numeric(wc, 2 * std::sqrt(2.0) * wc, 1e-4)) < 1e-12);
    CHECK(zd_noise_variance(wc, 1.0) / standard_noise_variance(wc, 1.0) == Approx(9.0).epsilon(1e-14));
  }
  CHECK(rel_diff(zd_noise_variance(0.5, 1.0), zd_noise_variance_numeric(0.5, zd_optimal_a(0.5, 1.0), 1.0)) > 0.05);
}

TEST_CASE("verify reports exactly the known disagreements, and nothing else") {
  VerifyOptions options;
  options.ratio_count = 12;
  options.omega_p_count = 3;
  REQUIRE(options.validate().empty());
  const VerifyReport report = verify_laws(options);
  std::multiset<std::string> disagree;
  for (const Check& c : report.checks)
    if (!c.agree) disagree.insert(c.equation + ": " + c.quantity);
  const std::multiset<std::string> expected{
      "4: time constant T = 2√2π/ωc",
      "15: magnitude nearly unchanged: |Hll/H| over 0.5 ωp .. 2 ωp",
      "26: minimal error ezd(a_opt) as printed",
  };
  CHECK(disagree == expected);
  for (const Check& c : report.checks) {
    INFO(c.equation << " " << c.quantity);
    CHECK((c.agree || !c.reason.empty()));  // every disagree says why
    CHECK(std::isfinite(c.max_rel_error));
  }
}

TEST_CASE("verify options are validated with the field and value") {
  VerifyOptions o;
  o.tolerance = -1;
  CHECK_THAT(o.validate(), Catch::Contains("tolerance") && Catch::Contains("-1"));
  o = VerifyOptions{};
  o.ratio_max = 1.5;
  CHECK_THAT(o.validate(), Catch::Contains("ratio_max"));
  o = VerifyOptions{};
  o.sigma2 = {1e-4, std::nan("")};
  CHECK_THAT(o.validate(), Catch::Contains("sigma2"));
  o = VerifyOptions{};
  o.error_scale_factor = 0.0;
  CHECK_THAT(o.validate(), Catch::Contains("error_scale_factor"));
}
