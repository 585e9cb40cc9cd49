#pragma once
// Everything a grid point's design depends on, with in-class defaults and validate()
// returning a message that names the field (empty when valid). The sweep's JSON
// configuration maps onto these one to one.
#include <optional>
#include <string>

#include "design/cost.h"
#include "filters/families.h"

namespace heavekit::design {

// Constraints of the pole-zero design, in units of its own cutoff where that is natural.
struct Constraints {
  double omega_c_ratio_min = 0.002;  // ωc/ωp
  double omega_c_ratio_max = 0.9;
  double gain_min = 0.5;  // K; K > 0 keeps the high-frequency gain K/s² of a double integrator
  double gain_max = 2.0;
  double zero_ratio_min = -20.0;  // z/ωc (z > 0 is a right-half-plane zero)
  double zero_ratio_max = 0.0;    // z ≤ 0: minimum phase (a RHP zero admits sign-flipping all-pass optima)
  double pole_ratio_min = 0.25;  // −p/ωc: the added pole no slower than ωc/4 ...
  double pole_ratio_max = 20.0;  // ... and no faster than 20 ωc
  // K z/p, the gain between the cutoff and the added pole and zero: bounded like K, or a
  // fast pole-zero pair becomes a constant factor that shrinks the estimate below gain_min.
  double band_gain_min = 0.5;
  std::optional<double> settling_max_s;  // 2 % settling time of the bias-step response
  std::string validate() const;
};

struct SolverOptions {
  std::string local_algorithm = "slsqp";  // slsqp | mma (NLopt, exact gradients, nonlinear constraint)
  int starts = 8;                         // quasi-random starts besides the warm and standard ones
  int max_evaluations = 2000;             // per local solve
  double relative_tolerance = 1e-12;      // on J
  std::string validate() const;
};

struct LeadLagOptions {
  std::optional<double> error_scale_factor;  // R of (21), (22); computed (laws/numeric.h) when empty
  double jonswap_gamma = 3.3;
  std::string validate() const;
};

// The IMU's slow errors, fixed per sensor like σn² in the paper (core/units.h has the
// conversions from data-sheet figures). They enter every family's cost as the drift
// intensity q = qb + Δb²/T (laws/drift.h); all zero gives the paper's laws.
struct SensorDrift {
  double bias_random_walk_m2_s5 = 0.0;  // qb [(m/s²)²/s]
  double bias_step_m_s2 = 0.0;          // Δb, the turn-on bias to expect [m/s²]
  // T, over which the step's error energy is averaged [s]. 0 (the default) leaves the step
  // out of the cost: it happens once, at power-up, and weighting it would raise every
  // cutoff for good (docs/laws.md measures the trade).
  double bias_step_window_s = 0.0;
  double intensity_m2_s5() const {
    return bias_random_walk_m2_s5 + (bias_step_window_s > 0.0 ? bias_step_m_s2 * bias_step_m_s2 / bias_step_window_s : 0.0);
  }
  std::string validate() const;
};

struct DesignOptions {
  CostOptions cost;
  SensorDrift sensor;
  Constraints constraints;
  SolverOptions solver;
  LeadLagOptions lead_lag;
  double zeta = butterworth_zeta;
  std::string validate() const;
};

}  // namespace heavekit::design
