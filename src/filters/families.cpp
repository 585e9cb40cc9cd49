#include "filters/families.h"

#include <sstream>
#include <stdexcept>

namespace heavekit {
namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  if (ok) return;
  std::ostringstream msg;
  msg << field << " must be " << rule << ", got " << value;
  throw std::invalid_argument(msg.str());
}
void require_finite(const char* field, double value) { require(std::isfinite(value), field, value, "finite"); }
void require_cutoff(double omega_c, double zeta) {
  require(std::isfinite(omega_c) && omega_c > 0.0, "omega_c_rad_s", omega_c, "finite and > 0");
  require(std::isfinite(zeta) && zeta > 0.0, "zeta", zeta, "finite and > 0");
}
TransferFunction over_highpass_squared(std::vector<double> num, double omega_c, double zeta) {
  return TransferFunction(Polynomial(std::move(num)), Polynomial(highpass_denominator_squared(omega_c, zeta)));
}

}  // namespace

TransferFunction transfer_function(const StandardFilter& f) {
  require_cutoff(f.omega_c_rad_s, f.zeta);
  return over_highpass_squared({1.0, 0.0, 0.0}, f.omega_c_rad_s, f.zeta);
}

TransferFunction transfer_function(const LeadLagFilter& f) {
  require_cutoff(f.omega_c_rad_s, f.zeta);
  require_finite("v", f.v);
  require_finite("w_rad_s", f.w_rad_s);
  const double vw = f.v * f.w_rad_s;
  return over_highpass_squared({1.0, 0.0, 0.0}, f.omega_c_rad_s, f.zeta) *
         TransferFunction({f.v, vw}, {1.0, vw});
}

TransferFunction transfer_function(const ZeroDisplacementFilter& f) {
  require_cutoff(f.omega_c_rad_s, f.zeta);
  require_finite("a_rad_s", f.a_rad_s);
  return over_highpass_squared({1.0, f.a_rad_s, 0.0}, f.omega_c_rad_s, f.zeta);
}

TransferFunction transfer_function(const PoleZeroFilter& f) {
  require_cutoff(f.omega_c_rad_s, f.zeta);
  require_finite("gain", f.gain);
  require_finite("zero_rad_s", f.zero_rad_s);
  require_finite("pole_rad_s", f.pole_rad_s);
  std::vector<double> num, den;
  pole_zero_coefficients(f.omega_c_rad_s, f.gain, f.zero_rad_s, f.pole_rad_s, f.zeta, num, den);
  return TransferFunction(std::move(num), std::move(den));
}

double relative_error(const TransferFunction& h, double omega_rad_s) {
  const std::complex<double> s(0.0, omega_rad_s);
  return std::abs(1.0 - s * s * h(s));
}

const char* cli_name(Family f) {
  switch (f) {
    case Family::standard: return "standard";
    case Family::lead_lag: return "lead-lag";
    case Family::zero_displacement: return "zero-displacement";
    case Family::pole_zero: return "pole-zero";
  }
  return "unknown";
}

const char* json_name(Family f) {
  switch (f) {
    case Family::standard: return "standard";
    case Family::lead_lag: return "lead_lag";
    case Family::zero_displacement: return "zero_displacement";
    case Family::pole_zero: return "pole_zero";
  }
  return "unknown";
}

Family family_from_cli_name(const std::string& name) {
  for (Family f : all_families)
    if (name == cli_name(f) || name == json_name(f)) return f;
  throw std::invalid_argument("unknown filter family '" + name +
                              "' (expected standard, lead-lag, zero-displacement or pole-zero)");
}

}  // namespace heavekit
