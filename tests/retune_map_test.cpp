// The state map of a re-design for the estimated sea (runtime/retune_map.h): its algebra, and
// against the new design run from power-on on the same broadband record; then the power-on
// it shortens (docs/transients.md).
#include <catch2/catch.hpp>
#include <cmath>

#include "../tables/heave_higher_order.hpp"
#include "../tables/heave_tables.hpp"
#include "heavekit/runtime/adaptive_heave_filter.h"
#include "heavekit/runtime/design_table.h"
#include "heavekit/runtime/power_on_bank.h"
#include "heavekit/runtime/retune_map.h"
#include "sim/evaluation.h"
#include "sim/events.h"
#include "sim/scenario.h"

using namespace heavekit;

namespace {

const runtime::DesignTableView& design_tables() {
  static const runtime::DesignTableView view =
      runtime::view_with_higher_order<heavekit::tables::Table, heavekit::tables::higher_order::Table>();
  return view;
}

// The power-on sea, as `simulate --hs 4 --tp TP --vessel none --sigma2 1e-6 --bias B
// --duration 1200 --seed S` builds it (on paper-table1's IMU otherwise: its quantization).
sim::Scenario swell(std::uint64_t seed, double bias_m_s2, double tp_s = 20.0) {
  sim::Scenario s = sim::scenario("paper-table1");
  s.sea.systems[0] = {4.0, sea::omega_p_from_period(tp_s), 3.3};
  s.vessel.enabled = false;
  s.imu.sigma2_m2_s3 = 1e-6;
  s.imu.bias_m_s2 = bias_m_s2;
  s.duration_s = 1200.0;
  s.seed = seed;
  return s;
}

// The families these power-on tests compare, at the σn².
[[maybe_unused]] sim::RunOptions power_on_families(bool with_pole_zero = true) {
  sim::RunOptions o;
  if (with_pole_zero)
    o.families = {Family::pole_zero};
  else
    o.families = {};
  o.higher_order = true;
  o.sigma2_m2_s3 = 1e-6;
  return o;
}

double rms_between(const std::vector<double>& a, const std::vector<double>& b, std::size_t from, std::size_t to) {
  double sum = 0.0;
  for (std::size_t k = from; k < to; ++k) sum += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(sum / double(to - from));
}

}  // namespace

TEST_CASE("the sea's state map is the identity from a design to itself, for every family") {
  for (auto family : {runtime::FilterFamily::standard, runtime::FilterFamily::lead_lag, runtime::FilterFamily::zero_displacement,
                      runtime::FilterFamily::pole_zero, runtime::FilterFamily::higher_order}) {
    const auto d = runtime::lookup_design(design_tables(), family, 0.4, 1.2, 1e-6).design;
    const runtime::RetuneMap m = runtime::sea_retune_map(d, d, 0.4, 1.2, 0.05);
    REQUIRE(m.valid);
    double worst = 0.0;
    for (int i = 0; i < runtime::filter_state_count; ++i)
      for (int j = 0; j < runtime::filter_state_count; ++j) worst = std::max(worst, std::fabs(m.m[i][j] - (i == j ? 1.0 : 0.0)));
    INFO("family " << int(family) << ": largest |M - I| " << worst);
    CHECK(worst < 1e-9);
  }
  const auto d = runtime::lookup_design(design_tables(), runtime::FilterFamily::pole_zero, 0.4, 1.2, 1e-6).design;
  CHECK_FALSE(runtime::sea_retune_map(d, d, 0.0, 1.2, 0.05).valid);  // no sea: no map, and the filter is left as it is
  CHECK_FALSE(runtime::sea_retune_map(d, d, 0.4, double(NAN), 0.05).valid);
}

