#include "sim/noise_estimate.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/welch.h"

namespace heavekit::sim {

namespace {

constexpr std::size_t kMinSegment = 256, kMaxSegment = std::size_t(1) << 16;
constexpr std::size_t kSegments = 31, kFewestSegments = 15;  // aimed at; accepted for short records

std::size_t segments_of(std::size_t samples, std::size_t length) {
  return samples < length ? 0 : (samples - length) / (length / 2) + 1;
}

WelchSpectrum welch_of(const std::vector<double>& a, double rate) {
  std::size_t n = kMinSegment;
  while (2 * n <= kMaxSegment && segments_of(a.size(), 2 * n) >= kSegments) n *= 2;
  return welch(a, rate, n);
}

// The smallest step the record moves by, when every move is a whole number of it.
double quantization_step(const std::vector<double>& a) {
  double step = INFINITY;
  for (std::size_t k = 1; k < a.size(); ++k)
    if (const double d = std::fabs(a[k] - a[k - 1]); d > 0.0) step = std::min(step, d);
  if (!std::isfinite(step)) return 0.0;
  const std::size_t stride = std::max<std::size_t>(1, a.size() / 4000);
  for (std::size_t k = stride; k < a.size(); k += stride) {
    const double ratio = std::fabs(a[k] - a[k - 1]) / step;
    if (std::fabs(ratio - std::round(ratio)) > 1e-3) return 0.0;
  }
  return step;
}

struct Band {
  double omega = 0.0, value = 0.0, rel_se = 0.0;
};

struct Fit {
  double m = 0.0, c = 0.0, a = 0.0, c_se = 0.0, aic = INFINITY, reduced_chi2 = INFINITY;
  std::size_t first = 0;  // the lowest band fitted
};

// Weighted least squares of B = c + A ω^-m (A = 0 when m = 0), A ≥ 0; weights from the
// model's own value, refined twice. Two parameters at most: the normal equations in closed form.
Fit fit(const std::vector<Band>& all, std::size_t first, double m) {
  const std::vector<Band> bands(all.begin() + static_cast<long>(first), all.end());
  const std::size_t J = bands.size();
  const bool tail = m > 0.0;
  std::vector<double> scale(J), x(J);
  for (std::size_t j = 0; j < J; ++j) scale[j] = bands[j].value, x[j] = tail ? std::pow(bands[j].omega, -m) : 0.0;
  Fit f;
  f.m = m;
  f.first = first;
  for (int pass = 0; pass < 3; ++pass) {
    double sw = 0.0, swx = 0.0, swxx = 0.0, swy = 0.0, swxy = 0.0;
    std::vector<double> w(J);
    for (std::size_t j = 0; j < J; ++j) {
      w[j] = 1.0 / std::pow(bands[j].rel_se * scale[j], 2);
      sw += w[j], swx += w[j] * x[j], swxx += w[j] * x[j] * x[j];
      swy += w[j] * bands[j].value, swxy += w[j] * x[j] * bands[j].value;
    }
    double c = swy / sw, a = 0.0, c_variance = 1.0 / sw;
    if (tail) {
      const double det = sw * swxx - swx * swx;
      c = (swxx * swy - swx * swxy) / det;
      a = (sw * swxy - swx * swy) / det;
      c_variance = swxx / det;
      if (!(a >= 0.0)) return f;  // not this model: a spectrum rising with ω is no wave tail
    }
    double chi2 = 0.0;
    for (std::size_t j = 0; j < J; ++j) chi2 += w[j] * std::pow(bands[j].value - (c + a * x[j]), 2);
    const int p = tail ? 2 : 1;
    const double dof = std::max(1.0, static_cast<double>(J) - p);
    f.c = c;
    f.a = a;
    f.c_se = std::sqrt(c_variance * std::max(1.0, chi2 / dof));
    f.aic = chi2 + 2.0 * p;
    f.reduced_chi2 = chi2 / dof;
    for (std::size_t j = 0; j < J; ++j) scale[j] = std::max(c + a * x[j], 1e-300);
  }
  return f;
}

// var(Δa) = 2σd² + the waves' own differences: an upper bound, for records too short for Welch.
double first_difference_bound(const std::vector<double>& a, double rate) {
  double mean = 0.0, square = 0.0;
  for (std::size_t k = 1; k < a.size(); ++k) mean += (a[k] - a[k - 1]) / static_cast<double>(a.size() - 1);
  for (std::size_t k = 1; k < a.size(); ++k) square += std::pow(a[k] - a[k - 1] - mean, 2);
  return square / static_cast<double>(std::max<std::size_t>(a.size() - 2, 1)) / 2.0 / rate;
}

}  // namespace

NoiseEstimate estimate_noise_unguarded(const std::vector<double>& a, double rate);

NoiseEstimate estimate_noise(const std::vector<double>& a, double rate) {
  NoiseEstimate e = estimate_noise_unguarded(a, rate);
  if (!std::isfinite(e.sigma2_m2_s3) || !std::isfinite(e.std_error_m2_s3)) {
    e = NoiseEstimate{};
    e.warning = "the record's spectrum is not finite (values too large): σn² not estimated";
  }
  return e;
}

NoiseEstimate estimate_noise_unguarded(const std::vector<double>& a, double rate) {
  NoiseEstimate e;
  std::ostringstream text;
  text.precision(3);
  if (a.size() < 3 || !(rate > 0.0) || !std::isfinite(rate)) {
    e.warning = "the record is too short to estimate σn²";
    return e;
  }
  e.quantization_m_s2 = quantization_step(a);
  if (segments_of(a.size(), kMinSegment) < kFewestSegments) {
    e.sigma2_m2_s3 = first_difference_bound(a, rate);
    e.std_error_m2_s3 = e.sigma2_m2_s3;
    e.method = "variance of first differences (an upper bound: the waves' differences count as noise)";
    e.warning = "the record is too short for a Welch noise floor (" + std::to_string(kFewestSegments) + " segments of " +
                std::to_string(kMinSegment) + " samples); σn² is only bounded";
    return e;
  }
  const WelchSpectrum w = welch_of(a, rate);
  // The heave peak: the spectrum over ω⁴, from 0.15 rad/s to a quarter of Nyquist.
  const double nyquist = M_PI * rate;
  double best = -1.0;
  for (std::size_t k = 1; k < w.omega_rad_s.size(); ++k) {
    const double omega = w.omega_rad_s[k];
    if (omega < 0.15 || omega > 0.25 * nyquist) continue;
    if (const double heave = w.density[k] / std::pow(omega, 4); heave > best) best = heave, e.heave_peak_rad_s = omega;
  }
  const double top = 0.9 * nyquist, bottom = std::min(6.0 * std::max(e.heave_peak_rad_s, 0.15), top / 4.0);
  // Log-spaced bands, each of at least 8 bins; the median's bias for χ²_ν/ν is (1 − 2/(9ν))³.
  const double median_bias = std::pow(1.0 - 2.0 / (9.0 * w.degrees_of_freedom()), 3);
  std::vector<Band> bands;
  const int count = 24;
  std::size_t k = 1;
  while (k < w.omega_rad_s.size() && w.omega_rad_s[k] < bottom) ++k;
  for (int j = 1; j <= count && k < w.omega_rad_s.size(); ++j) {
    const double edge = bottom * std::pow(top / bottom, double(j) / count);
    std::vector<double> bins;
    for (; k < w.omega_rad_s.size() && (w.omega_rad_s[k] < edge || bins.size() < 8); ++k) bins.push_back(w.density[k]);
    if (bins.size() < 8) break;
    std::vector<double> sorted = bins;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    const double median = sorted[sorted.size() / 2] / median_bias;
    const auto lines = std::count_if(bins.begin(), bins.end(), [&](double b) { return b > 5.0 * median; });
    e.line_bins += static_cast<int>(lines);
    if (4 * lines > static_cast<long>(bins.size()) || !(median > 0.0) || !std::isfinite(median)) continue;
    // The median of n correlated bins (Hann: about 1.5 bins apart are independent), efficiency 2/π.
    const double rel_se = std::sqrt(2.0 / w.degrees_of_freedom()) * std::sqrt(1.5 * M_PI / 2.0 / static_cast<double>(bins.size()));
    bands.push_back({0.5 * (w.omega_rad_s[k - bins.size()] + w.omega_rad_s[k - 1]), median, rel_se});
  }
  // An anti-alias or digital low-pass filter rolls the floor off below Nyquist: the top bands
  // that fall below a fifth of the upper bands' median are its, not the noise's, and are dropped.
  if (bands.size() >= 8) {
    std::vector<double> upper;
    for (const Band& b : bands) upper.push_back(b.value);
    std::nth_element(upper.begin(), upper.begin() + static_cast<long>(upper.size() / 2), upper.end());
    const double reference = upper[upper.size() / 2];
    while (bands.size() > 1 && bands.back().value < 0.2 * reference) {
      e.roll_off_rad_s = bands.back().omega;
      bands.pop_back();
    }
  }
  e.bands = static_cast<int>(bands.size());
  if (bands.size() < 8) {
    double floor = INFINITY;
    for (const Band& b : bands) floor = std::min(floor, b.value);
    e.sigma2_m2_s3 = std::isfinite(floor) ? floor : first_difference_bound(a, rate);
    e.std_error_m2_s3 = e.sigma2_m2_s3;
    e.method = "the lowest band of the Welch spectrum above the sea (an upper bound)";
    e.warning = "no band between 6 ωp and Nyquist to fit a noise floor in: the record is sampled too slowly for its sea";
    return e;
  }
  // The wave's flank may reach above 6 ωp (a sea cut sharply, a vessel's resonance): the lowest
  // bands are dropped one by one while the fit is poor. Among the fits of each start, the model
  // by Akaike's criterion; among the starts, the first whose fit is good (reduced χ² ≤ 2), or the
  // best if none is.
  const std::size_t min_bands = 8;
  Fit chosen;
  std::vector<Fit> fits;
  for (std::size_t first = 0; first + min_bands <= bands.size(); ++first) {
    std::vector<Fit> at;
    for (double m : {0.0, 1.0, 2.0, 4.0, 8.0}) at.push_back(fit(bands, first, m));
    const Fit best = *std::min_element(at.begin(), at.end(), [](const Fit& x, const Fit& y) { return x.aic < y.aic; });
    if (!std::isfinite(best.aic)) continue;
    if (fits.empty() || best.reduced_chi2 < chosen.reduced_chi2) chosen = best, fits = at;
    if (best.reduced_chi2 <= 2.0) break;
  }
  if (fits.empty()) chosen = fit(bands, bands.size() - min_bands, 0.0), fits = {chosen};
  double low = chosen.c, high = chosen.c;  // the plausible models (within 2 of the best AIC)
  for (const Fit& f : fits)
    if (f.aic < chosen.aic + 2.0) low = std::min(low, f.c), high = std::max(high, f.c);
  // Unresolved, the design needs a bound: the band at 6 ωp holds the noise (white, by the
  // README's model) and whatever wave is left, and lies below any roll-off the top may have.
  const double bound_at_bottom = bands.front().value;
  bands.erase(bands.begin(), bands.begin() + static_cast<long>(chosen.first));
  e.bands = static_cast<int>(bands.size());
  e.band_low_rad_s = bands.front().omega;
  e.band_high_rad_s = bands.back().omega;
  e.sigma2_m2_s3 = chosen.c;
  e.std_error_m2_s3 = std::hypot(chosen.c_se, 0.5 * (high - low));
  e.tail_exponent = chosen.m;
  e.tail_share_at_top = chosen.a > 0.0 ? chosen.a * std::pow(bands.back().omega, -chosen.m) / bands.back().value : 0.0;
  text << "noise floor of the acceleration's Welch spectrum, " << bands.size() << " bands over " << e.band_low_rad_s << "-"
       << e.band_high_rad_s << " rad/s fitted as σn² + Aω^-m (m = " << chosen.m << (chosen.m == 0.0 ? ": flat" : "") << ")";
  e.method = text.str();
  // Resolved only where the floor shows: the noise at least a tenth of the top band (a tail
  // model is otherwise an extrapolation), a tail fitted over at least a factor 4 in frequency,
  // and a standard error within 15 %.
  e.resolved = chosen.c > 0.0 && e.std_error_m2_s3 <= 0.15 * chosen.c && e.tail_share_at_top <= 0.9 &&
               (chosen.m == 0.0 || e.band_high_rad_s >= 4.0 * e.band_low_rad_s);
  if (!e.resolved) {
    std::ostringstream why;
    why.precision(3);
    why << "no noise floor shows (the fit's σn² " << chosen.c << " ± " << e.std_error_m2_s3
        << "; the wave tail, lines or a roll-off fill the spectrum up to Nyquist): σn² is only bounded, by the spectrum at 6 ωp, "
        << bound_at_bottom << "; give --sigma2 from the data sheet";
    e.warning = why.str();
    e.sigma2_m2_s3 = bound_at_bottom;
    e.std_error_m2_s3 = bound_at_bottom;
  }
  if (e.quantization_m_s2 > 0.0) {
    const double q = e.quantization_m_s2 * e.quantization_m_s2 / (12.0 * rate);
    if (q > 0.5 * e.sigma2_m2_s3) {
      std::ostringstream why;
      why.precision(3);
      why << (e.warning.empty() ? "" : e.warning + "; ") << "quantization (step " << e.quantization_m_s2
          << " m/s², q²/(12 fs) = " << q << ") dominates the floor";
      e.warning = why.str();
    }
  }
  return e;
}

}  // namespace heavekit::sim
