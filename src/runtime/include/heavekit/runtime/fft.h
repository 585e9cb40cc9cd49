#pragma once
// In-place iterative radix-2 FFT on fixed storage (no heap), N a power of two.
#include "heavekit/runtime/numbers.h"
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>

namespace heavekit::runtime {

// The FFT in its passes, for a caller that spreads it over samples: bit_reverse, then
// fft_pass for len = 2, 4, …, N; fft_in_place runs them all.
template <class T, std::size_t N>
void bit_reverse(std::array<std::complex<T>, N>& x) noexcept {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "FFT size must be a power of two");
  for (std::size_t i = 1, j = 0; i < N; ++i) {
    std::size_t bit = N >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
}

// Products written out in real arithmetic: std::complex's operator* goes through the
// NaN-checking __muldc3 unless compiled with -ffast-math, several times slower.
template <class T, std::size_t N>
void fft_pass(std::array<std::complex<T>, N>& x, std::size_t len) noexcept {
  const T angle = T(-2) * T(pi) / T(len);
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

template <class T, std::size_t N>
void fft_in_place(std::array<std::complex<T>, N>& x) noexcept {
  bit_reverse(x);
  for (std::size_t len = 2; len <= N; len <<= 1) fft_pass(x, len);
}

// |X[k]|², k < N/2, of the DFT of N real samples, by one complex FFT of N/2 points:
// z[n] = x[2n] + i x[2n+1], then X[k] = E[k] + e^{−2πik/N} O[k] with
// E[k] = (Z[k] + Z*[N/2−k])/2 and O[k] = (Z[k] − Z*[N/2−k])/(2i).
// `work` is scratch of N/2 points; cos_table/sin_table hold cos, sin(2πk/N) for k < N/2.
// In three parts for a caller that spreads it: real_fft_pack, the FFT of `work`, real_fft_power_of.
template <class T, std::size_t N>
void real_fft_pack(const std::array<T, N>& x, std::array<std::complex<T>, N / 2>& work) noexcept {
  for (std::size_t n = 0; n < N / 2; ++n) work[n] = {x[2 * n], x[2 * n + 1]};
}

template <class T, std::size_t H>
void real_fft_power_of(const std::array<std::complex<T>, H>& work, const std::array<T, H>& cos_table,
                       const std::array<T, H>& sin_table, std::array<T, H>& power) noexcept {
  for (std::size_t k = 0; k < H; ++k) {
    const std::complex<T> zk = work[k], zc = std::conj(work[k == 0 ? 0 : H - k]);
    const T e_re = (zk.real() + zc.real()) / 2, e_im = (zk.imag() + zc.imag()) / 2;
    const T d_re = (zk.real() - zc.real()) / 2, d_im = (zk.imag() - zc.imag()) / 2;
    const T o_re = d_im, o_im = -d_re;  // d / i
    const T c = cos_table[k], s = -sin_table[k];  // e^{−2πik/N}
    const T x_re = e_re + c * o_re - s * o_im, x_im = e_im + c * o_im + s * o_re;
    power[k] = x_re * x_re + x_im * x_im;
  }
}

template <class T, std::size_t N>
void real_fft_power(const std::array<T, N>& x, std::array<std::complex<T>, N / 2>& work,
                    const std::array<T, N / 2>& cos_table, const std::array<T, N / 2>& sin_table,
                    std::array<T, N / 2>& power) noexcept {
  real_fft_pack(x, work);
  fft_in_place(work);
  real_fft_power_of(work, cos_table, sin_table, power);
}

}  // namespace heavekit::runtime
