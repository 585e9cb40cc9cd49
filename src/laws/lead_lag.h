#pragma once
// Closed forms for the lead-lag filter Hll(s) = s²/D(s)² · (v s + v w)/(s + v w) (Sec. 3.1).
#include <cmath>

namespace heavekit::laws {

struct LeadLagParameters {
  double v = 0.0;
  double w_rad_s = 0.0;
};

// (17) and (18)
inline double lead_lag_alpha(double wc, double wp, double v, double w) {
  const double vw = v * w;
  return 2 * std::sqrt(2.0) * wc * std::pow(wp, 4) - (2 * std::sqrt(2.0) * std::pow(wc, 3) + 4 * wc * wc * vw) * wp * wp +
         vw * std::pow(wc, 4);
}
inline double lead_lag_beta(double wc, double wp, double v, double w) {
  const double vw = v * w;
  return (1 - v) * std::pow(wp, 5) - (2 * std::sqrt(2.0) * wc * vw + 4 * wc * wc) * std::pow(wp, 3) +
         (2 * std::sqrt(2.0) * std::pow(wc, 3) * vw + std::pow(wc, 4)) * wp;
}
// (16) relative error at ωp
inline double lead_lag_error(double wc, double wp, double v, double w) {
  const double vw = v * w;
  return std::hypot(lead_lag_alpha(wc, wp, v, w), lead_lag_beta(wc, wp, v, w)) /
         ((std::pow(wp, 4) + std::pow(wc, 4)) * std::sqrt(wp * wp + vw * vw));
}
// (19), (20) as printed: the v, w that make (16) vanish.
inline LeadLagParameters lead_lag_parameters_as_printed(double wc, double wp) {
  LeadLagParameters p;
  p.v = (std::pow(wc, 6) + 2 * wc * wc * std::pow(wp, 4)) / (std::pow(wp, 4) * (wc * wc - 4 * wp * wp)) - 1;
  p.w_rad_s = 2 * std::sqrt(2.0) * std::pow(wp, 6) * (wc * wc - wp * wp) /
              (std::pow(wc, 7) + std::pow(wc, 3) * std::pow(wp, 4) + 4 * wc * std::pow(wp, 6));
  return p;
}
// (19), (20) solved directly from α = β = 0 with q = v w: α is linear in q,
//   q = 2√2 ωp² (ωc² − ωp²) / (ωc (ωc² − 4 ωp²)),
// and β = 0 then gives v = 1 − [(4ωc² + 2√2 ωc q) ωp² − ωc⁴ − 2√2 ωc³ q] / ωp⁴, w = q / v.
// Used as the reference form next to the printed one; verify compares both with a
// Newton solve of 1 − s²Hll(s) = 0 at s = iωp.
inline LeadLagParameters lead_lag_parameters_derived(double wc, double wp) {
  const double r2 = 2 * std::sqrt(2.0);
  const double q = r2 * wp * wp * (wc * wc - wp * wp) / (wc * (wc * wc - 4 * wp * wp));
  LeadLagParameters p;
  p.v = 1 - ((4 * wc * wc + r2 * wc * q) * wp * wp - std::pow(wc, 4) - r2 * std::pow(wc, 3) * q) / std::pow(wp, 4);
  p.w_rad_s = q / p.v;
  return p;
}
// (21) cost, with the error scale factor R
inline double lead_lag_cost(double omega_c, double omega_p, double amplitude, double sigma2, double R) {
  const double r = omega_c / omega_p;
  return 8 * R * R * amplitude * amplitude * r * r + sigma2 / (std::pow(2.0, 3.5) * std::pow(omega_c, 3));
}
// (22) optimal cutoff
inline double lead_lag_optimal_cutoff(double omega_p, double amplitude, double sigma2, double R) {
  return std::pow(2.0, -1.5) * std::pow(3 * sigma2 * omega_p * omega_p / (R * R * amplitude * amplitude), 0.2);
}

}  // namespace heavekit::laws
