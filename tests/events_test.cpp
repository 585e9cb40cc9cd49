// Events and their scores (sim/events.h), on error signals whose answers are known exactly,
// and the bias steps the simulated IMU makes.
#include <catch2/catch.hpp>

#include <cmath>

#include "sim/events.h"
#include "sim/imu.h"
#include "sim/scenario.h"

using namespace heavekit;

TEST_CASE("an event's peak, first-60-s RMS, reference and time to spec, on a known error") {
  const double rate = 10.0;
  const std::size_t n = 10000;  // 1000 s
  std::vector<double> reference(n, 0.0), estimate(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate;
    estimate[k] = t < 20.0 ? 1.0 : (t < 500.0 ? 0.01 : (t < 505.0 ? -0.5 : 0.02));
  }
  const std::vector<sim::Event> events{{"power_on", 0.0, 0.0, 0.0}, {"bias_step", 500.0, 0.1, 500.0}};
  const auto scores = sim::score_events(estimate, reference, rate, events, false);
  REQUIRE(scores.size() == 2);
  CHECK(scores[0].peak_error_m == 1.0);
  CHECK(scores[0].rms_first_60s_m == Approx(std::sqrt((200 * 1.0 + 400 * 1e-4) / 600.0)));
  CHECK(scores[0].reference_rms_m == Approx(0.01));
  CHECK(scores[0].time_to_spec_s == 20.0);  // the first 60-s window holding no 1 m sample
  CHECK(scores[1].peak_error_m == 0.5);
  CHECK(scores[1].reference_rms_m == Approx(0.02));
  CHECK(scores[1].time_to_spec_s == 5.0);
  const sim::Window w = sim::fixed_window(events, 1000.0);  // 500 + 900 s is past the end: the last third
  CHECK(w.begin_s == Approx(1000.0 * 2.0 / 3.0));
  CHECK(sim::rms_over(estimate, reference, rate, w, false) == Approx(0.02));
}

TEST_CASE("an error that never comes back into spec has no time to spec") {
  std::vector<double> reference(6000, 0.0), estimate(6000, 0.01);
  for (std::size_t k = 5500; k < 6000; ++k) estimate[k] = 1.0;  // the last 50 s, inside the reference window
  const auto scores = sim::score_events(estimate, reference, 10.0, {{"power_on", 0.0, 0.0, 0.0}}, false);
  REQUIRE(scores.size() == 1);
  CHECK(std::isnan(scores[0].time_to_spec_s));
}

TEST_CASE("the transients scenario: power-on and two bias steps, made by the IMU where and as large as stated") {
  const sim::Scenario s = sim::scenario("transients");
  const auto events = sim::events_of(s);
  REQUIRE(events.size() == 3);
  CHECK(events[0].kind == "power_on");
  CHECK(events[1].kind == "bias_step");
  CHECK(events[1].t_s == 1300.0);
  CHECK(events[1].size == 0.1);
  CHECK(events[2].size == -0.01);
  sim::ImuModel imu;
  imu.sigma2_m2_s3 = 0.0;
  imu.bias_steps = {{1.0, 0.1}, {2.0, -0.01}};
  REQUIRE(imu.validate().empty());
  const std::vector<double> a = sim::measure(imu, std::vector<double>(300, 0.0), 100.0, 1);
  CHECK(a[99] == Approx(imu.gravity_m_s2));
  CHECK(a[100] - a[99] == Approx(0.1));
  CHECK(a[200] - a[199] == Approx(-0.01));
  imu.bias_steps = {{2.0, 0.1}, {1.0, 0.1}};
  CHECK_THAT(imu.validate(), Catch::Contains("bias_steps[1].t_s"));
  const sim::Scenario change = sim::scenario("sea-state-change");
  const auto change_events = sim::events_of(change);
  REQUIRE(change_events.size() == 2);
  CHECK(change_events[1].end_s == 2100.0);
  CHECK(sim::fixed_window(change_events, change.duration_s).begin_s == 3000.0);
}
