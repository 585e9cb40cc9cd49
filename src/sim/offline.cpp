#include "sim/offline.h"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace heavekit::sim {

namespace {
std::vector<std::complex<double>> centred_spectrum(const std::vector<double>& a) {
  double mean = 0.0;
  for (double x : a) mean += x / static_cast<double>(a.size());
  std::vector<double> centred(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) centred[k] = a[k] - mean;
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, centred);
  return spectrum;
}
}  // namespace

double dominant_frequency(const std::vector<double>& a, double rate, double omega_min) {
  if (a.size() < 4) throw std::invalid_argument("dominant_frequency: record too short");
  const std::vector<std::complex<double>> spectrum = centred_spectrum(a);
  double best = 0.0, peak = 0.0;
  for (std::size_t k = 1; k <= a.size() / 2; ++k) {
    const double omega = 2.0 * M_PI * rate * static_cast<double>(k) / static_cast<double>(a.size());
    const double heave = std::norm(spectrum[k]) / std::pow(omega, 4);
    if (omega >= omega_min && heave > best) best = heave, peak = omega;
  }
  return peak;
}

std::vector<double> zero_phase_heave(const std::vector<double>& a, double rate, double lo, double hi) {
  if (a.size() < 4 || !(lo > 0.0 && hi > lo)) throw std::invalid_argument("zero_phase_heave: bad record or band");
  std::vector<std::complex<double>> spectrum = centred_spectrum(a);
  const double n = static_cast<double>(a.size());
  for (std::size_t k = 0; k < spectrum.size(); ++k) {
    const double bin = static_cast<double>(k <= a.size() / 2 ? k : a.size() - k);
    const double omega = 2.0 * M_PI * rate * bin / n;
    spectrum[k] = omega >= lo && omega <= hi ? -spectrum[k] / (omega * omega) : 0.0;
  }
  std::vector<double> x;
  Eigen::FFT<double> fft;
  fft.inv(x, spectrum);
  x.resize(a.size());
  return x;
}

double rms_difference(const std::vector<double>& estimate, const std::vector<double>& reference, std::size_t begin,
                      std::size_t end) {
  if (end <= begin) return NAN;
  double mean = 0.0, sum = 0.0;
  for (std::size_t k = begin; k < end; ++k) mean += reference[k] / static_cast<double>(end - begin);
  for (std::size_t k = begin; k < end; ++k) sum += std::pow(estimate[k] - (reference[k] - mean), 2);
  return std::sqrt(sum / static_cast<double>(end - begin));
}

}  // namespace heavekit::sim
