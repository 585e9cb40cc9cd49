// The drift term: its integrals by every variance method and against simulation, which
// families reject a constant bias and which a bias ramp, and the extended laws: each
// minimizes its extended cost, and each is the paper's law when q = 0.
#include <catch2/catch.hpp>
#include <random>

#include "core/units.h"
#include "design/point_design.h"
#include "filters/families.h"
#include "heavekit/runtime/discrete_filter.h"
#include "laws/drift.h"
#include "laws/numeric.h"
#include "laws/standard.h"
#include "laws/zero_displacement.h"
#include "test_support.h"
#include "variance/variance.h"

using namespace heavekit;
using heavekit::test::rel_diff;

TEST_CASE("drift integrals: 2^-3.5/ωc⁵ for H, 25·2^-3.5/ωc⁵ for Hzd at a = 2√2 ωc, by all four methods") {
  for (double wc : {0.01, 0.1, 1.0}) {
    const TransferFunction h = transfer_function(StandardFilter{wc});
    const TransferFunction hzd = transfer_function(ZeroDisplacementFilter{wc, 2 * std::sqrt(2.0) * wc});
    for (auto method : {VarianceMethod::analytic, VarianceMethod::quadrature, VarianceMethod::lyapunov, VarianceMethod::ode}) {
      INFO("ωc " << wc << " method " << to_string(method));
      const VarianceResult s = drift_variance(h, 1.0, method), z = drift_variance(hzd, 1.0, method);
      REQUIRE(s.ok());
      REQUIRE(z.ok());
      const double tol = method == VarianceMethod::analytic || method == VarianceMethod::lyapunov ? 1e-11 : 1e-6;
      CHECK(rel_diff(s.value, laws::standard_drift_variance(wc, 1.0)) < tol);
      CHECK(rel_diff(z.value, laws::zd_drift_variance(wc, 1.0)) < tol);
    }
  }
}

TEST_CASE("zeros at the origin: H, Hll, Hpz have two (reject a bias ramp), Hzd one (rejects a constant bias only)") {
  const TransferFunction families[] = {transfer_function(StandardFilter{0.1}), transfer_function(LeadLagFilter{0.1, -1.0, -0.5}),
                                       transfer_function(PoleZeroFilter{0.1, 1.2, -0.05, -0.2}),
                                       transfer_function(ZeroDisplacementFilter{0.1, 0.28})};
  for (int i = 0; i < 4; ++i) {
    INFO("family " << i);
    TransferFunction once, twice;
    REQUIRE(divide_by_s(families[i], once));
    CHECK(drift_variance(families[i], 1e-9, VarianceMethod::analytic).ok());  // the walk's variance is finite
    const bool double_zero = divide_by_s(once, twice);
    CHECK(double_zero == (i != 3));
    // A ramp r t leaves r·(H/s)(0) for ever: zero only with the double zero.
    CHECK((std::abs(once(std::complex<double>(0.0, 0.0))) == 0.0) == (i != 3));
  }
  // No zero at the origin: the walk's error grows without bound, a typed status.
  const VarianceResult lowpass = drift_variance(TransferFunction({1.0}, {1.0, 1.0}), 1e-9, VarianceMethod::analytic);
  CHECK(lowpass.status == VarianceStatus::marginal);
  CHECK_THAT(lowpass.message, Catch::Contains("no zero at the origin"));
  CHECK(drift_variance(transfer_function(StandardFilter{0.1}), -1.0, VarianceMethod::analytic).status ==
        VarianceStatus::invalid_input);
}

TEST_CASE("a simulated bias random walk through the discrete filter has the variance q·(1/2π)∫|H/s|²") {
  // 10 Hz for 2e5 s, the walk b += √(q Ts) N(0,1), through the runtime's own discretization.
  const double fs = 10.0, q = 1e-6, wc = 0.2;
  runtime::FilterDesign<double> d;
  d.omega_c_rad_s = wc;
  const auto c = runtime::make_coefficients(d, 1.0 / fs, 0.0);
  runtime::DiscreteHeaveFilter<double> f;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> step(0.0, std::sqrt(q / fs));
  double b = 0.0, sum2 = 0.0;
  long count = 0;
  for (long k = 0; k < 2000000; ++k) {
    b += step(rng);
    const double x = f.step(c, b).heave_m;
    if (k > 20000) sum2 += x * x, ++count;
  }
  CHECK(rel_diff(sum2 / count, laws::standard_drift_variance(wc, q)) < 0.08);  // ~5000 correlation times
}

