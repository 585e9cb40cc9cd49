#include "design/cost.h"

#include <cmath>
#include <sstream>

#include "variance/variance.h"

namespace heavekit::design {

std::string SeaState::validate() const {
  std::ostringstream m;
  if (!(std::isfinite(omega_p_rad_s) && omega_p_rad_s > 0)) m << "omega_p_rad_s must be finite and > 0, got " << omega_p_rad_s;
  else if (!(std::isfinite(amplitude_m) && amplitude_m > 0)) m << "amplitude_m must be finite and > 0, got " << amplitude_m;
  else if (!(std::isfinite(sigma2) && sigma2 > 0)) m << "sigma2 must be finite and > 0, got " << sigma2;
  else if (!(std::isfinite(drift_m2_s5) && drift_m2_s5 >= 0)) m << "drift_m2_s5 must be finite and >= 0, got " << drift_m2_s5;
  return m.str();
}

std::string CostOptions::validate() const {
  std::ostringstream m;
  for (int i = 0; i < 3; ++i)
    if (!(std::isfinite(weights[i]) && weights[i] >= 0)) {
      m << "weights[" << i << "] must be finite and >= 0, got " << weights[i];
      return m.str();
    }
  if (!(weights[0] + weights[1] + weights[2] > 0)) return "weights must not all be zero";
  const double r2 = frequency_ratios[0], r3 = frequency_ratios[1];
  if (!(std::isfinite(r2) && r2 > 0 && r2 < 1)) m << "frequency_ratios[0] must be in (0, 1), got " << r2;
  else if (!(std::isfinite(r3) && r3 > 1)) m << "frequency_ratios[1] must be finite and > 1, got " << r3;
  else if (error_power != 1 && error_power != 2) m << "error_power must be 1 or 2, got " << error_power;
  return m.str();
}

std::array<double, 3> errors_at_cost_frequencies(const TransferFunction& h, const SeaState& sea,
                                                 const CostOptions& options) {
  return {relative_error(h, sea.omega_p_rad_s), relative_error(h, options.frequency_ratios[0] * sea.omega_p_rad_s),
          relative_error(h, options.frequency_ratios[1] * sea.omega_p_rad_s)};
}

double cost(const TransferFunction& h, const SeaState& sea, const CostOptions& options) {
  const VarianceResult noise = noise_variance(h, sea.sigma2, VarianceMethod::analytic);
  if (!noise.ok()) return INFINITY;
  double drift = 0.0;
  if (sea.drift_m2_s5 > 0.0) {
    const VarianceResult d = drift_variance(h, sea.drift_m2_s5, VarianceMethod::analytic);
    if (!d.ok()) return INFINITY;
    drift = d.value;
  }
  const auto e = errors_at_cost_frequencies(h, sea, options);
  double deterministic = 0.0, weight_sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    deterministic += options.weights[i] * (options.error_power == 2 ? e[i] * e[i] : e[i]);
    weight_sum += options.weights[i];
  }
  return sea.amplitude_m * sea.amplitude_m * deterministic + weight_sum * (noise.value + drift);
}

}  // namespace heavekit::design
