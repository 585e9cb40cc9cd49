#pragma once
// The numeric counterparts of the closed forms: everything computed from the transfer
// functions and the analytic or numeric variance, none of it from the printed laws.
#include <functional>

#include "laws/lead_lag.h"

namespace heavekit::laws {

// Minimizer of a unimodal-in-practice f over [lo, hi] (lo > 0): a log-spaced scan brackets
// the minimum, then Brent's method (Boost.Math) refines it in log x.
double minimize_on_log_interval(const std::function<double(double)>& f, double lo, double hi);

// v, w with 1 − s²Hll(s) = 0 at s = iωp, by Newton's method on the transfer function itself
// (finite-difference Jacobian), started from the ωc/ωp → 0 limit v = −1, w = −ωp²/(√2 ωc).
LeadLagParameters lead_lag_parameters_numeric(double omega_c, double omega_p);

// a minimizing |1 − s²Hzd(s)| at s = iωp, from the transfer function.
double zd_optimal_a_numeric(double omega_c, double omega_p);

// Noise variance of a family by the analytic (Åström) method, σn² = 1 unless given.
double standard_noise_variance_numeric(double omega_c, double sigma2);
double lead_lag_noise_variance_numeric(double omega_c, double v, double w, double sigma2);
double zd_noise_variance_numeric(double omega_c, double a, double sigma2);

// The error scale factor R of (21), which the paper leaves undefined. heavekit defines
//   R²(ωc) = ∫ S(ω) e_ll(ω)² dω / ∫ S(ω) e(ω)² dω,
// the ratio of the heave-spectrum-weighted squared errors with and without the lead-lag
// element at the same cutoff, S a JONSWAP spectrum peaked at ωp (γ given), v, w tuned at
// ωp by (19), (20); and R is the fixed point of R → R(ωc,opt,ll(R)) with (22).
struct ErrorScaleFactor {
  double R = 1.0;
  double omega_c_rad_s = 0.0;
  int iterations = 0;
  bool converged = false;
};
double lead_lag_error_ratio(double omega_c, double omega_p, double gamma);
// With a drift intensity q > 0 the cutoff law is (22') of laws/drift.h instead of (22).
ErrorScaleFactor lead_lag_error_scale_factor(double omega_p, double amplitude, double sigma2, double gamma = 3.3,
                                             double q = 0.0);

}  // namespace heavekit::laws
