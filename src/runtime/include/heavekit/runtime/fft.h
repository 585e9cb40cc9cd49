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
  for (std::size_t len = 2; len <= N; len <<= 1) {
    const T angle = T(-2) * T(M_PI) / T(len);
    const std::complex<T> step(std::cos(angle), std::sin(angle));
    for (std::size_t start = 0; start < N; start += len) {
      std::complex<T> w(1, 0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<T> a = x[start + k], b = x[start + k + len / 2] * w;
        x[start + k] = a + b;
        x[start + k + len / 2] = a - b;
        w *= step;
      }
    }
  }
}

}  // namespace heavekit::runtime