// In float (what an M4F computes) the map is the double one's within 1e-3 of its largest entry
// (measured: 1.1e-5 and 1.0e-4 of it, the higher order and pole-zero).
TEST_CASE("the sea's state map in float is the double one's") {
  for (auto family : {runtime::FilterFamily::pole_zero, runtime::FilterFamily::higher_order}) {
    const auto d1 = runtime::lookup_design(design_tables(), family, 0.331, 0.31, 1e-6).design;
    const auto d2 = runtime::lookup_design(design_tables(), family, 0.310, 0.65, 1e-6).design;
    const runtime::RetuneMap in_double = runtime::sea_retune_map(d1, d2, 0.310, 0.65, 0.05);
    const auto f1 = runtime::lookup_design(design_tables(), family, 0.331f, 0.31f, 1e-6f).design;
    const auto f2 = runtime::lookup_design(design_tables(), family, 0.310f, 0.65f, 1e-6f).design;
    const runtime::RetuneMap in_float = runtime::sea_retune_map(f1, f2, 0.310f, 0.65f, 0.05f);
    REQUIRE((in_double.valid && in_float.valid));
    double largest = 0.0, worst = 0.0;
    for (int i = 0; i < runtime::filter_state_count; ++i)
      for (int j = 0; j < runtime::filter_state_count; ++j)
        largest = std::max(largest, std::fabs(in_double.m[i][j])), worst = std::max(worst, std::fabs(in_double.m[i][j] - in_float.m[i][j]));
    INFO("family " << int(family) << ": largest entry " << largest << ", float off by " << worst);
    CHECK(worst < 1e-3 * largest);
  }
}

// The start-up re-design measured on this record (pole-zero's at 128 s: its estimates moved
// from ωp 0.331, Ap 0.31 m to 0.310, 0.65 m), here at 700 s, the power-on's transients long
// gone. After it the filter should run on as the new design would have from power-on: that
// design's own output on the same samples is the reference. Mapped for a sine at ωp
// (DiscreteHeaveFilter::retune) the states leave a slow excursion of the design's slowest
// modes: 0.26 / 0.13 m RMS over the next 300 s, largest 0.59 / 0.59 m (pole-zero / the higher
// order). Mapped for the sea: 0.024 / 0.040 m, largest 0.051 / 0.156 m (measured).
TEST_CASE("a re-design on a 20-s swell: states mapped for the sea run on as the new design's own, those mapped for a sine do not") {
  const sim::Scenario s = swell(3, 0.0);
  const sim::Trial trial = sim::run_trial(s);
  std::vector<double> u(trial.accelerometer_m_s2.size());
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = trial.accelerometer_m_s2[k] - s.imu.gravity_m_s2;
  const double ts = 1.0 / s.sample_rate_hz, wp1 = 0.331, ap1 = 0.31, wp2 = 0.310, ap2 = 0.65;
  const std::size_t at = std::size_t(700.0 * s.sample_rate_hz), end = std::size_t(1000.0 * s.sample_rate_hz);
  for (auto family : {runtime::FilterFamily::pole_zero, runtime::FilterFamily::higher_order}) {
    const auto d1 = runtime::lookup_design(design_tables(), family, wp1, ap1, 1e-6).design;
    const auto d2 = runtime::lookup_design(design_tables(), family, wp2, ap2, 1e-6).design;
    const auto c1 = runtime::make_coefficients(d1, ts, wp1), c2 = runtime::make_coefficients(d2, ts, wp2);
    REQUIRE((c1.valid && c2.valid));
    std::vector<double> own(end), sea(end), sine(end);
    runtime::DiscreteHeaveFilter<double> reference, for_sea, for_sine;
    for (std::size_t k = 0; k < end; ++k) {
      if (k == at) {
        runtime::apply_retune_map(runtime::sea_retune_map(d1, d2, wp2, ap2, 0.05), for_sea, c2);
        for_sine.retune(d1, d2, c2, wp2);
      }
      own[k] = reference.step(c2, u[k]).heave_m;
      sea[k] = for_sea.step(k < at ? c1 : c2, u[k]).heave_m;
      sine[k] = for_sine.step(k < at ? c1 : c2, u[k]).heave_m;
    }
    double sea_peak = 0.0, sine_peak = 0.0;
    for (std::size_t k = at; k < end; ++k)
      sea_peak = std::max(sea_peak, std::fabs(sea[k] - own[k])), sine_peak = std::max(sine_peak, std::fabs(sine[k] - own[k]));
    const double sea_rms = rms_between(sea, own, at, end), sine_rms = rms_between(sine, own, at, end);
    INFO((family == runtime::FilterFamily::pole_zero ? "pole-zero" : "higher order") << ": from the new design's own output, "
         << "mapped for the sea " << sea_rms << " m RMS, largest " << sea_peak << " m; for a sine " << sine_rms << ", " << sine_peak);
    CHECK(sea_rms < 0.06);
    CHECK(sea_peak < 0.2);
    CHECK(sea_rms < 0.4 * sine_rms);
    CHECK(sea_peak < 0.4 * sine_peak);
    // Before the re-design both are the old design, bit for bit.
    CHECK(sea[at - 1] == sine[at - 1]);
  }
}

