#pragma once
// Closed forms for the standard filter H(s) = s²/D(s)² (Sec. 2), exactly as printed.
// ωc cutoff, ωp dominant heave frequency [rad/s], Ap heave amplitude [m], σn² noise
// density [(m/s²)²·s].
#include <cmath>

namespace heavekit::laws {

// (7) e = |1 - s²H(s)| at s = iωp
inline double standard_error(double omega_c, double omega_p) {
  return std::sqrt(std::pow(omega_c, 8) + 8 * std::pow(omega_p, 6) * omega_c * omega_c) /
         (std::pow(omega_p, 4) + std::pow(omega_c, 4));
}
// (7), asymptote for ωp ≫ ωc
inline double standard_error_asymptote(double omega_c, double omega_p) { return 2 * std::sqrt(2.0) * omega_c / omega_p; }
// (10) noise variance
inline double standard_noise_variance(double omega_c, double sigma2) {
  return sigma2 / (std::pow(2.0, 3.5) * omega_c * omega_c * omega_c);
}
// (11) cost J (an upper bound on the error variance)
inline double standard_cost(double omega_c, double omega_p, double amplitude, double sigma2) {
  const double r = omega_c / omega_p;
  return 8 * amplitude * amplitude * r * r + standard_noise_variance(omega_c, sigma2);
}
// (12) optimal cutoff
inline double standard_optimal_cutoff(double omega_p, double amplitude, double sigma2) {
  return std::pow(2.0, -1.5) * std::pow(3 * sigma2 * omega_p * omega_p / (amplitude * amplitude), 0.2);
}
// (4) response of H to a bias step Δb, with ωn = ωc/√2
inline double standard_bias_step_response(double t, double omega_c, double delta_b) {
  const double wn = omega_c / std::sqrt(2.0);
  const double decay = std::exp(-wn * t);
  return delta_b * t / (2 * wn) * decay * (std::cos(wn * t) + std::sin(wn * t)) -
         delta_b / (2 * wn * wn) * decay * std::sin(wn * t);
}
// The time constant stated in Sec. 2.2, T = 2√2π/ωc.
inline double standard_time_constant_as_printed(double omega_c) { return 2 * std::sqrt(2.0) * M_PI / omega_c; }

}  // namespace heavekit::laws
