#include <catch2/catch.hpp>
#include <random>
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "core/units.h"
#include "filters/families.h"
#include "test_support.h"
#include "variance/phillips.h"
#include "variance/variance.h"

using namespace heavekit;
using heavekit::test::rel_diff;

namespace {

// A random stable system of the given order: poles are a mix of real poles and complex
// pairs, some lightly damped (ζ down to 0.02), with magnitudes spread over three decades;
// the numerator has random degree < order and random signed coefficients.
TransferFunction random_stable_system(std::mt19937_64& rng, int order) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, unit(rng)); };
  Polynomial den({1.0});
  int placed = 0;
  while (placed < order) {
    const double magnitude = log_uniform(0.1, 100.0);
    if (order - placed >= 2 && unit(rng) < 0.6) {
      const double zeta = unit(rng) < 0.3 ? log_uniform(0.02, 0.1) : log_uniform(0.1, 1.0);
      den = den * Polynomial({1.0, 2.0 * zeta * magnitude, magnitude * magnitude});
      placed += 2;
    } else {
      den = den * Polynomial({1.0, magnitude});
      placed += 1;
    }
  }
  std::uniform_int_distribution<int> degree(0, order - 1);
  std::vector<double> num(static_cast<std::size_t>(degree(rng) + 1));
  for (double& c : num) c = (unit(rng) < 0.5 ? -1.0 : 1.0) * log_uniform(0.01, 10.0);
  return TransferFunction(Polynomial(num), den.scaled(log_uniform(0.1, 10.0)));
}

}  // namespace

TEST_CASE("four variance methods agree to 1e-9 on 200 random stable systems of orders 1 to 10") {
  std::mt19937_64 rng(20140824);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const int order = 1 + i % 10;
    const TransferFunction h = random_stable_system(rng, order);
    const VarianceResult reference = noise_variance(h, 1.0, VarianceMethod::analytic);
    REQUIRE(reference.ok());
    REQUIRE(reference.value > 0.0);
    for (auto method : {VarianceMethod::quadrature, VarianceMethod::lyapunov, VarianceMethod::ode}) {
      const VarianceResult r = noise_variance(h, 1.0, method);
      INFO("system " << i << " order " << order << " method " << to_string(method));
      REQUIRE(r.ok());
      const double d = rel_diff(r.value, reference.value);
      worst = std::max(worst, d);
      CHECK(d <= 1e-9);
    }
  }
  WARN("largest relative difference between methods: " << worst);
}

TEST_CASE("Åström's algorithm against the textbook second-order formula") {
  // (1/2π)∫|(b1 s + b2)/(s² + a1 s + a2)|² dω = (b1² a2 + b2²) / (2 a1 a2)
  for (auto [a1, a2, b1, b2] : {std::array<double, 4>{0.3, 2.0, 1.0, -0.5}, {5.0, 0.01, -2.0, 3.0}}) {
    double value = 0.0;
    REQUIRE(phillips_integral<double>({1.0, a1, a2}, {b1, b2}, value) == PhillipsStatus::ok);
    CHECK(value == Approx((b1 * b1 * a2 + b2 * b2) / (2 * a1 * a2)).epsilon(1e-14));
  }
  double value = 0.0;
  CHECK(phillips_integral<double>({1.0, -1.0, 2.0}, {1.0}, value) == PhillipsStatus::not_hurwitz);
  CHECK(phillips_integral<double>({1.0, 1.0}, {1.0, 1.0}, value) == PhillipsStatus::not_strictly_proper);
}

TEST_CASE("closed forms (10) and (27) match the analytic method to 1e-12") {
  for (double wc : {0.005, 0.02, 0.08, 0.3, 1.0, 4.0}) {
    INFO("omega_c = " << wc);
    const double sigma2 = 1e-4;
    const auto standard = noise_variance(transfer_function(StandardFilter{wc}), sigma2, VarianceMethod::analytic);
    CHECK(rel_diff(standard.value, sigma2 / (std::pow(2.0, 3.5) * wc * wc * wc)) <= 1e-12);  // eq. (10)
    // eq. (27) at the asymptotic a_opt = 2√2 ωc of (25)
    const auto zd = noise_variance(transfer_function(ZeroDisplacementFilter{wc, 2.0 * std::sqrt(2.0) * wc}), sigma2,
                                   VarianceMethod::analytic);
    CHECK(rel_diff(zd.value, 9.0 / 16.0 * std::sqrt(2.0) * sigma2 / (wc * wc * wc)) <= 1e-12);
  }
}

