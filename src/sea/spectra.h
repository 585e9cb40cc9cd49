#pragma once
// Wave-elevation spectra, one-sided in angular frequency: S(ω) [m²·s/rad], ∫_0^∞ S dω = m0
// = (Hs/4)². JONSWAP as defined in DNV-RP-C205 (2010), sec. 3.5.5: the Pierson-Moskowitz
// spectrum times γ^exp(−(ω−ωp)²/(2σ²ωp²)), σ = 0.07 (ω ≤ ωp) / 0.09 (ω > ωp), normalized by
// A_γ = 1 − 0.287 ln γ (sec. 3.5.5.5), so that 4√m0 = Hs within about 1 % for 1 ≤ γ ≤ 7.
#include <array>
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

inline double omega_p_from_period(double tp_s) { return 2.0 * M_PI / tp_s; }

// One wave system: a JONSWAP (γ = 1 is Pierson–Moskowitz) of significant height hs_m.
struct WaveSystem {
  double hs_m = 0.0;
  double omega_p_rad_s = 0.63;
  double gamma = 3.3;
  double density(double omega) const { return hs_m > 0.0 ? jonswap(omega, hs_m, omega_p_rad_s, gamma) : 0.0; }
};

// A sea: up to two systems (swell plus wind sea) whose spectra add (DNV-RP-C205 3.5.8).
struct SeaSpectrum {
  std::array<WaveSystem, 2> systems{};
  double density(double omega) const { return systems[0].density(omega) + systems[1].density(omega); }
};

}  // namespace heavekit::sea
