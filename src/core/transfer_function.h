#pragma once
// Rational transfer function num(s)/den(s) of a continuous-time SISO system.
#include <complex>
#include <vector>

#include "core/polynomial.h"

namespace heavekit {

enum class Stability { stable, marginal, unstable };
const char* to_string(Stability s);

class TransferFunction {
 public:
  TransferFunction() = default;
  // Throws std::invalid_argument for an empty or zero denominator.
  TransferFunction(Polynomial numerator, Polynomial denominator);
  TransferFunction(std::vector<double> num_highest_first, std::vector<double> den_highest_first);

  const Polynomial& numerator() const { return num_; }
  const Polynomial& denominator() const { return den_; }

  std::complex<double> operator()(std::complex<double> s) const { return num_(s) / den_(s); }
  std::complex<double> at_frequency(double omega_rad_s) const { return (*this)({0.0, omega_rad_s}); }
  double magnitude(double omega_rad_s) const { return std::abs(at_frequency(omega_rad_s)); }
  // Phase in radians, unwrapped continuously from ω → 0+ (see phase_unwrapped_deg).
  double phase_rad(double omega_rad_s) const { return std::arg(at_frequency(omega_rad_s)); }

  TransferFunction operator*(const TransferFunction& other) const;

  std::vector<std::complex<double>> poles() const { return den_.roots(); }
  std::vector<std::complex<double>> zeros() const { return num_.roots(); }
  // Relative tolerance on the real part, scaled by the pole's magnitude, that counts as
  // "on the imaginary axis".
  Stability stability(double axis_tolerance = 1e-12) const;
  bool is_proper() const { return num_.degree() <= den_.degree(); }
  bool is_strictly_proper() const { return num_.degree() < den_.degree(); }

 private:
  Polynomial num_;
  Polynomial den_;
};

// Phase in degrees at each ω (ascending), unwrapped so it is continuous along the grid.
std::vector<double> phase_unwrapped_deg(const TransferFunction& h, const std::vector<double>& omega_rad_s);

}  // namespace heavekit
