// The higher-order family from table to runtime: the nearest-point lookup and its scaling
// with ωp, the discretized cascade against H(iω), bump-free re-design, and the committed
// table's freshness and optimality.
#include <catch2/catch.hpp>
#include <complex>

#include "../tables/heave_higher_order.hpp"
#include "../tables/heave_tables.hpp"
#include "codegen/higher_order_writer.h"
#include "discrete_response.h"
#include "heavekit/runtime/adaptive_heave_filter.h"
#include "io/atomic_file.h"
#include "io/sha256.h"
#include "sweep/config.h"
#include "sweep/higher_order_sweep.h"
#include "test_support.h"

using namespace heavekit;
using heavekit::test::discrete_response;
using heavekit::test::rel_diff;
namespace ho = heavekit::tables::higher_order;

namespace {

const runtime::HigherOrderTableView& table_view() {
  static const runtime::HigherOrderTableView v = runtime::view_of_higher_order<ho::Table>();
  return v;
}

// The sea state at ωp whose noise and drift numbers are the grid point's (i, b).
design::SeaState sea_at_grid(std::size_t i, std::size_t b, double omega_p) {
  const double beta = ho::drift_number[b], amplitude = std::sqrt(ho::drift_m2_s5 / (beta * std::pow(omega_p, 5)));
  return {omega_p, amplitude, ho::noise_number[i] * amplitude * amplitude * std::pow(omega_p, 3), ho::drift_m2_s5};
}

}  // namespace

TEST_CASE("the higher-order lookup gives the nearest grid point's design, its frequencies scaled by ωp") {
  const runtime::HigherOrderTableView& v = table_view();
  REQUIRE(v.pole_pairs == ho::order / 2);
  const std::size_t nb = ho::drift_number.size();
  for (double wp : {0.3, 0.63, 1.5})
    for (std::size_t i : {std::size_t(3), ho::noise_number.size() / 2})
      for (std::size_t b : {std::size_t(2), nb / 2}) {
        const design::SeaState s = sea_at_grid(i, b, wp);
        // A little off the grid point: still the nearest.
        const auto d = runtime::higher_order_design_at(v, wp, s.amplitude_m * 1.05, s.sigma2);
        const std::size_t idx = i * nb + b;
        INFO("ωp " << wp << " point " << idx);
        CHECK(d.family == runtime::FilterFamily::higher_order);
        CHECK(rel_diff(d.gain, ho::gain[idx]) < 1e-12);
        CHECK(rel_diff(d.omega_c_rad_s, wp * ho::omega_c_ratio[idx]) < 1e-12);
        for (int k = 0; k < v.pole_pairs; ++k) {
          CHECK(rel_diff(d.pole_omega_rad_s[k], wp * (*ho::Table::pole_omega_ratio[k])[idx]) < 1e-12);
          CHECK(d.pole_zeta[k] == Approx((*ho::Table::pole_zeta[k])[idx]).epsilon(1e-12));
        }
        for (int j = 0; j + 2 < v.pole_pairs; ++j)
          CHECK(rel_diff(d.zero_d_rad2_s2[j], wp * wp * (*ho::Table::zero_d_ratio[j])[idx]) < 1e-12);
      }
}

TEST_CASE("a view without the higher-order table gives the pole-zero design and says so") {
  runtime::DesignTableView view = runtime::view_of<heavekit::tables::Table>();
  const auto without = runtime::lookup_design(view, runtime::FilterFamily::higher_order, 0.63, 2.0, 1e-6);
  CHECK((without.status & runtime::higher_order_unavailable));
  CHECK(without.design.family == runtime::FilterFamily::pole_zero);
  view.higher_order = &table_view();
  const auto with = runtime::lookup_design(view, runtime::FilterFamily::higher_order, 0.63, 2.0, 1e-6);
  CHECK(with.status == runtime::lookup_ok);
  CHECK(with.design.family == runtime::FilterFamily::higher_order);
  // Outside the sea-state grid: clamped to its edge as for the other families.
  const auto outside = runtime::lookup_design(view, runtime::FilterFamily::higher_order, 5.0, 2.0, 1e-6);
  CHECK((outside.status & runtime::omega_p_out_of_range));
  CHECK(runtime::make_coefficients(outside.design, 0.01, 5.0).valid);
}

