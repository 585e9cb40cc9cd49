#pragma once
// The discrete Fourier transform of any length in O(n log n), for the design side.
//
//   X_k = Σ_n x_n e^{−2πi nk/N},   x_n = (1/N) Σ_k X_k e^{+2πi nk/N}   (Eigen's convention)
//
// Eigen's kissfft is fast for lengths made of small primes but falls back to an O(n·p) DFT
// for a large prime factor p: a 2-hour record of 719 765 = 5 × 143 953 samples took over ten
// minutes. Such lengths go through Bluestein's chirp-z transform instead: with nk =
// (n² + k² − (k − n)²)/2 the transform is a convolution, done by FFTs of the smallest length
// ≥ 2N − 1 made of 2, 3 and 5. (The runtime keeps its own fixed-size power-of-two FFT: runtime/fft.h.)
#include <complex>
#include <vector>

namespace heavekit::fft {

using Spectrum = std::vector<std::complex<double>>;

Spectrum forward(const std::vector<double>& x);
Spectrum forward(const Spectrum& x);
Spectrum inverse(const Spectrum& x);  // with the 1/N
// The real part of the inverse, for a spectrum with Hermitian symmetry.
std::vector<double> inverse_real(const Spectrum& x);

// The largest prime factor of n (1 for n ≤ 1), and whether kissfft takes n directly.
std::size_t largest_prime_factor(std::size_t n);
bool fast_without_bluestein(std::size_t n);

}  // namespace heavekit::fft
