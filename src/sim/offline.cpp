#include "sim/offline.h"

#include <cmath>
#include <algorithm>
#include <complex>
#include <stdexcept>

#include "core/fft.h"
#include "sim/welch.h"

namespace heavekit::sim {

namespace {
std::vector<std::complex<double>> centred_spectrum(const std::vector<double>& a) {
  double mean = 0.0;
  for (double x : a) mean += x / static_cast<double>(a.size());
  std::vector<double> centred(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) centred[k] = a[k] - mean;
  return fft::forward(centred);
}
}  // namespace

double dominant_frequency(const std::vector<double>& a, double rate, double omega_min) {
  if (a.size() < 4) throw std::invalid_argument("dominant_frequency: record too short");
  // A whole-record periodogram up to 2^20 samples (3 h at 100 Hz); beyond, Hann segments of
  // that length averaged at 50 % overlap: the same resolution as 3 h gives, at O(n) cost.
  constexpr std::size_t longest = std::size_t(1) << 20;
  const std::size_t n = std::min(a.size(), longest);
  std::vector<double> power(n / 2 + 1, 0.0);
  if (n == a.size()) {
    const fft::Spectrum spectrum = centred_spectrum(a);
    for (std::size_t k = 0; k <= n / 2; ++k) power[k] = std::norm(spectrum[k]);
  } else {
    power = welch(a, rate, n).density;
  }
  double best = 0.0, peak = 0.0;
  for (std::size_t k = 1; k <= n / 2; ++k) {
    const double omega = 2.0 * M_PI * rate * static_cast<double>(k) / static_cast<double>(n);
    const double heave = power[k] / std::pow(omega, 4);
    if (omega >= omega_min && heave > best) best = heave, peak = omega;
  }
  return peak;
}

OfflineSmoother offline_smoother(const std::vector<double>& a, double rate, double omega_p, const OfflineSmootherOptions& o) {
  const std::size_t n = a.size();
  if (n < 4) throw std::invalid_argument("offline smoother: the record is too short (under 4 samples)");
  if (!(omega_p > 0.0) || !(o.sigma2 > 0.0)) throw std::invalid_argument("offline smoother: ωp and σn² must be > 0");
  OfflineSmoother r;
  r.band_low_rad_s = o.band_low_fraction * omega_p;
  const double period_samples = 2.0 * M_PI / omega_p * rate;
  // A record shorter than the two edge zones has no interior: valid_begin == valid_end.
  const auto edge = std::min(static_cast<std::size_t>(o.edge_periods * period_samples), n / 2);
  r.valid_begin = edge, r.valid_end = n - edge;
  double mean = 0.0;
  for (double x : a) mean += x / static_cast<double>(n);
  // Φ_aa: the Hann-tapered whole-record periodogram (its leakage falls 18 dB an octave, so the
  // sea's peak does not lift the floor on its flanks, as a short segment's would), averaged
  // over ±smoothing_fraction·ωp (Daniell), two-sided in σn²'s units.
  std::vector<double> tapered(n);
  double taper_power = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double w = 0.5 - 0.5 * std::cos(2.0 * M_PI * double(k) / double(n));
    tapered[k] = w * (a[k] - mean);
    taper_power += w * w;
  }
  const fft::Spectrum raw = fft::forward(tapered);
  const double bin_rad_s = 2.0 * M_PI * rate / double(n);
  const auto half = static_cast<std::size_t>(std::max(1.0, std::round(o.smoothing_fraction * omega_p / bin_rad_s)));
  r.smoothing_bins = half;
  std::vector<double> cumulative(n / 2 + 2, 0.0);  // running sums for the moving average
  for (std::size_t k = 0; k <= n / 2; ++k) cumulative[k + 1] = cumulative[k] + std::norm(raw[k]) / (taper_power * rate);
  auto density = [&](double omega) {
    const auto centre = static_cast<std::size_t>(std::llround(omega / bin_rad_s));
    const std::size_t lo = centre > half ? centre - half : 1, hi = std::min(centre + half, n / 2);
    return lo > hi ? 0.0 : (cumulative[hi + 1] - cumulative[lo]) / double(hi + 1 - lo);
  };
  // The record with raised-cosine ramps of ramp_periods at its ends, zero-padded to twice its
  // length: the periodic transform sees no jump, whose ringing at the band's low edge would
  // otherwise reach hundreds of seconds in (7 mm there on constant-bias, 2 mm with the ramps).
  const double ramp = o.ramp_periods * period_samples;
  std::vector<double> padded(2 * n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double from_end = std::min(double(k), double(n - 1 - k));
    padded[k] = (from_end < ramp ? 0.5 - 0.5 * std::cos(M_PI * from_end / ramp) : 1.0) * (a[k] - mean);
  }
  fft::Spectrum spectrum = fft::forward(padded);
  for (std::size_t k = 0; k < spectrum.size(); ++k) {
    const double bin = static_cast<double>(k <= n ? k : 2 * n - k);
    const double omega = 2.0 * M_PI * rate * bin / static_cast<double>(2 * n);
    double gain = 0.0;
    if (omega >= r.band_low_rad_s) {
      const double d = density(omega);
      if (d > o.noise_margin * o.sigma2) gain = (1.0 - o.sigma2 / d) / (omega * omega);
    }
    spectrum[k] *= -gain;
  }
  std::vector<double> heave = fft::inverse_real(spectrum);
  heave.resize(n);
  r.heave_m = std::move(heave);
  return r;
}

