#include "core/fft.h"

#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/FFT>

namespace heavekit::fft {

std::size_t largest_prime_factor(std::size_t n) {
  std::size_t largest = 1;
  for (std::size_t p = 2; p * p <= n; ++p)
    while (n % p == 0) largest = p, n /= p;
  return n > 1 ? n : largest;
}

// kissfft has radix-2, 3, 4 and 5 butterflies; a factor up to 31 costs at most a few times more.
bool fast_without_bluestein(std::size_t n) { return largest_prime_factor(n) <= 31; }

namespace {

Spectrum kiss_forward(const Spectrum& x) {
  Eigen::FFT<double> fft;
  Spectrum y;
  fft.fwd(y, x);
  return y;
}

Spectrum kiss_inverse(const Spectrum& x) {
  Eigen::FFT<double> fft;
  Spectrum y;
  fft.inv(y, x);
  return y;
}

// The smallest length ≥ n made of 2, 3 and 5 only: kissfft's fastest radices, and up to half
// the memory of the next power of two.
std::size_t smooth_length(std::size_t n) {
  std::size_t best = 1;
  while (best < n) best *= 2;
  for (std::size_t p5 = 1; p5 < best; p5 *= 5)
    for (std::size_t p35 = p5; p35 < best; p35 *= 3) {
      std::size_t m = p35;
      while (m < n) m *= 2;
      best = std::min(best, m);
    }
  return best;
}

Spectrum bluestein(const Spectrum& x) {
  const std::size_t n = x.size(), m = smooth_length(2 * n - 1);
  // The chirp w_k = e^{iπ k²/N}; k² is reduced mod 2N first, so the angle stays exact for long records.
  Spectrum chirp(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto k2 = static_cast<unsigned long long>(k) * k % (2ULL * n);
    chirp[k] = std::polar(1.0, M_PI * static_cast<double>(k2) / static_cast<double>(n));
  }
  // Three buffers of length m at the most (a 24-hour 100 Hz record: m = 17.5 M, 280 MB each).
  Spectrum work(m, 0.0);
  work[0] = chirp[0];
  for (std::size_t k = 1; k < n; ++k) work[k] = work[m - k] = chirp[k];
  Spectrum chirp_spectrum = kiss_forward(work);
  std::fill(work.begin(), work.end(), 0.0);
  for (std::size_t k = 0; k < n; ++k) work[k] = x[k] * std::conj(chirp[k]);
  Spectrum product = kiss_forward(work);
  for (std::size_t k = 0; k < m; ++k) product[k] *= chirp_spectrum[k];
  Spectrum().swap(chirp_spectrum);
  Spectrum().swap(work);
  const Spectrum convolution = kiss_inverse(product);
  Spectrum y(n);
  for (std::size_t k = 0; k < n; ++k) y[k] = std::conj(chirp[k]) * convolution[k];
  return y;
}

}  // namespace

Spectrum forward(const Spectrum& x) {
  if (x.size() <= 1) return x;
  return fast_without_bluestein(x.size()) ? kiss_forward(x) : bluestein(x);
}

Spectrum forward(const std::vector<double>& x) { return forward(Spectrum(x.begin(), x.end())); }

Spectrum inverse(const Spectrum& x) {
  if (x.size() <= 1) return x;
  if (fast_without_bluestein(x.size())) return kiss_inverse(x);
  // ifft(X) = conj(fft(conj X)) / N
  Spectrum conjugated(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) conjugated[k] = std::conj(x[k]);
  Spectrum y = bluestein(conjugated);
  for (auto& v : y) v = std::conj(v) / static_cast<double>(x.size());
  return y;
}

std::vector<double> inverse_real(const Spectrum& x) {
  const Spectrum y = inverse(x);
  std::vector<double> real(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) real[k] = y[k].real();
  return real;
}

}  // namespace heavekit::fft