// The bank's choice (power_on_bank.h): the model nearest the estimate in ratio, one above it
// counted three times as far; spread 0 keeps the default sea's model alone.
TEST_CASE("power-on bank: the first estimate chooses the nearest model, one above it counted as three times as far") {
  runtime::PowerOnOptions o;
  o.sample_rate_hz = 100.0, o.sigma2 = 1e-6, o.omega_p_rad_s = 0.63;
  static runtime::PowerOnBank<3> bank;  // 31 kB: not on the stack
  bank.configure(o, 1.8);
  bank.start();
  REQUIRE(bank.running());
  CHECK(bank.active_model() == 1);
  CHECK(bank.active_omega_p_rad_s() == Approx(0.63));
  CHECK_FALSE(bank.select(0.89));  // nearer 1.134 in ratio (0.245 against 0.343), but above it
  CHECK(bank.active_model() == 1);
  CHECK(bank.select(1.2));
  CHECK(bank.active_omega_p_rad_s() == Approx(0.63 * 1.8));
  CHECK(bank.select(0.52));  // a 12-s sea: the Tp-18 s model (0.357 below, against 0.184 · 3 above)
  CHECK(bank.active_omega_p_rad_s() == Approx(0.63 / 1.8));
  for (int i = 0; i < 1000; ++i) {  // through the fade, on a 0.35-rad/s wave of 1 m
    const double t = i / 100.0;
    const runtime::PowerOnEstimate::Estimate e = bank.step(-0.35 * 0.35 * std::cos(0.35 * t), true);
    REQUIRE(std::isfinite(e.heave_m));
    REQUIRE(e.heave_var_m2 >= 0.0);
  }
  bank.configure(o, 0.0);
  bank.start();
  CHECK_FALSE(bank.select(0.3));
  CHECK(bank.active_model() == 1);
}

