#pragma once
// The paper's four heave-filter families, position estimate p̂ = H(s) · a_z:
//   standard           H(s)   = s² / D(s)²                               (eq. 3)
//   lead-lag           Hll(s) = s² / D(s)² · (v s + v w) / (s + v w)     (eq. 15)
//   zero displacement  Hzd(s) = s (s + a) / D(s)²                        (eq. 23)
//   pole-zero          Hpz(s) = s² / D(s)² · K (s - z) / (s - p)         (eq. 30)
// with D(s) = s² + 2 ζ ωc s + ωc², ζ = 1/√2 by default (two 2nd-order Butterworth
// highpasses). Frequencies in rad/s.
#include <cmath>
#include <string>
#include <vector>

#include "core/transfer_function.h"

namespace heavekit {

inline constexpr double butterworth_zeta = 0.70710678118654752440;

struct StandardFilter {
  double omega_c_rad_s = 0.1;
  double zeta = butterworth_zeta;
};
struct LeadLagFilter {
  double omega_c_rad_s = 0.1;
  double v = 1.0;        // lead-lag gain at high frequency (dimensionless)
  double w_rad_s = 0.1;  // the element's pole sits at -v w, its zero at -w
  double zeta = butterworth_zeta;
};
struct ZeroDisplacementFilter {
  double omega_c_rad_s = 0.1;
  double a_rad_s = 0.0;  // the displaced zero sits at -a
  double zeta = butterworth_zeta;
};
struct PoleZeroFilter {
  double omega_c_rad_s = 0.1;
  double gain = 1.0;
  double zero_rad_s = -0.1;  // z, the added zero (a signed location on the real axis)
  double pole_rad_s = -0.1;  // p, the added pole; p < 0 for stability
  double zeta = butterworth_zeta;
};

// Coefficient builders, highest power first, templated for automatic differentiation.
template <class T>
std::vector<T> highpass_denominator_squared(const T& omega_c, const T& zeta) {
  const std::vector<T> d{T(1), T(2) * zeta * omega_c, omega_c * omega_c};
  std::vector<T> out(5, T(0));
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) out[i + j] += d[i] * d[j];
  return out;
}

template <class T>
void pole_zero_coefficients(const T& omega_c, const T& gain, const T& zero, const T& pole, const T& zeta,
                            std::vector<T>& num, std::vector<T>& den) {
  num = {gain, -gain * zero, T(0), T(0)};  // K s² (s - z)
  const std::vector<T> d2 = highpass_denominator_squared(omega_c, zeta);
  den.assign(6, T(0));  // D(s)² (s - p)
  for (std::size_t i = 0; i < 5; ++i) {
    den[i] += d2[i];
    den[i + 1] -= pole * d2[i];
  }
}

// Each throws std::invalid_argument naming the field and value when a parameter is
// non-finite or out of its domain (ωc > 0, ζ > 0).
TransferFunction transfer_function(const StandardFilter& f);
TransferFunction transfer_function(const LeadLagFilter& f);
TransferFunction transfer_function(const ZeroDisplacementFilter& f);
TransferFunction transfer_function(const PoleZeroFilter& f);

// The relative real-time error e(ω) = |1 - (iω)² H(iω)| (eq. 7 and its analogues (16),
// (24)), from the transfer function itself.
double relative_error(const TransferFunction& h, double omega_rad_s);

// Names as used on the command line and in JSON.
enum class Family { standard, lead_lag, zero_displacement, pole_zero };
const char* cli_name(Family f);   // "standard", "lead-lag", "zero-displacement", "pole-zero"
const char* json_name(Family f);  // "standard", "lead_lag", "zero_displacement", "pole_zero"
Family family_from_cli_name(const std::string& name);  // throws std::invalid_argument
inline constexpr Family all_families[] = {Family::standard, Family::lead_lag, Family::zero_displacement,
                                          Family::pole_zero};

}  // namespace heavekit
