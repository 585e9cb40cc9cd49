// The runtime's sea-state estimator on synthetic seas.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "heavekit/runtime/sea_state_estimator.h"
#include "sea/spectra.h"
#include "sea/synthesis.h"
#include "test_support.h"

using namespace heavekit;

namespace {
struct Estimate {
  double omega_p, amplitude, truth_amplitude;
  unsigned status;
};

Estimate run(const sea::SeaRecord& r, double sigma2 = 0.0, runtime::AmplitudeMethod method = runtime::AmplitudeMethod::band_moment) {
  runtime::SeaStateOptions<double> o;
  o.sample_rate_hz = r.sample_rate_hz;
  o.sigma2 = sigma2;
  o.amplitude_method = method;
  runtime::SeaStateEstimator<double> estimator(o);
  for (double a : r.acceleration_m_s2) estimator.add(a);
  double m2 = 0.0;
  for (double x : r.heave_m) m2 += x * x;
  return {estimator.omega_p_rad_s(), estimator.amplitude_m(), std::sqrt(2.0 * m2 / r.heave_m.size()), estimator.status()};
}
}  // namespace

// ωp of a finite record scatters around the spectrum's peak (180 waves in an hour of
// 20 s swell): per sea state, the median over three seeds must be within 3 % and every
// seed within 6 % (one 20 s swell seed reaches 5.2 %); Ap within 10 % of √2·std of that
// record's heave, every seed. The symmetric spectral smoothing biases ωp by +1 to +2 % on
// JONSWAP's asymmetric peak; that is inside the budget and noted for the estimator's tuning.
TEST_CASE("ωp within 3 % of the JONSWAP peak and Ap within 10 % of √2·std(heave), Tp 4 to 20 s") {
  for (double tp : {4.0, 8.0, 12.0, 20.0})
    for (double hs : {1.0, 4.0}) {
      const double wp = 2 * M_PI / tp;
      std::vector<double> errors;
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const auto record = sea::synthesize([&](double w) { return sea::jonswap(w, hs, wp); }, 0.5 * wp, 4 * wp, 3600.0,
                                            20.0, seed * 1000 + static_cast<std::uint64_t>(tp * 10 + hs));
        const Estimate e = run(record);
        INFO("Tp " << tp << " Hs " << hs << " seed " << seed << ": ωp " << e.omega_p << " (true " << wp << "), Ap "
                   << e.amplitude << " (true " << e.truth_amplitude << ")");
        CHECK(e.status == runtime::sea_state_ok);
        CHECK(std::abs(e.omega_p / wp - 1) < 0.06);
        CHECK(std::abs(e.amplitude / e.truth_amplitude - 1) < 0.10);
        errors.push_back(e.omega_p / wp - 1);
      }
      std::sort(errors.begin(), errors.end());
      INFO("Tp " << tp << " Hs " << hs << " median ωp error " << errors[1]);
      CHECK(std::abs(errors[1]) < 0.03);
    }
}

TEST_CASE("calm sea: no clear heave, the estimator holds its defaults and says so") {
  const auto record = sea::synthesize([](double w) { return sea::jonswap(w, 0.02, 0.63); }, 0.3, 2.5, 1800.0, 20.0, 5);
  const Estimate e = run(record, 1e-4);
  CHECK((e.status & runtime::sea_state_calm));
  CHECK(e.omega_p == Approx(0.63));
  CHECK(std::isfinite(e.amplitude));
}

TEST_CASE("bimodal sea: the estimate settles on the more energetic peak and does not flip") {
  // Swell Hs 3 m at 14 s plus wind sea Hs 1.5 m at 6 s.
  const double swell = 2 * M_PI / 14, wind = 2 * M_PI / 6;
  const auto record = sea::synthesize(
      [&](double w) { return sea::jonswap(w, 3.0, swell) + sea::jonswap(w, 1.5, wind); }, 0.2, 4.0, 3600.0, 20.0, 9);
  runtime::SeaStateOptions<double> o;
  o.sample_rate_hz = 20.0;
  runtime::SeaStateEstimator<double> estimator(o);
  int flips = 0;
  double previous = 0.0;
  for (std::size_t k = 0; k < record.acceleration_m_s2.size(); ++k) {
    if (estimator.add(record.acceleration_m_s2[k]) && k > 20 * 1200) {
      const double now = estimator.omega_p_rad_s();
      if (previous > 0 && std::abs(now - previous) > 0.2 * previous) ++flips;
      previous = now;
    }
  }
  CHECK(std::abs(estimator.omega_p_rad_s() / swell - 1) < 0.05);
  CHECK(flips == 0);
}

