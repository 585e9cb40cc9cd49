// The runtime's discretized filter against the design side's continuous transfer functions.
#include <catch2/catch.hpp>
#include <complex>
#include <random>

#include "../tables/heave_tables.hpp"
#include "filters/families.h"
#include "heavekit/runtime/adaptive_heave_filter.h"
#include "heavekit/runtime/design_table.h"
#include "heavekit/runtime/discrete_filter.h"
#include "heavekit/runtime/fft.h"
#include "discrete_response.h"
#include "test_support.h"

using namespace heavekit;
using runtime::FilterDesign;
using runtime::FilterFamily;
using cd = std::complex<double>;
using heavekit::test::discrete_response;

namespace {

struct Case {
  FilterDesign<double> runtime;
  TransferFunction continuous;
};

std::vector<Case> cases_at(double wc, double wp) {
  const double r2 = std::sqrt(2.0), a = 2 * r2 * wc * (1 - wc * wc / (wp * wp));
  std::vector<Case> out;
  FilterDesign<double> d;
  d.omega_c_rad_s = wc;
  d.family = FilterFamily::standard;
  out.push_back({d, transfer_function(StandardFilter{wc})});
  d.family = FilterFamily::zero_displacement;
  d.a_rad_s = a;
  out.push_back({d, transfer_function(ZeroDisplacementFilter{wc, a})});
  d.family = FilterFamily::lead_lag;
  d.v = -1.01;
  d.w_rad_s = -3.4;
  out.push_back({d, transfer_function(LeadLagFilter{wc, -1.01, -3.4})});
  d.family = FilterFamily::pole_zero;
  d.gain = 0.86;
  d.zero_rad_s = -3.3 * wc;
  d.pole_rad_s = -0.25 * wc;
  out.push_back({d, transfer_function(PoleZeroFilter{wc, 0.86, -3.3 * wc, -0.25 * wc})});
  return out;
}

}  // namespace

TEST_CASE("the discretized filter matches the continuous one at ωp within 1e-3, every family, 10 to 1000 Hz") {
  for (double fs : {10.0, 100.0, 1000.0})
    for (double wp : {0.25, 0.63, 2.1})
      for (const Case& c : cases_at(0.12 * wp, wp)) {
        INFO("fs " << fs << " wp " << wp << " family " << static_cast<int>(c.runtime.family));
        const auto coeff = runtime::make_coefficients(c.runtime, 1.0 / fs, wp);
        REQUIRE(coeff.valid);
        const cd h = c.continuous.at_frequency(wp);
        const cd hd = discrete_response(coeff, wp, 1.0 / fs);
        CHECK(std::abs(hd - h) / std::abs(h) < 1e-3);
        // Off ωp the Tustin map is not exact, but at 100 Hz and above it stays close.
        if (fs >= 100.0) {
          const cd h3 = c.continuous.at_frequency(1.5 * wp);
          CHECK(std::abs(discrete_response(coeff, 1.5 * wp, 1.0 / fs) - h3) / std::abs(h3) < 1e-3);
        }
      }
}

TEST_CASE("coefficients stay accurate down to ωc·Ts = 1e-5") {
  const double fs = 1000.0, wc = 1e-5 * fs, wp = 20 * wc;  // ωc = 0.01 rad/s
  for (const Case& c : cases_at(wc, wp)) {
    const auto coeff = runtime::make_coefficients(c.runtime, 1.0 / fs, wp);
    for (double w : {wc, wp}) {
      const cd h = c.continuous.at_frequency(w);
      CHECK(std::abs(discrete_response(coeff, w, 1.0 / fs) - h) / std::abs(h) < 1e-6);
    }
  }
}

