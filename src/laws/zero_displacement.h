#pragma once
// Closed forms for the zero-displacement filter Hzd(s) = s(s + a)/D(s)² (Sec. 3.2).
#include <cmath>

namespace heavekit::laws {

// (24) relative error at ωp
inline double zd_error(double omega_c, double omega_p, double a) {
  const double wc = omega_c, wp = omega_p;
  const double radicand = std::pow(wc, 8) + 8 * wc * wc * std::pow(wp, 6) + a * a * std::pow(wp, 6) +
                          4 * std::sqrt(2.0) * wc * std::pow(wp, 4) * a * (wc * wc - wp * wp);
  return std::sqrt(std::max(radicand, 0.0)) / (std::pow(wc, 4) + std::pow(wp, 4));
}
// (25) the a that minimizes (24)
inline double zd_optimal_a(double omega_c, double omega_p) {
  const double wc = omega_c, wp = omega_p;
  return 2 * std::sqrt(2.0) * wc * (std::pow(wp, 6) - wc * wc * std::pow(wp, 4)) / std::pow(wp, 6);
}
// (25), asymptote for ωp ≫ ωc
inline double zd_optimal_a_asymptote(double omega_c) { return 2 * std::sqrt(2.0) * omega_c; }

// (26) AS PRINTED: the minimal error. DISAGREES with (24) at (25) for finite ωc/ωp.
inline double zd_min_error_as_printed(double omega_c, double omega_p) {
  const double wc = omega_c, wp = omega_p;
  return wc * wc * std::sqrt(std::pow(wc, 4) + 16 * std::pow(wp, 4)) / (std::pow(wc, 4) + std::pow(wp, 4));
}
// (26) CORRECTED. Write (24)'s radicand as f(a) = c + a² ωp⁶ + 2 a B with
// B = 2√2 ωc ωp⁴ (ωc² − ωp²). At a_opt = −B/ωp⁶, f = c − B²/ωp⁶
//   = ωc⁸ + 8ωc²ωp⁶ − 8ωc²ωp²(ωc² − ωp²)² = ωc⁸ − 8ωc⁶ωp² + 16ωc⁴ωp⁴ = (ωc⁴ − 4ωc²ωp²)²,
// so e_min = ωc² |4ωp² − ωc²| / (ωc⁴ + ωp⁴). Same asymptote 4(ωc/ωp)².
inline double zd_min_error_corrected(double omega_c, double omega_p) {
  const double wc = omega_c, wp = omega_p;
  return wc * wc * std::abs(4 * wp * wp - wc * wc) / (std::pow(wc, 4) + std::pow(wp, 4));
}
// (26), asymptote
inline double zd_min_error_asymptote(double omega_c, double omega_p) { return 4 * std::pow(omega_c / omega_p, 2); }
// (27) noise variance (holds at the asymptotic a = 2√2 ωc)
inline double zd_noise_variance(double omega_c, double sigma2) {
  return 9.0 / 16.0 * std::sqrt(2.0) * sigma2 / (omega_c * omega_c * omega_c);
}
// (28) cost
inline double zd_cost(double omega_c, double omega_p, double amplitude, double sigma2) {
  return 16 * amplitude * amplitude * std::pow(omega_c / omega_p, 4) + zd_noise_variance(omega_c, sigma2);
}
// (29) optimal cutoff
inline double zd_optimal_cutoff(double omega_p, double amplitude, double sigma2) {
  return std::pow(27 * std::sqrt(2.0) * sigma2 * std::pow(omega_p, 4) / (1024 * amplitude * amplitude), 1.0 / 7.0);
}

}  // namespace heavekit::laws