TEST_CASE("every bad system gives its typed status, never inf or NaN") {
  auto status = [](std::vector<double> num, std::vector<double> den) {
    return noise_variance(TransferFunction(num, den), 1.0, VarianceMethod::analytic).status;
  };
  CHECK(status({1.0}, {1.0, -2.0}) == VarianceStatus::unstable);
  CHECK(status({1.0}, {1.0, 1.0, 0.0}) == VarianceStatus::marginal);       // pole at 0
  CHECK(status({1.0}, {1.0, 0.0, 1.0}) == VarianceStatus::marginal);       // poles at ±i
  CHECK(status({1.0, 0.0}, {1.0, 2.0}) == VarianceStatus::not_strictly_proper);
  CHECK(status({1.0, 0.0, 0.0}, {1.0, 2.0}) == VarianceStatus::improper);
  CHECK(status({1.0}, {3.0}) == VarianceStatus::not_strictly_proper);
  CHECK(status({NAN}, {1.0, 1.0}) == VarianceStatus::invalid_input);
  CHECK(status({1.0}, {1.0, INFINITY}) == VarianceStatus::invalid_input);
  CHECK(noise_variance(TransferFunction({1.0}, {1.0, 1.0}), -1.0, VarianceMethod::ode).status ==
        VarianceStatus::invalid_input);
  CHECK(noise_variance(TransferFunction({1.0}, {1.0, 1.0}), NAN, VarianceMethod::ode).status ==
        VarianceStatus::invalid_input);
  for (auto m : {VarianceMethod::analytic, VarianceMethod::quadrature, VarianceMethod::lyapunov, VarianceMethod::ode}) {
    CHECK(noise_variance(TransferFunction({1.0}, {1.0, 0.0, 1.0}), 1.0, m).status == VarianceStatus::marginal);
    const auto zero = noise_variance(TransferFunction({0.0}, {1.0, 1.0}), 1.0, m);
    CHECK(zero.ok());
    CHECK(zero.value == 0.0);
  }
  CHECK_THROWS_AS(variance_method_from_string("simpson"), std::invalid_argument);
}

TEST_CASE("automatic differentiation through Åström's algorithm gives the derivative of (10)") {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  const double wc = 0.07;
  const AD omega_c(wc, 1, 0);
  const std::vector<AD> num{AD(1.0), AD(0.0), AD(0.0)};
  AD value;
  REQUIRE(phillips_integral(highpass_denominator_squared(omega_c, AD(butterworth_zeta)), num, value) ==
          PhillipsStatus::ok);
  // d/dωc [ 1 / (2^{7/2} ωc³) ] = -3 / (2^{7/2} ωc⁴)
  CHECK(rel_diff(value.derivatives()(0), -3.0 / (std::pow(2.0, 3.5) * std::pow(wc, 4))) <= 1e-12);
}

TEST_CASE("noise conversions: data-sheet density and per-sample variance") {
  // 100 µg/√Hz one-sided: G = (100e-6 g0)², σn² = G/2.
  const double g = 100e-6 * units::standard_gravity_m_s2;
  CHECK(units::sigma2_from_density_ug_per_sqrt_hz(100.0) == Approx(g * g / 2.0).epsilon(1e-15));
  // 0.01 m/s² per sample at 100 Hz → σn² = 1e-4 / 100 = 1e-6.
  CHECK(units::sigma2_from_per_sample_variance(1e-4, 100.0) == Approx(1e-6).epsilon(1e-15));
  CHECK_THROWS_AS(units::sigma2_from_per_sample_variance(1e-4, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(units::sigma2_from_density_ug_per_sqrt_hz(-1.0), std::invalid_argument);
}

TEST_CASE("the per-sample conversion matches a simulated discrete white noise through a filter") {
  // White samples of variance σd² at fs, through the exact zero-order-hold discretization
  // of 1/(s+1): the output variance must approach σn²/2 with σn² = σd²/fs.
  const double fs = 200.0, sigma_d = 0.5, dt = 1.0 / fs;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, sigma_d);
  const double phi = std::exp(-dt);
  double x = 0.0, sum2 = 0.0;
  const int n = 2000000;
  for (int i = 0; i < n; ++i) {
    x = phi * x + (1.0 - phi) * noise(rng);
    sum2 += x * x;
  }
  const double expected = units::sigma2_from_per_sample_variance(sigma_d * sigma_d, fs) * 0.5;
  CHECK(rel_diff(sum2 / n, expected) < 0.02);
}

TEST_CASE("an ill-conditioned system never gets an `ok` negative variance (found by fuzz_coefficients)") {
  // Coefficients over eleven decades: rounding swamps the Lyapunov solve, which returned
  // −2.3e8 with status ok before the guard.
  const TransferFunction h({222222222220.04, 80822427, 822427, 1}, {9, 12, 9, 4, 8999999999993, 9999999993, 899});
  for (VarianceMethod m : {VarianceMethod::analytic, VarianceMethod::lyapunov}) {
    INFO(to_string(m));
    const VarianceResult r = noise_variance(h, 1.0, m);
    if (r.ok()) CHECK(r.value >= 0.0);
    else CHECK_FALSE(r.message.empty());
  }
}
