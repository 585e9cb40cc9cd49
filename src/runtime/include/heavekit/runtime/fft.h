#pragma once
// In-place iterative radix-2 FFT on fixed storage (no heap), N a power of two.
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>

namespace heavekit::runtime {

template <class T, std::size_t N>
void fft_in_place(std::array<std::complex<T>, N>& x) noexcept {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "FFT size must be a power of two");
  for (std::size_t i = 1, j = 0; i < N; ++i) {  // bit reversal
    std::size_t bit = N >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  // Products written out in real arithmetic: std::complex's operator* goes through the
  // NaN-checking __muldc3 unless compiled with -ffast-math, several times slower.
  for (std::size_t len = 2; len <= N; len <<= 1) {
    const T angle = T(-2) * T(M_PI) / T(len);
    const T step_re = std::cos(angle), step_im = std::sin(angle);
    for (std::size_t start = 0; start < N; start += len) {
      T w_re = T(1), w_im = T(0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<T> a = x[start + k], c = x[start + k + len / 2];
        const T b_re = c.real() * w_re - c.imag() * w_im, b_im = c.real() * w_im + c.imag() * w_re;
        x[start + k] = {a.real() + b_re, a.imag() + b_im};
        x[start + k + len / 2] = {a.real() - b_re, a.imag() - b_im};
        const T next_re = w_re * step_re - w_im * step_im;
        w_im = w_re * step_im + w_im * step_re;
        w_re = next_re;
      }
    }
  }
}

}  // namespace heavekit::runtime