TEST_CASE("the discretized higher-order cascade matches its continuous H(iω) within 1e-3 at ωp, 10 to 1000 Hz") {
  const std::size_t nb = ho::drift_number.size();
  for (std::size_t idx : {std::size_t(0), (ho::noise_number.size() / 2) * nb + nb / 2, ho::gain.size() - 1, std::size_t(5 * nb + 3)})
    for (double fs : {10.0, 100.0, 1000.0})
      for (double wp : {0.25, 0.63, 2.1}) {
        const design::SeaState s = sea_at_grid(idx / nb, idx % nb, wp);
        const auto d = runtime::higher_order_design_at(table_view(), wp, s.amplitude_m, s.sigma2);
        const auto c = runtime::make_coefficients(d, 1.0 / fs, wp);
        INFO("point " << idx << " fs " << fs << " ωp " << wp);
        REQUIRE(c.valid);
        CHECK(c.middle_count == ho::order / 2 - 2);
        const TransferFunction h = sweep::filter_of(d).transfer_function();
        CHECK(rel_diff(std::abs(discrete_response(c, wp, 1.0 / fs)), std::abs(h.at_frequency(wp))) < 1e-3);
        CHECK(std::abs(discrete_response(c, wp, 1.0 / fs) - h.at_frequency(wp)) / std::abs(h.at_frequency(wp)) < 1e-3);
        if (fs >= 100.0)
          CHECK(std::abs(discrete_response(c, 1.5 * wp, 1.0 / fs) - h.at_frequency(1.5 * wp)) / std::abs(h.at_frequency(1.5 * wp)) <
                2e-3);
      }
}

TEST_CASE("every committed higher-order design is stable, damped ≥ 0.1, and gives valid coefficients at the grid's ωp edges") {
  const std::size_t nb = ho::drift_number.size();
  for (std::size_t idx = 0; idx < ho::gain.size(); ++idx) {
    INFO("point " << idx);
    for (int k = 0; k < ho::pole_pairs; ++k) {
      CHECK((*ho::Table::pole_zeta[k])[idx] >= 0.1 * (1 - 1e-9));
      CHECK((*ho::Table::pole_zeta[k])[idx] <= 1.0 + 1e-12);
      CHECK((*ho::Table::pole_omega_ratio[k])[idx] > 0.0);
    }
    for (double wp : {heavekit::tables::omega_p_rad_s.front(), heavekit::tables::omega_p_rad_s.back()}) {
      const design::SeaState s = sea_at_grid(idx / nb, idx % nb, wp);
      CHECK(runtime::make_coefficients(runtime::higher_order_design_at(table_view(), wp, s.amplitude_m, s.sigma2), 0.01, wp).valid);
    }
  }
}

TEST_CASE("a re-design of the higher-order filter does not kick the heave estimate") {
  const double fs = 100.0, ts = 1.0 / fs, wp = 0.63;
  const std::size_t nb = ho::drift_number.size(), i = ho::noise_number.size() / 2;
  const design::SeaState s1 = sea_at_grid(i, nb / 2, wp), s2 = sea_at_grid(i + 1, nb / 2 + 1, wp);
  const auto d1 = runtime::higher_order_design_at(table_view(), wp, s1.amplitude_m, s1.sigma2);
  const auto d2 = runtime::higher_order_design_at(table_view(), wp, s2.amplitude_m, s2.sigma2);
  const auto c1 = runtime::make_coefficients(d1, ts, wp), c2 = runtime::make_coefficients(d2, ts, wp);
  REQUIRE((c1.valid && c2.valid));
  // Each filter's own steady error on this wave, and the jump the retune makes by design:
  // to the new filter's estimate, |X₂ − X₁|·(amplitude) at ωp.
  // (Heave from heave: −ω² times the response to acceleration.)
  const std::complex<double> x1 = -wp * wp * discrete_response(c1, wp, ts), x2 = -wp * wp * discrete_response(c2, wp, ts);
  const double steady = 3.0 * std::max(std::abs(1.0 - x1), std::abs(1.0 - x2)), jump = 3.0 * std::abs(x2 - x1);
  double worst_plain = 0.0;
  for (bool bumpless : {true, false}) {
    runtime::DiscreteHeaveFilter<double> f;
    double previous = 0.0, largest_step_before = 0.0, step_at_switch = 0.0, worst_after = 0.0;
    for (int k = 0; k < 90000; ++k) {
      const double u = -3.0 * wp * wp * std::sin(wp * k * ts);
      if (k == 60000 && bumpless) f.retune(d1, d2, c2, wp);
      const double x = f.step(k >= 60000 ? c2 : c1, u).heave_m;
      if (k > 50000 && k < 60000) largest_step_before = std::max(largest_step_before, std::abs(x - previous));
      if (k == 60000) step_at_switch = std::abs(x - previous);
      if (k > 60000) worst_after = std::max(worst_after, std::abs(x - 3.0 * std::sin(wp * k * ts)));
      previous = x;
    }
    INFO((bumpless ? "bumpless" : "plain switch") << ": step " << step_at_switch << " m, signal's own " << largest_step_before
                                                  << ", by design " << jump << "; worst error after " << worst_after
                                                  << " m, steady " << steady);
    if (bumpless) {
      CHECK(step_at_switch <= 1.01 * (largest_step_before + jump));
      CHECK(worst_after <= 1.05 * steady + 1e-3);  // the retuned states carry the wave on: no transient
    } else {
      worst_plain = worst_after;
    }
  }
  CHECK(worst_plain > 1.5 * steady);  // without the retune, the switch leaves a transient
}