TEST_CASE("peak choice: the lowest significant peak is the swell's on a bimodal sea, and the only peak otherwise") {
  // Swell Hs 2 m at 16 s under a more energetic wind sea Hs 3 m at 7 s (the bimodal scenario, no vessel).
  const double swell = 2 * M_PI / 16, wind = 2 * M_PI / 7;
  const auto bimodal = sea::synthesize(
      [&](double w) { return sea::jonswap(w, 2.0, swell, 6.0) + sea::jonswap(w, 3.0, wind); }, 0.2, 4.0, 3600.0, 20.0, 4);
  const auto single = sea::synthesize([&](double w) { return sea::jonswap(w, 6.0, swell); }, 0.2, 4.0, 3600.0, 20.0, 4);
  auto estimate = [](const sea::SeaRecord& r, runtime::PeakChoice choice) {
    runtime::SeaStateOptions<double> o;
    o.sample_rate_hz = r.sample_rate_hz;
    o.peak_choice = choice;
    runtime::SeaStateEstimator<double> estimator(o);
    for (double a : r.acceleration_m_s2) estimator.add(a);
    return estimator.omega_p_rad_s();
  };
  CHECK(estimate(bimodal, runtime::PeakChoice::highest) == Approx(wind).epsilon(0.05));
  CHECK(estimate(bimodal, runtime::PeakChoice::lowest_significant) == Approx(swell).epsilon(0.05));
  CHECK(estimate(single, runtime::PeakChoice::lowest_significant) == estimate(single, runtime::PeakChoice::highest));
}

TEST_CASE("eq. (14) as printed overestimates Ap on a broadband sea") {
  const double wp = 2 * M_PI / 10;
  const auto record = sea::synthesize([&](double w) { return sea::pierson_moskowitz(w, 4.0, wp); }, 0.5 * wp, 5 * wp,
                                      3600.0, 20.0, 3);
  const Estimate band = run(record), printed = run(record, 0.0, runtime::AmplitudeMethod::printed_eq14);
  WARN("Pierson-Moskowitz Hs 4 m, Tp 10 s: √2·std " << band.truth_amplitude << " m, band moment " << band.amplitude
                                                    << " m, eq. (14) " << printed.amplitude << " m");
  CHECK(std::abs(band.amplitude / band.truth_amplitude - 1) < 0.10);
  CHECK(printed.amplitude > 1.3 * band.truth_amplitude);
}

#ifndef HEAVEKIT_SANITIZED  // 72 hour-long records: CI's Release run covers them
namespace {
// ωp's error over the seas above (every seed), for an estimator of FFT length N in float,
// as a controller runs it: the median and the largest |error|, and the Ap error's largest.
template <std::size_t N>
std::array<double, 3> omega_p_errors_at() {
  std::vector<double> wp_errors;
  double worst_amplitude = 0.0;
  for (double tp : {4.0, 8.0, 12.0, 20.0})
    for (double hs : {1.0, 4.0}) {
      const double wp = 2 * M_PI / tp;
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const auto r = sea::synthesize([&](double w) { return sea::jonswap(w, hs, wp); }, 0.5 * wp, 4 * wp, 3600.0, 20.0,
                                       seed * 1000 + static_cast<std::uint64_t>(tp * 10 + hs));
        runtime::SeaStateOptions<float> o;
        o.sample_rate_hz = float(r.sample_rate_hz);
        o.sigma2 = 0.0f;
        runtime::SeaStateEstimator<float, N> estimator(o);
        for (double a : r.acceleration_m_s2) estimator.add(float(a));
        double m2 = 0.0;
        for (double x : r.heave_m) m2 += x * x;
        wp_errors.push_back(std::abs(double(estimator.omega_p_rad_s()) / wp - 1));
        worst_amplitude = std::max(worst_amplitude, std::abs(double(estimator.amplitude_m()) / std::sqrt(2.0 * m2 / r.heave_m.size()) - 1));
      }
    }
  std::sort(wp_errors.begin(), wp_errors.end());
  return {wp_errors[wp_errors.size() / 2], wp_errors.back(), worst_amplitude};
}
}  // namespace

