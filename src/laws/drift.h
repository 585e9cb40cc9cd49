#pragma once
// The paper's cost functions extended by the bias drift term (heavekit, not in the paper).
//
// A bias random walk b' = w, w white of intensity qb [(m/s²)²/s], reaches the estimate as
// H(s) · w/s: its variance is qb · (1/2π) ∫ |H(iω)|²/ω² dω, a Phillips integral of H(s)/s.
// A turn-on bias step Δb leaves the transient H(s) Δb/s, whose energy is Δb² times the same
// integral (Parseval); averaged over a window T it adds Δb²/T to qb. Both enter as
//     q = qb + Δb²/T   [(m/s²)²/s].
// With D(s) = s² + √2 ωc s + ωc² the integrals scale as 1/ωc⁵:
//     (1/2π) ∫ ω²/|D|⁴ dω = 2^-3.5 / ωc⁵          (H/s = s/D²: standard; lead-lag with v² = 1)
//     (1/2π) ∫ (ω² + a²)/|D|⁴ dω = 25·2^-3.5 / ωc⁵  (Hzd/s = (s + a)/D², a = 2√2 ωc)
// (both checked against the Phillips integral in tests/laws_test.cpp). The extended costs
//     (11') J   = 8 Ap² (ωc/ωp)²  + σn²/(2^3.5 ωc³)      + q/(2^3.5 ωc⁵)
//     (21') Jll = 8 R² Ap² (ωc/ωp)² + σn²/(2^3.5 ωc³)    + q/(2^3.5 ωc⁵)
//     (28') Jzd = 16 Ap² (ωc/ωp)⁴ + 9√2 σn²/(16 ωc³)     + 25 q/(2^3.5 ωc⁵)
// have dJ/dωc = 0 at the root of A ωc^n − B ωc² − C = 0 (multiply by ωc⁶, resp. ωc⁶):
//     (12')  16 Ap²/ωp² · ωc⁷ − 3σn²/2^3.5 · ωc² − 5q/2^3.5 = 0
//     (22')  the same with Ap → R Ap
//     (29')  64 Ap²/ωp⁴ · ωc⁹ − 27√2 σn²/16 · ωc² − 125 q/2^3.5 = 0
// One sign change, so exactly one positive root (Descartes), and J is convex in ωc there.
// At q = 0 each is the paper's law: ωc⁵ = 3σn²ωp²/(2^7.5 Ap²) is (12), ωc⁷ = 27√2 σn² ωp⁴/(1024 Ap²) is (29).
#include <cmath>

namespace heavekit::laws {

inline constexpr double drift_constant = 0.088388347648318440550;  // 2^-3.5

// The unique positive root of A x^n − B x² − C (A > 0, B, C ≥ 0, n > 2, B + C > 0):
// bracketed between the points where A x^n equals one, then twice, the larger of B x², C;
// then Newton's method safeguarded by bisection, to rounding.
inline double descartes_positive_root(double A, int n, double B, double C) {
  auto f = [&](double x) { return A * std::pow(x, n) - B * x * x - C; };
  const double b_root = B > 0 ? std::pow(B / A, 1.0 / (n - 2)) : 0.0, c_root = C > 0 ? std::pow(C / A, 1.0 / n) : 0.0;
  double lo = std::fmax(b_root, c_root);
  double hi = std::fmax(b_root * std::pow(2.0, 1.0 / (n - 2)), c_root * std::pow(2.0, 1.0 / n)) * (1 + 1e-12);
  if (C == 0.0) return b_root;  // exactly the paper's law
  double x = 0.5 * (lo + hi);
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double fx = f(x);
    if (fx > 0) hi = x; else lo = x;
    const double slope = n * A * std::pow(x, n - 1) - 2 * B * x;
    double next = x - fx / slope;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-16 * x) return next;
    x = next;
  }
  return x;
}

// The drift variances, q · (1/2π)∫|H/s|² dω.
inline double standard_drift_variance(double omega_c, double q) { return q * drift_constant / std::pow(omega_c, 5); }
inline double zd_drift_variance(double omega_c, double q) { return 25.0 * q * drift_constant / std::pow(omega_c, 5); }

// (11'), (12')
inline double extended_standard_cost(double omega_c, double omega_p, double amplitude, double sigma2, double q) {
  const double r = omega_c / omega_p;
  return 8 * amplitude * amplitude * r * r + sigma2 * drift_constant / std::pow(omega_c, 3) +
         standard_drift_variance(omega_c, q);
}
inline double extended_standard_cutoff(double omega_p, double amplitude, double sigma2, double q) {
  return descartes_positive_root(16 * amplitude * amplitude / (omega_p * omega_p), 7, 3 * sigma2 * drift_constant,
                                 5 * q * drift_constant);
}
// (21'), (22')
inline double extended_lead_lag_cutoff(double omega_p, double amplitude, double sigma2, double q, double R) {
  return extended_standard_cutoff(omega_p, R * amplitude, sigma2, q);
}
// (28'), (29')
inline double extended_zd_cost(double omega_c, double omega_p, double amplitude, double sigma2, double q) {
  return 16 * amplitude * amplitude * std::pow(omega_c / omega_p, 4) +
         9.0 / 16.0 * std::sqrt(2.0) * sigma2 / std::pow(omega_c, 3) + zd_drift_variance(omega_c, q);
}
inline double extended_zd_cutoff(double omega_p, double amplitude, double sigma2, double q) {
  return descartes_positive_root(64 * amplitude * amplitude / std::pow(omega_p, 4), 9,
                                 27.0 * std::sqrt(2.0) / 16.0 * sigma2, 125 * q * drift_constant);
}

}  // namespace heavekit::laws
