// Records as `replay` meets them: FFTs of any length (against a direct DFT), and σn² from the
// acceleration alone (against the σn² the record was made with), where it can and cannot work.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <random>

#include "core/fft.h"
#include "sea/spectra.h"
#include "sim/noise_estimate.h"
#include "sim/offline.h"
#include "test_support.h"

using namespace heavekit;

namespace {

fft::Spectrum direct_dft(const fft::Spectrum& x) {
  const std::size_t n = x.size();
  fft::Spectrum y(n);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < n; ++j)
      y[k] += x[j] * std::polar(1.0, -2.0 * M_PI * static_cast<double>((j * k) % n) / static_cast<double>(n));
  return y;
}

bool is_prime(std::size_t n) {
  if (n < 2) return false;
  for (std::size_t p = 2; p * p <= n; ++p)
    if (n % p == 0) return false;
  return true;
}

struct RecordOptions {
  double hs_m = 4.0, tp_s = 12.0, rate_hz = 100.0, duration_s = 1800.0;
  double cut_rad_s = 3.2;  // the sea's top; 0: its ω^-5 tail runs on to Nyquist
  double sigma2 = 1e-6, bias_m_s2 = -0.025, walk_m2_s5 = 6.5e-10;
  double roll_off_hz = 0.0;  // an 8th-order low-pass on the noise (0: none)
  std::uint64_t seed = 7;
};

// A Gaussian sea by random-phase synthesis at every FFT bin of ω⁴ S(ω) (JONSWAP, γ 3.3) over
// [0.35 ωp, cut], plus a turn-on bias, its random walk and white noise of density σn².
std::vector<double> record(const RecordOptions& o) {
  const auto n = static_cast<std::size_t>(o.duration_s * o.rate_hz);
  const double wp = 2.0 * M_PI / o.tp_s, dw = 2.0 * M_PI * o.rate_hz / static_cast<double>(n);
  const double cut = o.cut_rad_s > 0.0 ? o.cut_rad_s : M_PI * o.rate_hz;
  std::mt19937_64 gen(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  fft::Spectrum wave(n, 0.0), noise(n, 0.0);
  for (std::size_t k = 1; k < (n + 1) / 2; ++k) {
    const double w = static_cast<double>(k) * dw;
    // One-sided density s: each bin's complex amplitude has E|X|² = n² s dω / 2.
    const double s = w >= 0.35 * wp && w <= cut ? std::pow(w, 4) * sea::jonswap(w, o.hs_m, wp, 3.3) : 0.0;
    wave[k] = std::sqrt(s * dw / 4.0) * static_cast<double>(n) * std::complex<double>(normal(gen), normal(gen));
    wave[n - k] = std::conj(wave[k]);
    const double gain = o.roll_off_hz > 0.0 ? 1.0 / std::sqrt(1.0 + std::pow(w / (2.0 * M_PI * o.roll_off_hz), 16)) : 1.0;
    noise[k] = gain * std::sqrt(o.sigma2 * o.rate_hz * static_cast<double>(n) / 2.0) * std::complex<double>(normal(gen), normal(gen));
    noise[n - k] = std::conj(noise[k]);
  }
  std::vector<double> a = fft::inverse_real(wave);
  const std::vector<double> n_t = fft::inverse_real(noise);
  double b = o.bias_m_s2;
  const double step = std::sqrt(o.walk_m2_s5 / o.rate_hz);
  for (std::size_t k = 0; k < n; ++k) {
    b += step * normal(gen);
    a[k] += b + n_t[k];
  }
  return a;
}

}  // namespace

TEST_CASE("the FFT of any length agrees with a direct DFT, and inverts") {
  std::mt19937_64 gen(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t n : {1u, 2u, 7u, 97u, 360u, 1009u, 2 * 1021u, 4099u}) {
    INFO("n = " << n << ", largest prime factor " << fft::largest_prime_factor(n));
    fft::Spectrum x(n);
    for (auto& v : x) v = {normal(gen), normal(gen)};
    const fft::Spectrum fast = fft::forward(x), slow = direct_dft(x), back = fft::inverse(fast);
    double scale = 0.0, error = 0.0, roundtrip = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      scale = std::max(scale, std::abs(slow[k]));
      error = std::max(error, std::abs(fast[k] - slow[k]));
      roundtrip = std::max(roundtrip, std::abs(back[k] - x[k]));
    }
    CHECK(error <= 1e-11 * scale * std::sqrt(static_cast<double>(n)));
    CHECK(roundtrip < 1e-12);
  }
  CHECK_FALSE(fft::fast_without_bluestein(143953));
  CHECK(fft::fast_without_bluestein(716800));
}

TEST_CASE("a 2-hour 100 Hz record of prime length: its dominant frequency in seconds, not hours") {
  std::size_t n = 719765;
  while (!is_prime(n)) ++n;
  RecordOptions o;
  o.duration_s = static_cast<double>(n) / o.rate_hz;
  o.tp_s = 11.0;
  std::vector<double> a = record(o);
  a.resize(n);  // record() rounds its length: keep it prime
  REQUIRE(is_prime(a.size()));
  std::vector<double> heave_band(a);
  const auto start = std::chrono::steady_clock::now();
  const double peak = sim::dominant_frequency(a, o.rate_hz, 0.15);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO("n = " << n << ", " << seconds << " s");
  CHECK(std::abs(peak - 2.0 * M_PI / o.tp_s) < 0.05 * 2.0 * M_PI / o.tp_s);
  CHECK(seconds < 30.0);  // was over ten minutes (O(n p) for p = 143 953); a guard, not a benchmark
}