TEST_CASE("a bias step's error energy is Δb² times the same integral (Parseval)") {
  const double fs = 50.0, db = 0.02;
  for (double wc : {0.05, 0.3}) {
    runtime::FilterDesign<double> d;
    d.family = runtime::FilterFamily::pole_zero;
    d.omega_c_rad_s = wc;
    d.gain = 1.3, d.zero_rad_s = -0.4 * wc, d.pole_rad_s = -0.6 * wc;
    const auto c = runtime::make_coefficients(d, 1.0 / fs, 0.0);
    runtime::DiscreteHeaveFilter<double> f;
    f.step(c, 0.0);
    double energy = 0.0;
    for (long k = 0; k < static_cast<long>(400.0 / wc * fs); ++k) energy += std::pow(f.step(c, db).heave_m, 2) / fs;
    const TransferFunction h = transfer_function(PoleZeroFilter{wc, 1.3, -0.4 * wc, -0.6 * wc});
    INFO("ωc " << wc);
    CHECK(rel_diff(energy, db * db * drift_variance(h, 1.0, VarianceMethod::analytic).value) < 2e-3);
  }
}

TEST_CASE("(12'), (22'), (29') minimize the extended costs (11'), (21'), (28') over the sea-state range") {
  for (double wp : {0.25, 0.63, 2.1})
    for (double a : {0.1, 8.0})
      for (double s2 : {1e-9, 1e-2})
        for (double q : {1e-12, 1e-9, 1e-6}) {
          INFO("wp " << wp << " Ap " << a << " s2 " << s2 << " q " << q);
          auto argmin = [&](auto cost) { return laws::minimize_on_log_interval(cost, 1e-5 * wp, 10 * wp); };
          CHECK(rel_diff(laws::extended_standard_cutoff(wp, a, s2, q),
                         argmin([&](double wc) { return laws::extended_standard_cost(wc, wp, a, s2, q); })) < 1e-6);
          CHECK(rel_diff(laws::extended_zd_cutoff(wp, a, s2, q),
                         argmin([&](double wc) { return laws::extended_zd_cost(wc, wp, a, s2, q); })) < 1e-6);
          // (21') is (11') with Ap → R Ap.
          CHECK(rel_diff(laws::extended_lead_lag_cutoff(wp, a, s2, q, 0.7), laws::extended_standard_cutoff(wp, 0.7 * a, s2, q)) <
                1e-15);
        }
}

TEST_CASE("with qb = 0 and Δb = 0 every extended law is the paper's, and the designs are unchanged") {
  for (double wp : {0.25, 0.63, 2.1})
    for (double a : {0.1, 3.0})
      for (double s2 : {1e-9, 1e-4}) {
        CHECK(rel_diff(laws::extended_standard_cutoff(wp, a, s2, 0.0), laws::standard_optimal_cutoff(wp, a, s2)) < 1e-14);
        CHECK(rel_diff(laws::extended_zd_cutoff(wp, a, s2, 0.0), laws::zd_optimal_cutoff(wp, a, s2)) < 1e-14);
        CHECK(rel_diff(laws::extended_lead_lag_cutoff(wp, a, s2, 0.0, 0.8), laws::lead_lag_optimal_cutoff(wp, a, s2, 0.8)) < 1e-14);
        CHECK(laws::extended_standard_cost(0.05, wp, a, s2, 0.0) == Approx(laws::standard_cost(0.05, wp, a, s2)).epsilon(1e-14));
        CHECK(laws::extended_zd_cost(0.05, wp, a, s2, 0.0) == Approx(laws::zd_cost(0.05, wp, a, s2)).epsilon(1e-14));
        const auto R0 = laws::lead_lag_error_scale_factor(wp, a, s2, 3.3, 0.0), R = laws::lead_lag_error_scale_factor(wp, a, s2);
        CHECK(R0.omega_c_rad_s == R.omega_c_rad_s);
      }
  design::DesignOptions options;
  CHECK(options.sensor.intensity_m2_s5() == 0.0);
  options.sensor.bias_step_m_s2 = 0.03;  // recorded, but without a window not in the cost
  CHECK(options.sensor.intensity_m2_s5() == 0.0);
  const design::SeaState sea{0.63, 3.0, 1e-6};
  const auto p = design::design_point(sea, options, nullptr);
  CHECK(p.standard.omega_c_rad_s == Approx(laws::standard_optimal_cutoff(0.63, 3.0, 1e-6)).epsilon(1e-14));
  CHECK(p.zero_displacement.omega_c_rad_s == Approx(laws::zd_optimal_cutoff(0.63, 3.0, 1e-6)).epsilon(1e-14));
  CHECK(p.pole_zero.drift_std_m == 0.0);
}

