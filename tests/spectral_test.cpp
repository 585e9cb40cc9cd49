// The spectrum-weighted error: its fixed grid against adaptive quadrature, its optimum
// against the (31) design and an independent SciPy optimum, and what it proves about the
// realistic-mems goal at long periods.
#include <catch2/catch.hpp>

#include "design/higher_order.h"
#include "design/shaping_filter.h"
#include "design/spectral_cost.h"
#include "sim/scenario.h"
#include "test_support.h"

using namespace heavekit;
using heavekit::test::rel_diff;

namespace {
design::SpectralSea mems_sea(double tp) {
  sim::Scenario s = sim::scenario("realistic-mems");
  s.sea.systems[0].omega_p_rad_s = sea::omega_p_from_period(tp);
  return sim::spectral_sea(s, s.imu.bias_random_walk_m2_s5);
}
}  // namespace

TEST_CASE("the optimizer's fixed grid integrates the wave term as adaptive Gauss-Kronrod does") {
  const design::SpectralSea sea = mems_sea(10.0);
  const design::SpectralGrid grid = design::spectral_grid(sea);
  for (const TransferFunction& h : {transfer_function(StandardFilter{0.03}), transfer_function(PoleZeroFilter{0.07, 0.93, -0.23, -0.0175})}) {
    double wave = 0.0;
    for (std::size_t i = 0; i < grid.omega.size(); ++i)
      wave += grid.weight[i] * std::norm(1.0 + grid.omega[i] * grid.omega[i] * h.at_frequency(grid.omega[i]));
    const design::SpectralError e = design::spectral_error(h, sea);
    REQUIRE(e.ok);
    CHECK(rel_diff(wave, e.wave_m2) < 1e-6);
  }
  double m0 = 0.0;
  for (double w : grid.weight) m0 += w;
  CHECK(4.0 * std::sqrt(m0) == Approx(4.958).epsilon(0.002));  // the heave Hs of the SciPy reference
}

TEST_CASE("the spectral pole-zero optimum: no worse than the (31) design on the true error, and SciPy's value") {
  const struct {
    double tp, scipy_rms_m;
  } cases[] = {{10.0, 0.0362}, {12.0, 0.0452}, {20.0, 0.0782}};  // tests/data/spectral_pole_zero_reference.py
  for (const auto& c : cases) {
    INFO("Tp " << c.tp);
    const design::SpectralSea sea = mems_sea(c.tp);
    design::SolveReport report;
    const design::Design spectral = design::spectral_pole_zero_design(sea, design::DesignOptions{}, report);
    const double rms = std::sqrt(design::spectral_error(spectral.transfer_function(butterworth_zeta), sea).total_m2());
    CHECK(rms == Approx(c.scipy_rms_m).epsilon(0.01));
    // The (31) design at the same sea's peak and amplitude.
    design::SolveReport r31;
    double m0 = 0.0;
    for (double w : design::spectral_grid(sea).weight) m0 += w;
    const design::Design j31 =
        design::pole_zero_design({sea.omega_p_rad_s, std::sqrt(2.0 * m0), sea.sigma2, sea.drift_m2_s5}, design::DesignOptions{}, nullptr, r31);
    CHECK(rms <= std::sqrt(design::spectral_error(j31.transfer_function(butterworth_zeta), sea).total_m2()) * (1 + 1e-9));
  }
}

TEST_CASE("realistic-mems at Tp 20 s: no pole-zero filter can be within max(5 cm, 5 %) 95 % of the time") {
  // A Gaussian error is within ±tol 95 % of the time only if its RMS is ≤ tol/1.96; the best
  // pole-zero filter for the true spectrum is above that at Tp 20 s, below it at 10 s.
  for (double tp : {10.0, 20.0}) {
    const design::SpectralSea sea = mems_sea(tp);
    double m0 = 0.0;
    for (double w : design::spectral_grid(sea).weight) m0 += w;
    const double tolerance = std::max(0.05, 0.05 * std::sqrt(2.0 * m0));
    design::SolveReport report;
    const design::Design best = design::spectral_pole_zero_design(sea, design::DesignOptions{}, report);
    const double rms = std::sqrt(design::spectral_error(best.transfer_function(butterworth_zeta), sea).total_m2());
    INFO("Tp " << tp << " best RMS " << rms << " tolerance " << tolerance);
    CHECK((rms > tolerance / 1.96) == (tp == 20.0));
  }
}