// The FFT length is the estimator's memory (6.5 N reals, docs/embedded.md); a small part
// can choose it. Measured here, in float, on the 24 records above; the bounds are the
// measurements rounded up, so a regression at any N shows.
TEST_CASE("ωp accuracy against the estimator's FFT length N = 512, 1024, 2048, in float") {
  const std::array<double, 3> e512 = omega_p_errors_at<512>(), e1024 = omega_p_errors_at<1024>(),
                              e2048 = omega_p_errors_at<2048>();
  for (auto [n, e] : {std::pair{512, e512}, {1024, e1024}, {2048, e2048}})
    WARN("N " << n << ": |ωp error| median " << 100 * e[0] << " %, max " << 100 * e[1] << " %; |Ap error| max "
              << 100 * e[2] << " %");
  // Measured (2026-12-17): median 2.3 / 1.8 / 1.5 %, max 12.8 / 5.5 / 5.3 %; Ap max 50 / 18 / 9.6 %.
  CHECK(e2048[0] < 0.03);
  CHECK(e2048[1] < 0.06);
  CHECK(e2048[2] < 0.10);
  CHECK(e1024[0] < 0.025);
  CHECK(e1024[1] < 0.07);
  CHECK(e1024[2] < 0.22);
  CHECK(e512[0] < 0.03);
  CHECK(e512[1] < 0.15);
  CHECK(e512[2] < 0.60);
}
#endif

// A controller spreads the estimator's update over samples (update_stages_per_sample, the C
// interface's default 1): the same computation, in the same order, published 12 samples
// later. Every estimate must be the same, bit for bit.
TEST_CASE("an update spread over samples publishes the same estimates, a few samples later") {
  const double wp = 2 * M_PI / 9.0;
  const auto r = sea::synthesize([&](double w) { return sea::jonswap(w, 3.0, wp); }, 0.5 * wp, 4 * wp, 1800.0, 100.0, 77);
  runtime::SeaStateOptions<float> at_once, spread;
  at_once.sample_rate_hz = spread.sample_rate_hz = 100.0f;
  spread.update_stages_per_sample = 1;
  runtime::SeaStateEstimator<float, 1024> a(at_once), b(spread);
  std::vector<std::pair<float, float>> ea, eb;
  std::vector<std::size_t> ta, tb;
  for (std::size_t k = 0; k < r.acceleration_m_s2.size(); ++k) {
    const float x = float(r.acceleration_m_s2[k]);
    if (a.add(x)) ea.push_back({a.omega_p_rad_s(), a.amplitude_m()}), ta.push_back(k);
    if (b.add(x)) eb.push_back({b.omega_p_rad_s(), b.amplitude_m()}), tb.push_back(k);
  }
  REQUIRE(ea.size() > 40);
  REQUIRE(eb.size() == ea.size());
  CHECK(ea == eb);
  // 12 stages at N = 1024 (the packing, 9 FFT passes, the spectra, the estimate), one a sample
  // from the sample after the window is taken.
  std::size_t late = 0;
  for (std::size_t i = 0; i < ta.size(); ++i) late += tb[i] - ta[i] == 12;
  CHECK(late == ta.size());
}

namespace {
// A sea that turns from JONSWAP (hs1, tp1) into (hs2, tp2) over [start, start + duration],
// with power-complementary weights cos θ, sin θ as sim::SeaStateChange does (over minutes
// the weights' own derivatives are negligible in the acceleration).
std::vector<double> changing_sea(double hs1, double tp1, double hs2, double tp2, double start_s, double duration_s,
                                 double length_s, double rate_hz, std::uint64_t seed) {
  const double w1 = 2 * M_PI / tp1, w2 = 2 * M_PI / tp2;
  const auto a = sea::synthesize([&](double w) { return sea::jonswap(w, hs1, w1); }, 0.5 * w1, 4 * w1, length_s, rate_hz, seed);
  const auto b = sea::synthesize([&](double w) { return sea::jonswap(w, hs2, w2); }, 0.5 * w2, 4 * w2, length_s, rate_hz, seed + 1);
  std::vector<double> out(a.acceleration_m_s2.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double x = std::clamp((double(k) / rate_hz - start_s) / duration_s, 0.0, 1.0);
    const double theta = 0.5 * M_PI * x * x * (3 - 2 * x);
    out[k] = std::cos(theta) * a.acceleration_m_s2[k] + std::sin(theta) * b.acceleration_m_s2[k];
  }
  return out;
}
}  // namespace

