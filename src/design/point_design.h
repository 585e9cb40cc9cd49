#pragma once
// One grid point: the four families' designs at a sea state, all scored by the same J (31).
#include <Eigen/Core>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "design/options.h"

namespace heavekit::design {

struct Design {
  Family family = Family::standard;
  double omega_c_rad_s = 0.0;
  double v = 0.0, w_rad_s = 0.0;  // lead-lag
  double a_rad_s = 0.0;           // zero displacement
  double gain = 1.0, zero_rad_s = 0.0, pole_rad_s = 0.0;  // pole-zero
  double J = 0.0;
  std::array<double, 3> errors{};  // e(ωp), e(ω_2), e(ω_3)
  double noise_std_m = 0.0;
  double drift_std_m = 0.0;  // √ of the drift term σb² (cost.h)
  double spectral_rms_m = 0.0;  // √E of spectral_cost.h, for the spectral variants (0: not computed)
  double variance_check_rel_diff = 0.0;  // Åström against Lyapunov
  double settling_time_s = 0.0;          // 2 % settling of the bias-step response
  bool stable = true;
  bool admissible = true;  // within the pole-zero constraints, seen as a pole-zero filter
  std::string note;
  TransferFunction transfer_function(double zeta) const;
};

// Scaled optimizer variables u = (ln(ωc/ωp), K, z/ωc, p/ωc).
using PoleZeroVariables = std::array<double, 4>;

struct SolveReport {
  int evaluations = 0;
  int local_solves = 0;
  std::string status = "ok";  // ok | max_evaluations | failed
  double min_constraint_margin = 0.0;  // smallest slack over all constraints (relative), ≥ 0 when feasible
  PoleZeroVariables variables{};
};

struct PointDesign {
  SeaState sea;
  Design standard, lead_lag, zero_displacement, pole_zero;
  SolveReport solve;
  // The same families re-optimized for the spectrum-weighted error (spectral_cost.h), when
  // the sweep computes them.
  bool has_spectral = false;
  Design spectral_standard, spectral_lead_lag, spectral_zero_displacement, spectral_pole_zero;
  SolveReport spectral_solve;
  double lead_lag_R = 0.0;
};

// Fills J, errors, noise (cross-checked), settling and stability of a design whose
// family and parameters are set.
// `full` = false skips the two costly checks (Lyapunov cross-check, settling time), leaving NaN.
void evaluate_design(Design& d, const SeaState& sea, const DesignOptions& options, bool full = true);

// J of the standard design alone (no settling time, no variance cross-check): the
// optimizers' scale, so they see O(1) values.
double standard_reference_cost(const SeaState& sea, const DesignOptions& options);

Design standard_design(const SeaState& sea, const DesignOptions& options);
Design lead_lag_design(const SeaState& sea, const DesignOptions& options, double* R_used = nullptr);
Design zero_displacement_design(const SeaState& sea, const DesignOptions& options);

// Box bounds of the scaled variables, from the constraints.
void variable_bounds(const Constraints& c, PoleZeroVariables& lo, PoleZeroVariables& hi);
// The global stage's starts: the warm start (if any), the standard filter itself (K = 1,
// z = p) and solver.starts Halton points of the box.
std::vector<PoleZeroVariables> global_starts(const SeaState& sea, const DesignOptions& options,
                                             const PoleZeroVariables* warm_start);

// The pole-zero design by multi-start NLopt; warm_start (if any) is the neighbour's solution.
Design pole_zero_design(const SeaState& sea, const DesignOptions& options, const PoleZeroVariables* warm_start,
                        SolveReport& report);
// One bounded SLSQP solve in the scaled variables with the band-gain constraint, for any
// pole-zero objective: `cost` evaluates it on AutoDiff scalars (exact gradients) and returns
// false where the filter is not Hurwitz; `scale` brings it to O(1). u is moved to the
// solution; returns its value, and status ok | max_evaluations | failed.
using PoleZeroAD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 4, 1>>;
struct LocalSolve {
  double value = 0.0;
  std::string status = "ok";
  int evaluations = 0;
};
LocalSolve solve_pole_zero_local(const std::function<bool(const PoleZeroAD*, PoleZeroAD&)>& cost, double scale,
                                 const DesignOptions& options, PoleZeroVariables& u);

// The local solve alone, from one start (exposed for the multi-start tests).
double solve_pole_zero_from(const SeaState& sea, const DesignOptions& options, PoleZeroVariables& u, int& evaluations,
                            std::string& status);
Design pole_zero_from_variables(const SeaState& sea, const DesignOptions& options, const PoleZeroVariables& u);

PointDesign design_point(const SeaState& sea, const DesignOptions& options, const PoleZeroVariables* warm_start);

}  // namespace heavekit::design
