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