TEST_CASE("float runs at ωc·Ts = 1e-5 track double on a biased sinusoidal heave") {
  const double fs = 1000.0, wc = 0.01, wp = 0.2, ts = 1.0 / fs;
  for (const Case& c : cases_at(wc, wp)) {
    FilterDesign<float> df;
    df.family = c.runtime.family;
    df.omega_c_rad_s = float(c.runtime.omega_c_rad_s);
    df.a_rad_s = float(c.runtime.a_rad_s);
    df.v = float(c.runtime.v);
    df.w_rad_s = float(c.runtime.w_rad_s);
    df.gain = float(c.runtime.gain);
    df.zero_rad_s = float(c.runtime.zero_rad_s);
    df.pole_rad_s = float(c.runtime.pole_rad_s);
    const auto cf = runtime::make_coefficients(df, float(ts), float(wp));
    const auto cdbl = runtime::make_coefficients(c.runtime, ts, wp);
    runtime::DiscreteHeaveFilter<float> f;
    runtime::DiscreteHeaveFilter<double> d;
    double worst = 0.0;
    const int n = static_cast<int>(3000 * fs);  // 50 minutes
    for (int k = 0; k < n; ++k) {
      const double t = k * ts, u = -2.0 * wp * wp * std::sin(wp * t) + 0.02;  // 2 m heave plus a bias
      const double xd = d.step(cdbl, u).heave_m;
      const double xf = f.step(cf, float(u)).heave_m;
      if (t > 1500) worst = std::max(worst, std::abs(xd - xf));
    }
    INFO("family " << static_cast<int>(c.runtime.family));
    CHECK(worst < 2e-5);  // 1e-5 of the amplitude (Kahan-compensated states)
    WARN("float vs double, largest heave difference after settling: " << worst << " m");
  }
}

TEST_CASE("a step change of the design does not kick the heave estimate") {
  const double fs = 100.0, ts = 1.0 / fs, wp = 0.63;
  auto before = cases_at(0.10, wp)[3].runtime, after = cases_at(0.13, wp)[3].runtime;
  after.gain = 1.1;
  const auto c1 = runtime::make_coefficients(before, ts, wp), c2 = runtime::make_coefficients(after, ts, wp);
  runtime::DiscreteHeaveFilter<double> f;
  double previous = 0.0, largest_step_before = 0.0, step_at_switch = 0.0;
  for (int k = 0; k < 60000; ++k) {
    const double u = -3.0 * wp * wp * std::sin(wp * k * ts);
    const bool switched = k >= 30000;
    const double x = f.step(switched ? c2 : c1, u).heave_m;
    if (k > 20000 && !switched) largest_step_before = std::max(largest_step_before, std::abs(x - previous));
    if (k == 30000) step_at_switch = std::abs(x - previous);
    previous = x;
  }
  // The sample-to-sample change at the switch is no larger than the signal's own.
  CHECK(step_at_switch <= 1.01 * largest_step_before);
}

TEST_CASE("invalid designs give invalid coefficients, never NaN state") {
  FilterDesign<double> d;
  d.omega_c_rad_s = 0.0;
  CHECK_FALSE(runtime::make_coefficients(d, 0.01, 0.63).valid);
  d.omega_c_rad_s = NAN;
  CHECK_FALSE(runtime::make_coefficients(d, 0.01, 0.63).valid);
  d = FilterDesign<double>{};
  d.family = FilterFamily::pole_zero;
  d.pole_rad_s = 0.1;  // unstable added pole
  CHECK_FALSE(runtime::make_coefficients(d, 0.01, 0.63).valid);
  d.pole_rad_s = -0.1;
  CHECK(runtime::make_coefficients(d, 0.01, 0.63).valid);
  CHECK_FALSE(runtime::make_coefficients(d, 0.0, 0.63).valid);
}


TEST_CASE("interpolated designs from the committed tables are stable in every cell, for every family and variant") {
  const runtime::DesignTableView view = runtime::view_of<heavekit::tables::Table>();
  REQUIRE(view.has_spectral());
  const auto& ax = view.grid.axes;
  int checked = 0;
  for (bool spectral : {false, true})
  for (std::size_t i = 0; i + 1 < ax[0].count; i += 2)
    for (std::size_t j = 0; j + 1 < ax[1].count; j += 2)
      for (std::size_t k = 0; k + 1 < ax[2].count; k += 2) {
        // The cell's centre in log coordinates: the point farthest from every table entry.
        const double wp = std::sqrt(ax[0].values[i] * ax[0].values[i + 1]);
        const double amp = std::sqrt(ax[1].values[j] * ax[1].values[j + 1]);
        const double s2 = std::sqrt(ax[2].values[k] * ax[2].values[k + 1]);
        for (FilterFamily f : {FilterFamily::standard, FilterFamily::lead_lag, FilterFamily::zero_displacement,
                               FilterFamily::pole_zero}) {
          const auto looked_up = runtime::lookup_design(view, f, wp, amp, s2, spectral);
          REQUIRE(looked_up.status == runtime::lookup_ok);
          const auto& d = looked_up.design;
          TransferFunction h;
          switch (f) {
            case FilterFamily::standard: h = transfer_function(StandardFilter{d.omega_c_rad_s}); break;
            case FilterFamily::lead_lag: h = transfer_function(LeadLagFilter{d.omega_c_rad_s, d.v, d.w_rad_s}); break;
            case FilterFamily::zero_displacement: h = transfer_function(ZeroDisplacementFilter{d.omega_c_rad_s, d.a_rad_s}); break;
            case FilterFamily::higher_order:  // not in this table (tests/higher_order_test.cpp)
            case FilterFamily::pole_zero:
              h = transfer_function(PoleZeroFilter{d.omega_c_rad_s, d.gain, d.zero_rad_s, d.pole_rad_s});
              break;
          }
          INFO("cell " << i << "," << j << "," << k << " family " << static_cast<int>(f) << " spectral " << spectral);
          CHECK(h.stability() == Stability::stable);
          CHECK(runtime::make_coefficients(d, 0.01, wp).valid);
          ++checked;
        }
      }
  CHECK(checked > 600);
}