TEST_CASE("σn² from a record of a sea cut at 3.2 rad/s: within 10 % at 10 and 100 Hz, Tp 5-20 s, σn² 1e-8 to 1e-3") {
  for (double rate : {10.0, 100.0})
    for (double sigma2 : {1e-8, 1e-6, 1e-3})
      for (double tp : {5.0, 8.0, 12.0, 16.0, 20.0}) {
        RecordOptions o;
        o.rate_hz = rate, o.sigma2 = sigma2, o.tp_s = tp;
        const sim::NoiseEstimate e = sim::estimate_noise(record(o), rate);
        INFO(rate << " Hz, σn² " << sigma2 << ", Tp " << tp << ": " << e.sigma2_m2_s3 << " ± " << e.std_error_m2_s3 << ", "
                  << e.method << " " << e.warning);
        CHECK(e.resolved);
        CHECK(std::abs(e.sigma2_m2_s3 / sigma2 - 1.0) < 0.10);
        CHECK(std::abs(e.sigma2_m2_s3 - sigma2) < 4.0 * e.std_error_m2_s3 + 0.02 * sigma2);  // the stated uncertainty holds
      }
}

#ifndef HEAVEKIT_SANITIZED  // 1.8 M samples a record: minutes under ASan
TEST_CASE("σn² at 1000 Hz, and with the open-sea tail running on to Nyquist where the noise shows above it") {
  for (double sigma2 : {1e-8, 1e-6, 1e-3}) {
    RecordOptions o;
    o.rate_hz = 1000.0, o.sigma2 = sigma2, o.tp_s = 8.0;
    const sim::NoiseEstimate e = sim::estimate_noise(record(o), o.rate_hz);
    INFO("σn² " << sigma2 << ": " << e.sigma2_m2_s3 << " " << e.method);
    CHECK(e.resolved);
    CHECK(std::abs(e.sigma2_m2_s3 / sigma2 - 1.0) < 0.10);
  }
  for (double tp : {12.0, 20.0}) {
    RecordOptions o;
    o.rate_hz = 1000.0, o.sigma2 = 1e-3, o.tp_s = tp, o.cut_rad_s = 0.0;
    const sim::NoiseEstimate e = sim::estimate_noise(record(o), o.rate_hz);
    INFO("tail to Nyquist, Tp " << tp << ": " << e.sigma2_m2_s3 << " " << e.method);
    CHECK(e.resolved);
    CHECK(e.tail_exponent == 1.0);  // the ω^-1 of an ω^-5 elevation tail, found among the models
    CHECK(std::abs(e.sigma2_m2_s3 / o.sigma2 - 1.0) < 0.25);
  }
}
#endif

TEST_CASE("where the floor cannot show, σn² is a stated upper bound, never a confident wrong figure") {
  // The open-sea tail over a quiet sensor: at 10 Hz it lies 1e4-1e8 times above the noise at Nyquist.
  for (double sigma2 : {1e-8, 1e-6}) {
    RecordOptions o;
    o.rate_hz = 10.0, o.sigma2 = sigma2, o.cut_rad_s = 0.0;
    const sim::NoiseEstimate e = sim::estimate_noise(record(o), o.rate_hz);
    INFO(e.sigma2_m2_s3 << " " << e.warning);
    CHECK_FALSE(e.resolved);
    CHECK(e.sigma2_m2_s3 >= sigma2);
    CHECK_THAT(e.warning, Catch::Contains("no noise floor shows"));
  }
  RecordOptions o;
  o.duration_s = 15.0;  // 1500 samples: too few for Welch
  const sim::NoiseEstimate e = sim::estimate_noise(record(o), o.rate_hz);
  CHECK_FALSE(e.resolved);
  CHECK(e.sigma2_m2_s3 >= o.sigma2);
  CHECK_THAT(e.warning, Catch::Contains("too short"));
}

TEST_CASE("σn² through vibration lines, an anti-alias roll-off and quantization") {
  RecordOptions o;
  o.sigma2 = 1e-6;
  std::vector<double> a = record(o);
  for (std::size_t k = 0; k < a.size(); ++k) a[k] += 0.05 * std::sin(2.0 * M_PI * 17.3 * static_cast<double>(k) / o.rate_hz);
  sim::NoiseEstimate e = sim::estimate_noise(a, o.rate_hz);
  INFO("line: " << e.sigma2_m2_s3 << " " << e.method);
  CHECK(e.resolved);
  CHECK(e.line_bins > 0);
  CHECK(std::abs(e.sigma2_m2_s3 / o.sigma2 - 1.0) < 0.10);

  o.roll_off_hz = 30.0;  // a sensor's low-pass at 60 % of Nyquist
  e = sim::estimate_noise(record(o), o.rate_hz);
  INFO("roll-off: " << e.sigma2_m2_s3 << " " << e.method << " " << e.warning);
  CHECK(e.roll_off_rad_s > 0.0);
  CHECK(std::abs(e.sigma2_m2_s3 / o.sigma2 - 1.0) < 0.25);

  o.roll_off_hz = 0.0;
  a = record(o);
  const double step = 0.02;  // 2 mg steps: q²/(12 fs) = 3.3e-7, a third of the noise
  for (double& x : a) x = step * std::round(x / step);
  e = sim::estimate_noise(a, o.rate_hz);
  INFO("quantized: " << e.sigma2_m2_s3 << " " << e.warning);
  CHECK(e.quantization_m_s2 == Approx(step));
  CHECK(std::abs(e.sigma2_m2_s3 / (o.sigma2 + step * step / (12.0 * o.rate_hz)) - 1.0) < 0.10);
}
