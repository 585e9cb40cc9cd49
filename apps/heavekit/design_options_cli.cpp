#include "design_options_cli.h"

#include <stdexcept>

namespace heavekit::cli {

void DesignCli::add_sea_state(CLI::App& app) {
  app.add_option("--omega-p", sea.omega_p_rad_s, "dominant heave frequency ωp [rad/s]")->required();
  app.add_option("--amplitude", sea.amplitude_m, "heave amplitude Ap [m]")->required();
  app.add_option("--sigma2", sea.sigma2, "accelerometer noise density σn² [(m/s²)²·s]")->required();
}

void DesignCli::add_design(CLI::App& app) {
  app.add_option("--bias-walk", options.sensor.bias_random_walk_m2_s5, "bias random walk intensity qb [(m/s²)²/s] (default 0)");
  app.add_option("--bias-step", options.sensor.bias_step_m_s2, "turn-on bias Δb to design for [m/s²] (needs --bias-window)");
  app.add_option("--bias-window", options.sensor.bias_step_window_s, "window T over which the bias step's error is averaged [s]");
  app.add_option("--weights", weights, "Q1,Q2,Q3 of (31)")->delimiter(',')->expected(3)->capture_default_str();
  app.add_option("--ratios", ratios, "ω2/ωp,ω3/ωp of (31)")->delimiter(',')->expected(2)->capture_default_str();
  app.add_option("--error-power", options.cost.error_power, "2: squared errors (default), 1: as printed in (31)")
      ->capture_default_str();
  app.add_option("--pole-ratio-min", options.constraints.pole_ratio_min, "−p/ωc lower bound")->capture_default_str();
  app.add_option("--settling-max", options.constraints.settling_max_s, "bound on the 2 % bias-step settling time [s]");
  app.add_option("--R", options.lead_lag.error_scale_factor, "lead-lag error scale factor R (default: computed)");
  app.add_option("--starts", options.solver.starts, "quasi-random starts of the global stage")->capture_default_str();
  app.add_option("--algorithm", options.solver.local_algorithm, "slsqp|mma")->capture_default_str();
}

void DesignCli::finalize() {
  if (const std::string m = sea.validate(); !m.empty()) throw std::invalid_argument(m);
  if (weights.size() != 3) throw std::invalid_argument("--weights needs 3 values");
  if (ratios.size() != 2) throw std::invalid_argument("--ratios needs 2 values");
  options.cost.weights = {weights[0], weights[1], weights[2]};
  options.cost.frequency_ratios = {ratios[0], ratios[1]};
  if (const std::string m = options.validate(); !m.empty()) throw std::invalid_argument(m);
  sea.drift_m2_s5 = options.sensor.intensity_m2_s5();
}

}  // namespace heavekit::cli
