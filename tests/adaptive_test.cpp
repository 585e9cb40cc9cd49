// The adaptive heave filter end to end on synthetic seas: accuracy, float against double,
// and faults (NaN, Inf, saturation, dropouts).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "../tables/heave_tables.hpp"
#include "heavekit/runtime/adaptive_heave_filter.h"
#include "sea/spectra.h"
#include "sea/synthesis.h"

using namespace heavekit;
using runtime::FilterFamily;

namespace {
constexpr double kG = 9.80665;

// An IMU after eq. (2): gravity, a constant bias, white noise of density σn².
std::vector<double> imu(const sea::SeaRecord& r, double bias, double sigma2, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, std::sqrt(sigma2 * r.sample_rate_hz));  // σd² = σn² fs
  std::vector<double> a;
  for (double acc : r.acceleration_m_s2) a.push_back(acc + kG + bias + noise(rng));
  return a;
}

template <class T>
double rms_error(const sea::SeaRecord& r, const std::vector<double>& a, FilterFamily family, double sigma2,
                 double skip_s, std::vector<double>* heave = nullptr) {
  runtime::AdaptiveOptions<T> o;
  o.sample_rate_hz = T(r.sample_rate_hz);
  o.family = family;
  o.sigma2 = T(sigma2);
  static runtime::AdaptiveHeaveFilter<T> filter(runtime::view_of<tables::Table>(), o);
  filter = runtime::AdaptiveHeaveFilter<T>(runtime::view_of<tables::Table>(), o);
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto out = filter.step(T(a[k]));
    if (heave) heave->push_back(double(out.heave_m));
    if (k >= skip_s * r.sample_rate_hz) {
      sum += std::pow(double(out.heave_m) - r.heave_m[k], 2);
      ++n;
    }
  }
  return std::sqrt(sum / n);
}
}  // namespace

TEST_CASE("on the paper's sea the adaptive pole-zero filter beats the adaptive standard filter") {
  const double wp = 0.63, sigma2 = 1e-4;
  const auto record = sea::synthesize([&](double w) { return sea::jonswap(w, 6.0, wp); }, 0.3, 3.0, 3600.0, 100.0, 11);
  const auto a = imu(record, 0.02, sigma2, 12);
  const double standard = rms_error<double>(record, a, FilterFamily::standard, sigma2, 1200);
  const double pole_zero = rms_error<double>(record, a, FilterFamily::pole_zero, sigma2, 1200);
  WARN("JONSWAP Hs 6 m, ωp 0.63 rad/s, σn² 1e-4, bias 0.02 m/s²: RMS heave error standard " << standard
                                                                                            << " m, pole-zero " << pole_zero
                                                                                            << " m (" << 100 * pole_zero / standard << " %)");
  CHECK(pole_zero < 0.7 * standard);
  CHECK(pole_zero < 0.05 * 6.0);
}

TEST_CASE("float and double agree within 1 mm RMS on a 30-minute record with Hs = 4 m") {
  const auto record = sea::synthesize([](double w) { return sea::jonswap(w, 4.0, 0.63); }, 0.3, 3.0, 1800.0, 100.0, 21);
  const auto a = imu(record, 0.01, 1e-5, 22);
  std::vector<double> hd, hf;
  rms_error<double>(record, a, FilterFamily::pole_zero, 1e-5, 0, &hd);
  rms_error<float>(record, a, FilterFamily::pole_zero, 1e-5, 0, &hf);
  double sum = 0.0;
  for (std::size_t k = 0; k < hd.size(); ++k) sum += (hd[k] - hf[k]) * (hd[k] - hf[k]);
  const double rms = std::sqrt(sum / hd.size());
  WARN("float against double: " << 1000 * rms << " mm RMS");
  CHECK(rms < 1e-3);
}

TEST_CASE("NaN, Inf, saturation and dropouts are rejected, counted, flagged, and never reach the output") {
  const auto record = sea::synthesize([](double w) { return sea::jonswap(w, 3.0, 0.63); }, 0.3, 3.0, 1800.0, 100.0, 31);
  auto a = imu(record, 0.0, 1e-5, 32);
  std::size_t injected = 0;
  for (std::size_t k = 60000; k < 60050; ++k, ++injected) a[k] = std::nan("");
  for (std::size_t k = 70000; k < 70010; ++k, ++injected) a[k] = (k % 2 ? 1 : -1) * INFINITY;
  for (std::size_t k = 80000; k < 80020; ++k, ++injected) a[k] = 500.0;  // saturated spikes
  for (std::size_t k = 90000; k < 90500; ++k, ++injected) a[k] = std::nan("");  // a 5 s dropout
  runtime::AdaptiveOptions<double> o;
  o.sigma2 = 1e-5;
  static runtime::AdaptiveHeaveFilter<double> filter(runtime::view_of<tables::Table>(), o);
  filter = runtime::AdaptiveHeaveFilter<double>(runtime::view_of<tables::Table>(), o);
  bool all_finite = true, saw_gap = false, flagged_each = true;
  double worst = 0.0, after = 0.0;
  std::size_t n_after = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto out = filter.step(a[k]);
    all_finite = all_finite && std::isfinite(out.heave_m) && std::isfinite(out.heave_rate_m_s);
    worst = std::max(worst, std::abs(out.heave_m));
    const bool bad = !std::isfinite(a[k]) || a[k] > 100.0;
    if (bad) flagged_each = flagged_each && (out.status & runtime::heave_sample_rejected);
    if (out.status & runtime::heave_gap) saw_gap = true;
    if (k > 90500 + 30000) {  // 5 minutes after the dropout
      after += std::pow(out.heave_m - record.heave_m[k], 2);
      ++n_after;
    }
  }
  CHECK(all_finite);
  CHECK(flagged_each);
  CHECK(saw_gap);
  CHECK(filter.rejected_samples() == injected);
  CHECK(worst < 3 * 3.0);
  CHECK(std::sqrt(after / n_after) < 0.1 * 3.0);  // re-converged
}

TEST_CASE("a long rejected run never drives the estimate (found by fuzz_runtime: coasting once fed the estimate back)") {
  runtime::AdaptiveOptions<float> o;
  o.family = FilterFamily::lead_lag;
  o.sample_rate_hz = 10.0f;
  o.sigma2 = 3e-7f;
  o.adapt = false;
  static runtime::AdaptiveHeaveFilter<float, 256> filter(runtime::view_of<tables::Table>(), o);
  filter = runtime::AdaptiveHeaveFilter<float, 256>(runtime::view_of<tables::Table>(), o);
  filter.step(9.80665f + 0.514f);
  float worst = 0.0f;
  unsigned status = 0;
  for (int k = 0; k < 20000; ++k) {  // 2000 s of one repeated value: a stuck sensor
    const auto out = filter.step(9.80665f + 0.1f);
    worst = std::max(worst, std::fabs(out.heave_m));
    status |= out.status;
  }
  CHECK((status & runtime::heave_sensor_stuck));
  CHECK(worst < 100.0f);  // it ran away to 1e7 m before
}