TEST_CASE("the rational shaping filter: the spectral error as an exact Phillips integral, against quadrature") {
  // Reported in docs/limit.md: the fit's error in Hs and in the cost of the (31) and spectral designs.
  for (const char* name : {"constant-bias", "realistic-mems", "long-swell"}) {
    INFO(name);
    const sim::Scenario s = sim::scenario(name);
    const design::SpectralSea sea = sim::spectral_sea(s, s.imu.bias_random_walk_m2_s5);
    const design::ShapingFilter fit = design::fit_shaping_filter(sea);
    CHECK(fit.F.stability() == Stability::stable);
    CHECK(std::abs(fit.hs_rel_error) < 2e-3);
    CHECK(fit.spectrum_rel_rms_error < 0.05);
    design::SolveReport report;
    const design::Design spectral = design::spectral_pole_zero_design(sea, design::DesignOptions{}, report);
    for (const TransferFunction& h : {transfer_function(StandardFilter{0.02}), spectral.transfer_function(butterworth_zeta)}) {
      const double quadrature = design::spectral_error(h, sea).wave_m2, exact = design::shaped_wave_error(h, fit);
      CHECK(rel_diff(exact, quadrature) < 0.02);
    }
  }
}

TEST_CASE("the higher-order family: stable and bounded by construction, error gain capped, better than pole-zero, within 2× the limit") {
  const sim::Scenario s = sim::scenario("constant-bias");
  const design::SpectralSea sea = sim::spectral_sea(s, 0.0);
  limit::LimitOptions lo = sim::limit_options(s);
  const double limit = limit::causal_limit(lo).causal_rms_m;
  design::SolveReport report;
  const double pole_zero = std::sqrt(design::spectral_error(
      design::spectral_pole_zero_design(sea, design::DesignOptions{}, report).transfer_function(butterworth_zeta), sea).total_m2());
  double previous = INFINITY;
  for (int order : {6, 8}) {
    INFO("order " << order);
    design::HigherOrderOptions ho;
    ho.order = order;
    const design::HigherOrderDesign d = design::higher_order_design(sea, design::DesignOptions{}, ho);
    CHECK(d.h.stability() == Stability::stable);
    CHECK(d.h.denominator().degree() == order);
    CHECK(d.h.numerator().degree() == order - 2);           // K/s² at high frequency
    CHECK(d.h.numerator().coefficients().back() == 0.0);     // the double zero at the origin
    CHECK(d.h.numerator().coefficients()[static_cast<std::size_t>(order - 3)] == 0.0);
    CHECK(d.smallest_damping >= 0.1 * (1 - 1e-6));
    CHECK(d.slowest_pole_rad_s >= 0.0190);                   // no slower than the pole-zero filter's pole
    CHECK(d.spectral_rms_m < pole_zero);
    // The error gain |1 − (iω)²H| on a grid 40 times finer than the optimizer's: within the cap.
    double peak = 0.0;
    for (int i = 0; i < 4000; ++i) {
      const double w = sea.omega_p_rad_s * 0.02 * std::pow(2500.0, i / 3999.0);
      peak = std::max(peak, std::abs(1.0 + w * w * d.h.at_frequency(w)));
    }
    CHECK(d.error_gain_cap >= ho.error_gain_max);
    CHECK(peak <= d.error_gain_cap * 1.02);
    CHECK(d.peak_error_gain == Approx(peak).epsilon(0.02));
    // The quadrature the optimizer used agrees with the independent adaptive one.
    CHECK(rel_diff(std::sqrt(design::spectral_error(d.h, sea).total_m2()), d.spectral_rms_m) < 1e-4);
    CHECK(d.spectral_rms_m <= previous * 1.001);
    previous = d.spectral_rms_m;
    if (order == 8) CHECK(d.spectral_rms_m <= 2.0 * limit);
  }
}
