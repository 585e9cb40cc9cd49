#include "sim/realized_limit.h"

#include <algorithm>
#include <complex>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace heavekit::sim {

namespace {

// y_j = Σ_k h_k u_{j−k} for j < u.size(), by one zero-padded FFT product (the direct sum took
// 0.5 s for a 45-min window at 10 000 taps).
std::vector<double> convolve(const std::vector<double>& u, const std::vector<double>& h) {
  std::size_t n = 1;
  while (n < u.size() + h.size()) n *= 2;
  std::vector<double> a(n, 0.0), b(n, 0.0);
  std::copy(u.begin(), u.end(), a.begin());
  std::copy(h.begin(), h.end(), b.begin());
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> fa, fb;
  fft.fwd(fa, a);
  fft.fwd(fb, b);
  for (std::size_t i = 0; i < fa.size(); ++i) fa[i] *= fb[i];
  std::vector<double> y;
  fft.inv(y, fa);
  y.resize(u.size());
  return y;
}

}  // namespace

std::string RealizedLimitOptions::validate() const {
  std::ostringstream m;
  if (!(rate_hz >= 2.0 && rate_hz <= 100.0)) m << "rate_hz must be in [2, 100], got " << rate_hz;
  else if (taps < 64 || taps > 20000) m << "taps must be in [64, 20000], got " << taps;
  return m.str();
}

RealizedLimit realized_limit(limit::LimitOptions limit, const std::vector<double>& motion_m_s2, const std::vector<double>& heave_m,
                             double sample_rate_hz, double begin_s, double end_s, const RealizedLimitOptions& o,
                             bool remove_reference_mean) {
  if (const std::string e = o.validate(); !e.empty()) throw std::invalid_argument(e);
  if (!(sample_rate_hz > 0.0 && std::isfinite(sample_rate_hz)))
    throw std::invalid_argument("sample_rate_hz must be finite and > 0, got " + std::to_string(sample_rate_hz));
  if (heave_m.size() != motion_m_s2.size())
    throw std::invalid_argument("heave_m must have the acceleration's length " + std::to_string(motion_m_s2.size()) + ", got " +
                                std::to_string(heave_m.size()));
  RealizedLimit r;
  // A record slower than rate_hz is taken at its own rate (a 5-Hz record: blocks of one sample).
  r.block_samples = static_cast<std::size_t>(std::max(1.0, std::round(sample_rate_hz / o.rate_hz)));
  const std::size_t m = r.block_samples;
  r.rate_hz = sample_rate_hz / static_cast<double>(m);
  // A record shorter than the FIR's span and the window's start: a shorter FIR, whole before
  // the window (a 260-s flume record scored from 174 s: 3480 taps); its excess is taken off below.
  r.taps = std::max(64, std::min(o.taps, static_cast<int>(std::floor(std::max(begin_s, 0.0) * r.rate_hz)) + 1));
  // The grid at the FIR's rate (or a multiple of it that holds the band), so that the FIR
  // solves the sampled problem of the record's own block rate.
  const double need = 2.0 * limit.band_high_rad_s * (1.0 + limit.edge_taper);
  limit.omega_max_rad_s = std::max(1.0, std::ceil(need / (M_PI * r.rate_hz) - 1e-9)) * M_PI * r.rate_hz;
  limit.fir_check = true;
  limit.fir_rate_hz = r.rate_hz;
  limit.fir_taps = limit.fir_taps_max = r.taps;
  limit.keep_fir_taps = true;
  limit.delay_s = 0.0;
  // The grid only as fine as the FIR's correlations need: 2^18 points at 20 Hz span 3.6 h,
  // 5e-4 rad/s apart (60 across a γ 6 swell's peak). Its limit is within 0.15 % of the 16-Hz
  // grid's of 2^20 points (measured on 12 scenarios).
  limit.log2_points = limit::log2_points_for_lags(limit, static_cast<std::size_t>(r.taps), 18);
  const limit::LimitResult lim = limit::causal_limit(limit);
  if (lim.fir.h.size() != static_cast<std::size_t>(r.taps) || !std::all_of(lim.fir.h.begin(), lim.fir.h.end(), [](double x) { return std::isfinite(x); }))
    throw std::runtime_error("the limit's causal FIR could not be solved for this sea");
  r.expected_rms_m = lim.fir.rms_m;
  r.limit_rms_m = lim.causal_rms_m;
  const std::vector<double>& h = lim.fir.h;
  const std::size_t blocks = motion_m_s2.size() / m;
  std::vector<double> u(blocks);
  for (std::size_t j = 0; j < blocks; ++j) {
    double sum = 0.0;
    for (std::size_t i = 0; i < m; ++i) sum += motion_m_s2[j * m + i];
    u[j] = sum / static_cast<double>(m);
  }
  r.estimate_m = convolve(u, h);
  const std::size_t history = h.size() - 1;
  const double first_centre_s = (static_cast<double>(history * m) + 0.5 * static_cast<double>(m - 1)) / sample_rate_hz;
  r.begin_s = std::max(begin_s, history < blocks ? first_centre_s : end_s);
  r.end_s = end_s;
  r.rms_m = realized_rms_against(r, heave_m, sample_rate_hz, begin_s, end_s, remove_reference_mean);
  return r;
}

double realized_rms_against(const RealizedLimit& r, const std::vector<double>& heave_m, double sample_rate_hz, double begin_s,
                            double end_s, bool remove_reference_mean) {
  const std::size_t m = r.block_samples, blocks = r.estimate_m.size(), history = static_cast<std::size_t>(std::max(r.taps, 1) - 1);
  if (m == 0 || heave_m.size() < blocks * m)
    throw std::invalid_argument("heave_m must cover the FIR's " + std::to_string(blocks * m) + " samples, got " + std::to_string(heave_m.size()));
  auto centre_s = [&](std::size_t j) { return (static_cast<double>(j * m) + 0.5 * static_cast<double>(m - 1)) / sample_rate_hz; };
  auto truth = [&](std::size_t j) {
    const std::size_t first = j * m + (m - 1) / 2;
    return m % 2 == 1 ? heave_m[first] : 0.5 * (heave_m[first] + heave_m[first + 1]);
  };
  double sum = 0.0, sum2 = 0.0, reference_sum = 0.0;
  std::size_t scored = 0;
  for (std::size_t j = history; j < blocks; ++j) {
    const double t = centre_s(j);
    if (t < begin_s || t >= end_s) continue;
    const double e = r.estimate_m[j] - truth(j);
    sum += e, sum2 += e * e, reference_sum += truth(j);
    ++scored;
  }
  if (scored && remove_reference_mean) {  // e + mean: Σ(e + c)² = Σe² + 2cΣe + n c², c the reference's mean
    const double c = reference_sum / static_cast<double>(scored);
    sum2 += 2.0 * c * sum + static_cast<double>(scored) * c * c;
  }
  return scored ? std::sqrt(std::max(sum2, 0.0) / static_cast<double>(scored)) : NAN;
}

}  // namespace heavekit::sim
