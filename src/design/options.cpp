#include "design/options.h"

#include <cmath>
#include <sstream>

namespace heavekit::design {
namespace {
struct Checker {
  std::ostringstream m;
  bool ok() const { return m.str().empty(); }
  void positive(const char* name, double v) {
    if (ok() && !(std::isfinite(v) && v > 0)) m << name << " must be finite and > 0, got " << v;
  }
  void finite(const char* name, double v) {
    if (ok() && !std::isfinite(v)) m << name << " must be finite, got " << v;
  }
  void ordered(const char* lo_name, double lo, const char* hi_name, double hi) {
    if (ok() && !(lo < hi)) m << lo_name << " (" << lo << ") must be < " << hi_name << " (" << hi << ")";
  }
};
}  // namespace

std::string Constraints::validate() const {
  Checker c;
  c.positive("constraints.omega_c_ratio_min", omega_c_ratio_min);
  c.positive("constraints.omega_c_ratio_max", omega_c_ratio_max);
  c.ordered("constraints.omega_c_ratio_min", omega_c_ratio_min, "constraints.omega_c_ratio_max", omega_c_ratio_max);
  if (c.ok() && omega_c_ratio_max >= 1.0)
    c.m << "constraints.omega_c_ratio_max must be < 1 (the cutoff below the wave), got " << omega_c_ratio_max;
  c.positive("constraints.gain_min", gain_min);
  c.positive("constraints.gain_max", gain_max);
  c.ordered("constraints.gain_min", gain_min, "constraints.gain_max", gain_max);
  c.finite("constraints.zero_ratio_min", zero_ratio_min);
  c.finite("constraints.zero_ratio_max", zero_ratio_max);
  c.ordered("constraints.zero_ratio_min", zero_ratio_min, "constraints.zero_ratio_max", zero_ratio_max);
  c.positive("constraints.pole_ratio_min", pole_ratio_min);
  c.positive("constraints.pole_ratio_max", pole_ratio_max);
  c.ordered("constraints.pole_ratio_min", pole_ratio_min, "constraints.pole_ratio_max", pole_ratio_max);
  c.positive("constraints.band_gain_min", band_gain_min);
  if (settling_max_s) c.positive("constraints.settling_max_s", *settling_max_s);
  return c.m.str();
}

std::string SolverOptions::validate() const {
  Checker c;
  if (local_algorithm != "slsqp" && local_algorithm != "mma")
    c.m << "solver.local_algorithm must be slsqp or mma, got '" << local_algorithm << "'";
  if (c.ok() && (starts < 0 || starts > 1000)) c.m << "solver.starts must be in [0, 1000], got " << starts;
  if (c.ok() && (max_evaluations < 10 || max_evaluations > 1000000))
    c.m << "solver.max_evaluations must be in [10, 1000000], got " << max_evaluations;
  c.positive("solver.relative_tolerance", relative_tolerance);
  return c.m.str();
}

std::string SensorDrift::validate() const {
  Checker c;
  if (!(std::isfinite(bias_random_walk_m2_s5) && bias_random_walk_m2_s5 >= 0.0 && bias_random_walk_m2_s5 <= 1.0))
    c.m << "sensor.bias_random_walk_m2_s5 must be in [0, 1], got " << bias_random_walk_m2_s5;
  if (c.ok() && !(std::isfinite(bias_step_m_s2) && std::abs(bias_step_m_s2) <= 5.0))
    c.m << "sensor.bias_step_m_s2 must be in [-5, 5], got " << bias_step_m_s2;
  if (c.ok() && !(std::isfinite(bias_step_window_s) && bias_step_window_s >= 0.0 && bias_step_window_s <= 1e7))
    c.m << "sensor.bias_step_window_s must be in [0, 1e7] (0: no step term), got " << bias_step_window_s;
  return c.m.str();
}

std::string LeadLagOptions::validate() const {
  Checker c;
  if (error_scale_factor) c.positive("lead_lag.error_scale_factor", *error_scale_factor);
  if (c.ok() && !(jonswap_gamma >= 1.0 && jonswap_gamma <= 10.0))
    c.m << "lead_lag.jonswap_gamma must be in [1, 10], got " << jonswap_gamma;
  return c.m.str();
}

std::string DesignOptions::validate() const {
  for (const std::string& m : {cost.validate(), sensor.validate(), constraints.validate(), solver.validate(), lead_lag.validate()})
    if (!m.empty()) return m;
  if (!(std::isfinite(zeta) && zeta > 0)) {
    std::ostringstream m;
    m << "zeta must be finite and > 0, got " << zeta;
    return m.str();
  }
  return "";
}

}  // namespace heavekit::design
