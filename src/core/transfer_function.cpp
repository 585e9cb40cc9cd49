#include "core/transfer_function.h"

#include <cmath>
#include <stdexcept>

namespace heavekit {

const char* to_string(Stability s) {
  switch (s) {
    case Stability::stable: return "stable";
    case Stability::marginal: return "marginal";
    case Stability::unstable: return "unstable";
  }
  return "unknown";
}

TransferFunction::TransferFunction(Polynomial numerator, Polynomial denominator)
    : num_(std::move(numerator)), den_(std::move(denominator)) {
  if (den_.is_zero()) throw std::invalid_argument("transfer function: denominator is zero");
}

TransferFunction::TransferFunction(std::vector<double> num, std::vector<double> den)
    : TransferFunction(Polynomial(std::move(num)), Polynomial(std::move(den))) {}

TransferFunction TransferFunction::operator*(const TransferFunction& other) const {
  return TransferFunction(num_ * other.num_, den_ * other.den_);
}

Stability TransferFunction::stability(double axis_tolerance) const {
  Stability result = Stability::stable;
  for (const auto& pole : poles()) {
    const double scale = std::max(std::abs(pole), 1e-300);
    if (pole.real() > axis_tolerance * scale) return Stability::unstable;
    if (pole.real() >= -axis_tolerance * scale) result = Stability::marginal;
  }
  return result;
}

std::vector<double> phase_unwrapped_deg(const TransferFunction& h, const std::vector<double>& omega) {
  std::vector<double> out;
  out.reserve(omega.size());
  double previous = 0.0;
  for (std::size_t i = 0; i < omega.size(); ++i) {
    double phase = h.phase_rad(omega[i]) * 180.0 / M_PI;
    if (i > 0) phase -= 360.0 * std::round((phase - previous) / 360.0);
    out.push_back(phase);
    previous = phase;
  }
  return out;
}

}  // namespace heavekit