TEST_CASE("a table without the spectral variants gives the (31) design and says so") {
  runtime::DesignTableView view = runtime::view_of<heavekit::tables::Table>();
  const auto with = runtime::lookup_design(view, FilterFamily::pole_zero, 0.63, 2.0, 1e-5, true);
  const auto paper = runtime::lookup_design(view, FilterFamily::pole_zero, 0.63, 2.0, 1e-5, false);
  CHECK(with.status == runtime::lookup_ok);
  CHECK(with.design.omega_c_rad_s != paper.design.omega_c_rad_s);
  view.spectral[9] = nullptr;
  const auto without = runtime::lookup_design(view, FilterFamily::pole_zero, 0.63, 2.0, 1e-5, true);
  CHECK(without.status == runtime::spectral_unavailable);
  CHECK(without.design.omega_c_rad_s == paper.design.omega_c_rad_s);
  runtime::AdaptiveOptions<double> o;
  o.spectral = true;
  runtime::AdaptiveHeaveFilter<double, 256> filter(view, o);
  const auto out = filter.step(9.80665);
  CHECK((out.status & runtime::heave_design_refused) != 0);
  CHECK((out.status & runtime::heave_out_of_table) == 0);
}

namespace {
TransferFunction continuous(const FilterDesign<double>& d) {
  switch (d.family) {
    case FilterFamily::standard: return transfer_function(StandardFilter{d.omega_c_rad_s});
    case FilterFamily::lead_lag: return transfer_function(LeadLagFilter{d.omega_c_rad_s, d.v, d.w_rad_s});
    case FilterFamily::zero_displacement: return transfer_function(ZeroDisplacementFilter{d.omega_c_rad_s, d.a_rad_s});
    case FilterFamily::higher_order:  // not in this table (tests/higher_order_test.cpp)
    case FilterFamily::pole_zero: break;
  }
  return transfer_function(PoleZeroFilter{d.omega_c_rad_s, d.gain, d.zero_rad_s, d.pole_rad_s});
}
}  // namespace