#ifndef HEAVEKIT_SANITIZED
// The power-on on that swell, with an unknown turn-on bias of 0.03 m/s² (seed 3):
// pole-zero's time to spec was 318 s (the excursion above, after its 128-s re-design), the
// higher order's 189 s. With the sea's map: 64 and 82 s (measured), and the settled error
// no worse.
TEST_CASE("power-on on a 20-s swell: pole-zero and the higher order in spec within 3 minutes, where the sine's map took 5") {
  const sim::Scenario s = swell(3, 0.03);
  const sim::Trial trial = sim::run_trial(s);
  sim::RunOptions o = power_on_families();
  const auto mapped = sim::run_filters(design_tables(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
  o.sea_retune_map = false;
  const auto sine = sim::run_filters(design_tables(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
  const std::vector<sim::Event> events{{"power_on", 0.0, 0.0, 0.0}};
  const sim::Window window = sim::fixed_window(events, s.duration_s);
  for (std::size_t i = 0; i < mapped.size(); ++i) {
    INFO(mapped[i].name());
    const auto now = sim::score_events(mapped[i].heave_m, trial.truth.heave_m, s.sample_rate_hz, events, false)[0];
    const auto before = sim::score_events(sine[i].heave_m, trial.truth.heave_m, s.sample_rate_hz, events, false)[0];
    INFO("time to spec " << now.time_to_spec_s << " s (mapped for a sine: " << before.time_to_spec_s << " s)");
    CHECK(now.time_to_spec_s <= 180.0);
    CHECK(before.time_to_spec_s > 180.0);
    const double fixed = sim::rms_over(mapped[i].heave_m, trial.truth.heave_m, s.sample_rate_hz, window, false);
    const double fixed_before = sim::rms_over(sine[i].heave_m, trial.truth.heave_m, s.sample_rate_hz, window, false);
    CHECK(fixed <= 1.03 * fixed_before);
  }
}

// The higher order's power-on on the 11 s sea, seed 3: the 256-s window's estimate jumped (ωp
// 0.70 → 0.66 rad/s, Ap 0.78 → 1.26 m), and its warm-up kept the first, 22 % high, design 60 s
// more, at 0.13 m RMS; time to spec 298 s. Retuned at the jump its output agrees with
// (AdaptiveOptions::jump_retune_agreement): 19 s (measured).
TEST_CASE("power-on on an 11 s sea: the higher order retunes at the start's jump, in spec within 3 minutes where its warm-up took 5") {
  const sim::Scenario s = swell(3, 0.03, 11.0);
  const sim::Trial trial = sim::run_trial(s);
  sim::RunOptions o = power_on_families(false);
  const auto retuned = sim::run_filters(design_tables(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
  o.jump_retune = false;
  const auto warmed = sim::run_filters(design_tables(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
  REQUIRE(retuned.size() == 1);
  REQUIRE(retuned[0].higher_order);
  const std::vector<sim::Event> events{{"power_on", 0.0, 0.0, 0.0}};
  const auto now = sim::score_events(retuned[0].heave_m, trial.truth.heave_m, s.sample_rate_hz, events, false)[0];
  const auto before = sim::score_events(warmed[0].heave_m, trial.truth.heave_m, s.sample_rate_hz, events, false)[0];
  INFO("time to spec " << now.time_to_spec_s << " s (warmed up: " << before.time_to_spec_s << " s)");
  CHECK(now.time_to_spec_s <= 180.0);
  CHECK(before.time_to_spec_s > 180.0);
  const sim::Window window = sim::fixed_window(events, s.duration_s);
  CHECK(sim::rms_over(retuned[0].heave_m, trial.truth.heave_m, s.sample_rate_hz, window, false) <=
        1.03 * sim::rms_over(warmed[0].heave_m, trial.truth.heave_m, s.sample_rate_hz, window, false));
}
// The power-on estimate on a 16-s swell: the default sea's model (Tp 10 s) is disowned by its
// innovations within 30 s and the output was the family's alone, on designs retuned from the
// default; the Tp-18 s model, chosen at the first estimate (64 s) and run since power-on,
// takes it from there. Over 60–300 s of seeds 5–8 here: pole-zero 0.169 → 0.084 m, the
// higher order 0.085 → 0.066 m (measured; `simulate`'s records, docs/transients.md, read the
// same within 4 mm).
TEST_CASE("power-on on a 16-s swell: the bank's model nearest the first estimate cuts the error of the first minutes") {
  double now[2] = {}, before[2] = {}, settled[2] = {}, settled_before[2] = {};
  for (std::uint64_t seed = 5; seed <= 8; ++seed) {
    sim::Scenario s = swell(seed, 0.03, 16.0);
    s.duration_s = 600.0;
    const sim::Trial trial = sim::run_trial(s);
    sim::RunOptions o = power_on_families();
    const auto bank = sim::run_filters(design_tables(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
    o.power_on_bank = false;
    const auto single = sim::run_filters(design_tables(), trial.accelerometer_m_s2, s.sample_rate_hz, o);
    REQUIRE(bank.size() == 2);
    const sim::Window start{60.0, 300.0}, late{450.0, 600.0};
    for (std::size_t i = 0; i < 2; ++i) {
      const auto ms = [&](const std::vector<double>& h, const sim::Window& w) {
        const double r = sim::rms_over(h, trial.truth.heave_m, s.sample_rate_hz, w, false);
        return r * r / 4.0;
      };
      now[i] += ms(bank[i].heave_m, start), before[i] += ms(single[i].heave_m, start);
      settled[i] += ms(bank[i].heave_m, late), settled_before[i] += ms(single[i].heave_m, late);
    }
  }
  const double bound[2] = {0.7, 0.9};  // pole-zero, the higher order
  for (std::size_t i = 0; i < 2; ++i) {
    INFO((i ? "higher order" : "pole-zero") << ": 60-300 s " << std::sqrt(now[i]) << " m (one model: " << std::sqrt(before[i])
                                            << " m); 450-600 s " << std::sqrt(settled[i]) << " m (" << std::sqrt(settled_before[i]) << " m)");
    CHECK(std::sqrt(now[i]) <= bound[i] * std::sqrt(before[i]));
    CHECK(std::sqrt(settled[i]) <= 1.02 * std::sqrt(settled_before[i]));
  }
}
#endif

// The map's predicted transient (retune_transient_rms) against the transient it leaves: the new
// design's output after the map, less its own run from power-on, on the same samples. The
// higher order's start-up re-design on a 22-s swell at σn² 1e-4 (seed 1: its estimates moved Ap
// 0.64 → 1.00 m at 128 s) goes into a design with three critically damped pairs at 0.032 rad/s
// and a notch beside them; mapped at 128 s it left 2.6 m RMS over 300 s and 9.4 m at most, and
// over five maps at 300-700 s 0.56 m. The prediction says so from the covariances alone (2.1 m
// over the first minute, 1.0 m over 300 s), and says little of pole-zero's there or of either
// family's re-design on the 20-s swell above (0.016-0.046 m over 300 s; left 0.013-0.046 m).
TEST_CASE("a re-design's predicted transient: metres where the map leaves metres, centimetres where it leaves centimetres") {
  struct Case {
    double tp_s, sigma2;
    std::uint64_t seed;
    double wp1, ap1, wp2, ap2;
  };
  for (const Case& k : {Case{22.0, 1e-4, 1, 0.364, 0.64, 0.362, 1.0}, Case{20.0, 1e-6, 3, 0.331, 0.31, 0.310, 0.65}}) {
    sim::Scenario s = swell(k.seed, 0.0, k.tp_s);
    s.sea.systems[0].hs_m = k.tp_s == 22.0 ? 3.0 : 4.0;
    s.imu.sigma2_m2_s3 = k.sigma2;
    s.imu.quantization_m_s2 = 0.0;
    s.duration_s = 1000.0;
    const sim::Trial trial = sim::run_trial(s);
    const double ts = 1.0 / s.sample_rate_hz;
    const std::size_t window = std::size_t(300.0 * s.sample_rate_hz);
    for (auto family : {runtime::FilterFamily::pole_zero, runtime::FilterFamily::higher_order}) {
      const auto d1 = runtime::lookup_design(design_tables(), family, k.wp1, k.ap1, k.sigma2).design;
      const auto d2 = runtime::lookup_design(design_tables(), family, k.wp2, k.ap2, k.sigma2).design;
      const auto c1 = runtime::make_coefficients(d1, ts, k.wp1), c2 = runtime::make_coefficients(d2, ts, k.wp2);
      REQUIRE((c1.valid && c2.valid));
      const runtime::RetuneMap map = runtime::sea_retune_map(d1, d2, k.wp2, k.ap2, 0.05);
      double predicted[5];
      REQUIRE(runtime::retune_transient_rms(map, d2, k.wp2, 60.0, 0.0, predicted));
      // The prediction is an expectation: the transient of one map depends on the state it met.
      // Over five maps 100 s apart (the start's own transients gone by the first), its RMS.
      double sum = 0.0;
      std::size_t count = 0;
      for (double at_s = 300.0; at_s <= 700.0; at_s += 100.0) {
        const std::size_t at = std::size_t(at_s * s.sample_rate_hz);
        runtime::DiscreteHeaveFilter<double> own, mapped;
        for (std::size_t i = 0; i < at + window; ++i) {
          const double u = trial.accelerometer_m_s2[i] - s.imu.gravity_m_s2;
          if (i == at) runtime::apply_retune_map(map, mapped, c2);
          const double a = own.step(c2, u).heave_m, b = mapped.step(i < at ? c1 : c2, u).heave_m;
          if (i >= at) sum += (a - b) * (a - b), ++count;
        }
      }
      const double actual = std::sqrt(sum / double(count));
      const double predicted_300 = std::sqrt((predicted[0] * predicted[0] + predicted[1] * predicted[1] + predicted[2] * predicted[2] +
                                              predicted[3] * predicted[3] + predicted[4] * predicted[4]) / 5.0);
      const bool fragile = family == runtime::FilterFamily::higher_order && k.tp_s == 22.0;
      INFO((family == runtime::FilterFamily::pole_zero ? "pole-zero" : "higher order") << ", Tp " << k.tp_s << " s, σn² " << k.sigma2
           << ": predicted " << predicted[0] << " m over the first minute, " << predicted_300 << " m over 300 s; left " << actual << " m");
      if (fragile) {
        CHECK(actual > 0.3);
        CHECK(predicted[0] > 0.5);
        CHECK(predicted_300 > actual / 3.0);
        CHECK(predicted_300 < actual * 3.0);
      } else {
        CHECK(actual < 0.1);
        CHECK(predicted[0] < 0.15);
      }
    }
  }
}

// End to end, on that swell: the higher order warms the design up for as long as the prediction
// says (AdaptiveOptions::retune_transient_fraction) instead of retuning into its transient.
// Peak over the first 600 s: 5.9 m retuned, 1.5 m warmed up (measured); pole-zero 1.1 m.
TEST_CASE("the higher order warms up a re-design whose transient would be metres: no 6-m excursion on a 22-s swell at σn² 1e-4") {
  sim::Scenario s = swell(1, 0.0, 22.0);
  s.sea.systems[0].hs_m = 3.0;
  s.imu.sigma2_m2_s3 = 1e-4;
  s.imu.quantization_m_s2 = 0.0;
  s.duration_s = 600.0;
  const sim::Trial trial = sim::run_trial(s);
  auto peak = [&](double fraction) {
    runtime::AdaptiveOptions<double> o;
    o.family = runtime::FilterFamily::higher_order;
    o.sigma2 = s.imu.sigma2_m2_s3;
    o.retune_transient_fraction = fraction;
    static runtime::AdaptiveHeaveFilter<double> filter(design_tables(), o);  // tens of kB: not on the stack
    filter = runtime::AdaptiveHeaveFilter<double>(design_tables(), o);
    double mean = 0.0, worst = 0.0;
    for (double v : trial.truth.heave_m) mean += v / double(trial.truth.heave_m.size());
    for (std::size_t k = 0; k < trial.accelerometer_m_s2.size(); ++k)
      worst = std::max(worst, std::fabs(filter.step(trial.accelerometer_m_s2[k]).heave_m - (trial.truth.heave_m[k] - mean)));
    return worst;
  };
  const double warmed = peak(0.25), retuned = peak(0.0);
  WARN("22-s swell at σn² 1e-4, the higher order's largest error over 600 s: " << warmed << " m warmed up, " << retuned << " m retuned");
  CHECK(warmed < 2.0);
  CHECK(retuned > 4.0);
}