// sea-state-change's sea (Hs 2 m, Tp 8 s turning into Hs 6 m, Tp 11 s over 300 s from
// 1800 s): the full window lags a change by half its length, the newest half window does not.
TEST_CASE("a sea that changes within minutes is followed from the newest half window, and found before the full window's test") {
  const double rate = 20.0, wp_after = 2 * M_PI / 11.0;
  const std::vector<double> a = changing_sea(2.0, 8.0, 6.0, 11.0, 1800.0, 300.0, 3600.0, rate, 21);
  runtime::SeaStateOptions<double> following, full_only;
  following.sample_rate_hz = full_only.sample_rate_hz = rate;
  full_only.recent_fraction = 0.0;
  runtime::SeaStateEstimator<double> f(following), g(full_only);
  double declared_s = -1.0, f_error = 0.0, g_error = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    f.add(a[k]), g.add(a[k]);
    if (declared_s < 0.0 && f.changes_followed() > 0) declared_s = double(k) / rate;
    // From the change's end over the next 400 s, when the full window still holds the old sea.
    if (k % 20 == 0 && k >= std::size_t(2100 * rate) && k < std::size_t(2500 * rate)) {
      f_error += std::abs(std::log(f.omega_p_rad_s() / wp_after)), g_error += std::abs(std::log(g.omega_p_rad_s() / wp_after));
      ++n;
    }
  }
  f_error /= double(n), g_error /= double(n);
  WARN("change declared at " << declared_s << " s; mean |ωp error| over 2100-2500 s " << 100 * f_error << " % following, "
                             << 100 * g_error << " % with the full window's test alone");
  CHECK(f.changes_followed() == 1);
  CHECK(declared_s > 1800.0);
  CHECK(declared_s < 2150.0);
  CHECK(f_error < 0.6 * g_error);
  CHECK(!f.following_change());  // over: a full window of the new sea only, by the record's end
  CHECK(std::abs(f.omega_p_rad_s() / wp_after - 1) < 0.06);
  CHECK(g.changes_followed() == 0);
}

// The test's yardstick is learnt, so it must not fire on what a steady sea's wave groups do
// to a 256-s window: 2 hours each of a 5, 11 and 20 s sea, three seeds (other seeds than the
// 60 hours the thresholds were set from; a 20 s seed there reached 4.5 scales upward in
// frequency, which a single threshold of 4.5 took for a change).
#ifndef HEAVEKIT_SANITIZED
TEST_CASE("steady seas never declare a change: 18 hours of 5, 11 and 20 s seas") {
  std::size_t declared = 0, checks = 0;
  for (double tp : {5.0, 11.0, 20.0})
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const double wp = 2 * M_PI / tp;
      const auto r = sea::synthesize([&](double w) { return sea::jonswap(w, 4.0, wp); }, 0.5 * wp, 4 * wp, 7200.0, 20.0,
                                     seed * 104729 + std::uint64_t(tp));
      runtime::SeaStateOptions<float> o;
      o.sample_rate_hz = 20.0f;
      runtime::SeaStateEstimator<float> estimator(o);
      for (double x : r.acceleration_m_s2) estimator.add(float(x));
      INFO("Tp " << tp << " seed " << seed);
      CHECK(estimator.changes_followed() == 0);
      declared += estimator.changes_followed();
      ++checks;
    }
  CHECK(checks == 9);
  CHECK(declared == 0);
}
#endif

// Spread over samples, the recent window's check runs in stages of its own after the full
// update's: the same estimates, bit for bit, once both are done.
TEST_CASE("a change followed in stages publishes what the update at once does") {
  const double rate = 20.0;
  const std::vector<double> a = changing_sea(2.0, 8.0, 6.0, 11.0, 1800.0, 300.0, 3000.0, rate, 21);
  runtime::SeaStateOptions<float> at_once, spread;
  at_once.sample_rate_hz = spread.sample_rate_hz = float(rate);
  spread.update_stages_per_sample = 1;
  runtime::SeaStateEstimator<float> x(at_once), y(spread);
  std::size_t last = 0, compared = 0, differ = 0;
  bool any = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (x.add(float(a[k]))) last = k, any = true;
    y.add(float(a[k]));
    if (any && k == last + 40) {  // the full update's 13 stages and the check's 13 are done by then
      ++compared;
      differ += x.omega_p_rad_s() != y.omega_p_rad_s() || x.amplitude_m() != y.amplitude_m();
    }
  }
  CHECK(x.changes_followed() == 1);
  CHECK(y.changes_followed() == 1);
  CHECK(compared > 30);
  CHECK(differ == 0);
}