TEST_CASE("the committed higher-order table is fresh: the config's hash on line 1, the header renders the JSON") {
  const std::string root = HEAVEKIT_SOURCE_DIR;
  const std::string config_text = io::read_file(root + "/tables/default.json");
  const sweep::SweepConfig config = sweep::parse_config(config_text, "tables/default.json");
  REQUIRE(config.higher_order);
  const std::string hash = io::sha256_hex(config_text);
  const std::string json = io::read_file(root + "/tables/" + config.higher_order->json);
  const std::string header = io::read_file(root + "/tables/" + config.higher_order->header);
  INFO("stale: run `make tables` and commit tables/");
  for (const std::string* text : {&json, &header}) CHECK_THAT(text->substr(0, text->find('\n')), Catch::Contains(hash));
  const codegen::LoadedHigherOrder loaded = codegen::load_higher_order(json, "heave_higher_order.json");
  CHECK(loaded.result.noise_number == sweep::noise_number_axis(config));
  CHECK(loaded.result.drift_number == sweep::drift_number_axis(config));
  CHECK(loaded.columns.drift_m2_s5 == config.design.sensor.intensity_m2_s5());
  CHECK(codegen::higher_order_header(config, loaded.result) == header);
}

#ifndef HEAVEKIT_SANITIZED
TEST_CASE("committed higher-order points are what they claim: √E by independent quadrature, and near a local optimum") {
  const std::string root = HEAVEKIT_SOURCE_DIR;
  const sweep::SweepConfig config = sweep::parse_config(io::read_file(root + "/tables/default.json"), "tables/default.json");
  const codegen::LoadedHigherOrder t =
      codegen::load_higher_order(io::read_file(root + "/tables/" + config.higher_order->json), "heave_higher_order.json");
  const std::size_t nb = t.result.drift_number.size(), nn = t.result.noise_number.size();
  for (std::size_t idx : {std::size_t(0), (nn / 2) * nb + nb / 3, (nn - 4) * nb + nb - 2}) {
    const double nu = t.result.noise_number[idx / nb], beta = t.result.drift_number[idx % nb];
    const sweep::HigherOrderPoint& stored = t.result.points[idx];
    INFO("point " << idx << " ν " << nu << " β " << beta);
    const design::SpectralSea sea = design::table_point_sea({1.0, 1.0, nu, beta}, config.design.lead_lag.jonswap_gamma);
    const design::SpectralError e = design::spectral_error(stored.filter.transfer_function(), sea);
    REQUIRE(e.ok);
    CHECK(rel_diff(std::sqrt(e.total_m2()), stored.rms_over_amplitude) < 2e-3);  // 48-panel grid against adaptive G-K
    CHECK(stored.rms_over_amplitude < stored.start_rms_over_amplitude);
    // Near a local optimum: BOBYQA stops on its trust region, so re-solving from a stored
    // point still gains a little (measured: 0.28 %, 0.89 % and 0 % at these three).
    const sweep::HigherOrderPoint again = sweep::higher_order_point(config, nu, beta, &stored.filter);
    CHECK(again.rms_over_amplitude >= stored.rms_over_amplitude * 0.97);
    CHECK(again.rms_over_amplitude <= stored.rms_over_amplitude * (1 + 1e-12));
  }
}
#endif