double rms_difference(const std::vector<double>& estimate, const std::vector<double>& reference, std::size_t begin,
                      std::size_t end) {
  if (end <= begin) return NAN;
  double mean = 0.0, sum = 0.0;
  for (std::size_t k = begin; k < end; ++k) mean += reference[k] / static_cast<double>(end - begin);
  for (std::size_t k = begin; k < end; ++k) sum += std::pow(estimate[k] - (reference[k] - mean), 2);
  return std::sqrt(sum / static_cast<double>(end - begin));
}

RecordSpectrum welch_heave_spectrum(const std::vector<double>& heave, double rate) {
  std::size_t n = 256;
  while (8 * (2 * n) <= heave.size() && 2 * n <= (1u << 18)) n *= 2;
  if (heave.size() < 8 * 256) throw std::invalid_argument("spectrum: the record is too short (under 2048 samples)");
  const WelchSpectrum w = welch(heave, rate, n);
  RecordSpectrum r;
  const double d_omega = 2.0 * M_PI * rate / double(n);
  r.omega_rad_s = w.omega_rad_s;
  for (std::size_t k = 0; k < w.density.size(); ++k) r.density_m2_s.push_back(w.one_sided_rad_s(k));
  std::size_t peak = 1;
  for (std::size_t k = 1; k < r.density_m2_s.size(); ++k)
    if (r.density_m2_s[k] > r.density_m2_s[peak]) peak = k;
  r.peak_rad_s = r.omega_rad_s[peak];
  double total = 0.0;
  for (std::size_t k = 0; k < r.density_m2_s.size(); ++k)
    if (r.omega_rad_s[k] >= 0.2 * r.peak_rad_s) total += r.density_m2_s[k];
  double cumulative = 0.0;
  r.band_low_rad_s = r.band_high_rad_s = 0.0;
  for (std::size_t k = 0; k < r.density_m2_s.size(); ++k) {
    if (r.omega_rad_s[k] < 0.2 * r.peak_rad_s) continue;
    cumulative += r.density_m2_s[k];
    if (r.band_low_rad_s == 0.0 && cumulative >= 1e-4 * total) r.band_low_rad_s = std::max(r.omega_rad_s[k] - d_omega / 2, 1e-3);
    if (cumulative <= (1.0 - 1e-4) * total) r.band_high_rad_s = r.omega_rad_s[k] + d_omega / 2;
  }
  // A sea has nothing beyond some 8 ωp; above it is the reference's own noise.
  r.band_high_rad_s = std::min(r.band_high_rad_s, 8.0 * r.peak_rad_s);
  if (!(r.band_high_rad_s > r.band_low_rad_s)) throw std::invalid_argument("spectrum: the reference has no wave band");
  return r;
}

limit::LimitOptions limit_options_from_reference(const RecordSpectrum& s, double sigma2) {
  limit::LimitOptions o;
  o.heave_density = [w = s.omega_rad_s, d = s.density_m2_s](double omega) {
    if (!(omega >= w.front() && omega < w.back())) return 0.0;
    const double step = w[1] - w[0];
    const std::size_t k = static_cast<std::size_t>(omega / step);
    const double t = omega / step - double(k);
    return (1.0 - t) * d[k] + t * d[std::min(k + 1, d.size() - 1)];
  };
  o.band_low_rad_s = s.band_low_rad_s;
  o.band_high_rad_s = s.band_high_rad_s;
  o.omega_max_rad_s = limit::grid_omega_max(o.band_high_rad_s, o.edge_taper);
  o.sigma2 = sigma2;
  o.bias = limit::Bias::constant;
  o.fir_check = false;
  return o;
}

}  // namespace heavekit::sim
