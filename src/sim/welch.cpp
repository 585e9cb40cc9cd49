#include "sim/welch.h"

#include <cmath>
#include <stdexcept>

#include "core/fft.h"

namespace heavekit::sim {

double WelchSpectrum::degrees_of_freedom() const { return 2.0 * segments / (1.0 + 2.0 * 0.167 * 0.167); }

double WelchSpectrum::one_sided_rad_s(std::size_t bin) const {
  const bool edge = bin == 0 || bin + 1 == density.size();
  return (edge ? 1.0 : 2.0) * density[bin] / (2.0 * M_PI);
}

WelchSpectrum welch(const std::vector<double>& x, double rate, std::size_t n) {
  if (n < 2 || (n & (n - 1)) != 0 || n > x.size()) throw std::invalid_argument("welch: the segment must be a power of two within the record");
  std::vector<double> window(n), segment(n), power(n / 2 + 1, 0.0);
  double window_power = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    window[k] = 0.5 - 0.5 * std::cos(2.0 * M_PI * double(k) / double(n));
    window_power += window[k] * window[k];
  }
  WelchSpectrum w;
  for (std::size_t start = 0; start + n <= x.size(); start += n / 2, ++w.segments) {
    double mean = 0.0;
    for (std::size_t k = 0; k < n; ++k) mean += x[start + k] / static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) segment[k] = (x[start + k] - mean) * window[k];
    const fft::Spectrum spectrum = fft::forward(segment);
    for (std::size_t k = 0; k <= n / 2; ++k) power[k] += std::norm(spectrum[k]);
  }
  for (std::size_t k = 0; k <= n / 2; ++k) {
    w.omega_rad_s.push_back(2.0 * M_PI * rate * double(k) / double(n));
    w.density.push_back(power[k] / (w.segments * window_power * rate));
  }
  return w;
}

}  // namespace heavekit::sim