TEST_CASE("interpolated designs are stable everywhere: 100 000 random sea states, the box's faces, and outside it") {
  const runtime::DesignTableView view = runtime::view_of<heavekit::tables::Table>();
  const auto& ax = view.grid.axes;
  std::mt19937_64 rng(2026);
  auto log_uniform = [&](double lo, double hi) { return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng)); };
  auto edge = [&](std::size_t a, double u) { return u < 0.5 ? ax[a].values[0] : ax[a].values[ax[a].count - 1]; };
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t checked = 0, outside = 0, continuous_checked = 0, decay_checked = 0;
  const FilterFamily families[] = {FilterFamily::standard, FilterFamily::lead_lag, FilterFamily::zero_displacement,
                                   FilterFamily::pole_zero};
  for (int n = 0; n < 100000; ++n) {
    // 60 %: inside the box; 20 %: on a face (one axis at its edge); 20 %: up to 10× outside.
    const double r = unit(rng);
    double x[3];
    for (std::size_t a = 0; a < 3; ++a) {
      const double lo = ax[a].values[0], hi = ax[a].values[ax[a].count - 1];
      x[a] = r < 0.8 ? log_uniform(lo, hi) : log_uniform(lo / 10.0, hi * 10.0);
    }
    if (r >= 0.6 && r < 0.8) {
      const std::size_t a = std::size_t(unit(rng) * 3.0) % 3;
      x[a] = edge(a, unit(rng));
    }
    const FilterFamily f = families[n % 4];
    const auto looked_up = runtime::lookup_design(view, f, x[0], x[1], x[2]);
    outside += looked_up.status != runtime::lookup_ok;
    const auto& d = looked_up.design;
    INFO("ωp " << x[0] << " Ap " << x[1] << " σn² " << x[2] << " family " << int(f));
    REQUIRE(std::isfinite(d.omega_c_rad_s));
    REQUIRE(d.omega_c_rad_s > 0.0);
    REQUIRE(d.zeta > 0.0);
    if (f == FilterFamily::pole_zero) REQUIRE(d.pole_rad_s < 0.0);
    if (f == FilterFamily::lead_lag) REQUIRE(-d.v * d.w_rad_s < 0.0);  // the added pole −vw
    const auto c = runtime::make_coefficients(d, 0.01, x[0]);
    REQUIRE(c.valid);
    ++checked;
    if (n % 100 == 0) {  // the continuous transfer function's poles, on the design side
      CHECK(continuous(d).stability() == Stability::stable);
      ++continuous_checked;
    }
    if (n % 1000 == 0) {  // the discrete filter's impulse response decays
      runtime::DiscreteHeaveFilter<double> filter;
      filter.step(c, 0.0);
      filter.step(c, 1.0);
      double peak = 0.0, last = 0.0;
      const auto samples = std::size_t(40.0 / (d.omega_c_rad_s * 0.01));
      for (std::size_t k = 0; k < samples; ++k) {
        last = std::fabs(filter.step(c, 0.0).heave_m);
        peak = std::max(peak, last);
      }
      CHECK(last < 1e-6 * peak);
      ++decay_checked;
    }
  }
  CHECK(checked == 100000);
  CHECK(outside > 10000);
  WARN("designs checked: " << checked << " (" << outside << " outside the box, clamped); continuous poles: "
                           << continuous_checked << "; discrete impulse responses: " << decay_checked);
}

TEST_CASE("lookups outside the table clamp to its edges and say so") {
  const runtime::DesignTableView view = runtime::view_of<heavekit::tables::Table>();
  const auto inside = runtime::lookup_design(view, FilterFamily::pole_zero, 0.63, 3.0, 1e-4);
  CHECK(inside.status == runtime::lookup_ok);
  const auto high = runtime::lookup_design(view, FilterFamily::pole_zero, 9.0, 3.0, 1e-4);
  CHECK(high.status == runtime::omega_p_out_of_range);
  const auto edge = runtime::lookup_design(view, FilterFamily::pole_zero, heavekit::tables::omega_p_rad_s.back(), 3.0, 1e-4);
  CHECK(high.design.omega_c_rad_s == edge.design.omega_c_rad_s);
  const auto low = runtime::lookup_design(view, FilterFamily::standard, 0.63, 1e-3, 1.0);
  CHECK(low.status == (runtime::amplitude_out_of_range | runtime::sigma2_out_of_range));
  const auto nan = runtime::lookup_design(view, FilterFamily::standard, std::nan(""), 3.0, 1e-4);
  CHECK((nan.status & runtime::omega_p_out_of_range));
  CHECK(std::isfinite(nan.design.omega_c_rad_s));
}


TEST_CASE("the runtime FFT equals a direct DFT") {
  std::array<std::complex<double>, 64> x{};
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (auto& v : x) v = {n(rng), n(rng)};
  auto X = x;
  runtime::fft_in_place(X);
  for (std::size_t k = 0; k < x.size(); ++k) {
    std::complex<double> direct = 0.0;
    for (std::size_t j = 0; j < x.size(); ++j) direct += x[j] * std::exp(std::complex<double>(0, -2 * M_PI * double(j * k) / 64));
    CHECK(std::abs(X[k] - direct) < 1e-12);
  }
}

TEST_CASE("the real-input FFT power equals a direct DFT's") {
  std::array<double, 128> x{};
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (auto& v : x) v = n(rng);
  std::array<std::complex<double>, 64> work{};
  std::array<double, 64> c{}, s{}, power{};
  for (std::size_t k = 0; k < 64; ++k) {
    c[k] = std::cos(2 * M_PI * double(k) / 128);
    s[k] = std::sin(2 * M_PI * double(k) / 128);
  }
  runtime::real_fft_power(x, work, c, s, power);
  for (std::size_t k = 0; k < 64; ++k) {
    std::complex<double> direct = 0.0;
    for (std::size_t j = 0; j < 128; ++j) direct += x[j] * std::exp(std::complex<double>(0, -2 * M_PI * double(j * k) / 128));
    CHECK(std::abs(power[k] - std::norm(direct)) < 1e-10 * (1 + std::norm(direct)));
  }
}