TEST_CASE("the drift term raises every cutoff, and the optimizer's cost equals the transfer function's") {
  design::DesignOptions options;
  options.sensor.bias_random_walk_m2_s5 = 1e-9;
  options.sensor.bias_step_m_s2 = 0.02;
  options.sensor.bias_step_window_s = 1800.0;
  CHECK(options.sensor.intensity_m2_s5() == Approx(1e-9 + 4e-4 / 1800.0));
  const design::SeaState paper{0.63, 2.12, 1e-6}, drifting{0.63, 2.12, 1e-6, options.sensor.intensity_m2_s5()};
  const auto a = design::design_point(paper, design::DesignOptions{}, nullptr), b = design::design_point(drifting, options, nullptr);
  CHECK(b.standard.omega_c_rad_s > 2 * a.standard.omega_c_rad_s);
  CHECK(b.lead_lag.omega_c_rad_s > 2 * a.lead_lag.omega_c_rad_s);
  CHECK(b.zero_displacement.omega_c_rad_s > 1.5 * a.zero_displacement.omega_c_rad_s);
  CHECK(b.pole_zero.omega_c_rad_s > 1.5 * a.pole_zero.omega_c_rad_s);
  CHECK(b.pole_zero.J <= b.standard.J);
  const TransferFunction h = b.pole_zero.transfer_function(butterworth_zeta);
  const design::PoleZeroVariables& u = b.solve.variables;
  double J_template = 0.0;
  REQUIRE(design::pole_zero_cost(u.data(), drifting, options.cost, butterworth_zeta, J_template));
  CHECK(rel_diff(J_template, design::cost(h, drifting, options.cost)) < 1e-12);
  CHECK(b.pole_zero.drift_std_m > 0.0);
}

TEST_CASE("drift conversions from data-sheet figures") {
  CHECK(units::bias_random_walk_from_instability(20e-6 * units::standard_gravity_m_s2, 100.0) ==
        Approx(3 * std::pow(20e-6 * 9.80665, 2) / 100.0));
  CHECK(units::bias_random_walk_from_stability(1e-3, 3600.0) == Approx(1e-6 / 3600.0));
  CHECK(units::sigma2_from_allan_white_noise(0.01) == Approx(1e-4));
  CHECK_THROWS_WITH(units::bias_random_walk_from_instability(1e-4, 0.0), Catch::Contains("averaging time"));
  // The random walk's Allan deviation at τ_B is B: simulate it.
  const double qb = units::bias_random_walk_from_instability(2e-4, 100.0), fs = 1.0;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> step(0.0, std::sqrt(qb / fs));
  std::vector<double> b(2000000);
  for (std::size_t k = 1; k < b.size(); ++k) b[k] = b[k - 1] + step(rng);
  const std::size_t m = 100;  // τ = 100 s
  double sum = 0.0;
  long n = 0;
  std::vector<double> means;
  for (std::size_t k = 0; k + m <= b.size(); k += m) {
    double s = 0.0;
    for (std::size_t i = 0; i < m; ++i) s += b[k + i];
    means.push_back(s / m);
  }
  for (std::size_t k = 1; k < means.size(); ++k) sum += std::pow(means[k] - means[k - 1], 2), ++n;
  CHECK(std::sqrt(sum / (2.0 * n)) == Approx(2e-4).epsilon(0.03));
}
