#pragma once
// Wave-elevation spectra, one-sided in angular frequency: S(ω) [m²·s/rad], ∫_0^∞ S dω = m0
// = (Hs/4)². JONSWAP as defined in DNV-RP-C205 (2010), sec. 3.5.5: the Pierson-Moskowitz
// spectrum times γ^exp(−(ω−ωp)²/(2σ²ωp²)), σ = 0.07 (ω ≤ ωp) / 0.09 (ω > ωp), normalized by
// A_γ = 1 − 0.287 ln γ.
#include <cmath>

namespace heavekit::sea {

inline double pierson_moskowitz(double omega, double hs_m, double omega_p) {
  if (omega <= 0.0) return 0.0;
  const double x = omega_p / omega;
  return 5.0 / 16.0 * hs_m * hs_m * std::pow(omega_p, 4) * std::pow(omega, -5) * std::exp(-1.25 * std::pow(x, 4));
}

inline double jonswap(double omega, double hs_m, double omega_p, double gamma = 3.3) {
  if (omega <= 0.0) return 0.0;
  const double sigma = omega <= omega_p ? 0.07 : 0.09;
  const double shape = std::exp(-0.5 * std::pow((omega - omega_p) / (sigma * omega_p), 2));
  return (1.0 - 0.287 * std::log(gamma)) * pierson_moskowitz(omega, hs_m, omega_p) * std::pow(gamma, shape);
}

}  // namespace heavekit::sea
