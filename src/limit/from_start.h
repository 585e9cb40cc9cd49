#pragma once
// The yardstick for power-on: the error of the optimal estimator against time after it is
// switched on, knowing the sea's spectrum but not its state, and the bias only by a prior.
//
// The sea is the fitted shaping filter (design/shaping_filter.h) times a 4th-order low-pass at
// twice the band's top (the fit's tail would alias): ẋ = A x + B w, p = C x, w unit white,
// relative degree 7, so p̈ = C A² x. The accelerometer samples at fs
//     a_k = C A² x(t_k) + b_k + n_k,   n_k white of variance σn² fs,   b' = √qb ν,
// and the Kalman filter of that model, started from the sea's stationary covariance (the heave
// and heave rate unknown) and a bias variance σb², has the least mean-square heave error of
// any estimator at every t ≥ 0. Its covariance needs no data: the error is computed, not
// sampled. Settled, it is the causal limit (limit/wiener.h) of the fitted spectrum, which the
// result reports beside it as a check. A yardstick, not a runtime family.
#include <vector>

#include "design/shaping_filter.h"
#include "design/spectral_cost.h"
#include "limit/wiener.h"

namespace heavekit::limit {

struct FromStartOptions {
  design::SpectralSea sea;         // its heave spectrum, band, ωp and σn²
  double bias_prior_m_s2 = 0.03;   // 1σ of the unknown turn-on bias
  double bias_walk_m2_s5 = 0.0;    // qb
  double sample_rate_hz = 16.0;    // the FIR check's and the limit grid's rate
  double duration_s = 600.0;
  std::string validate() const;    // empty when valid, else names the field and value
};

struct FromStartResult {
  design::ShapingFilter shaping;
  std::vector<double> t_s, heave_rms_m, bias_rms_m_s2;  // once a second, from the first sample
  double settled_rms_m = 0.0;        // at the end
  double time_to_within_10pct_s = 0.0;  // from which the error stays within 1.1 × settled
  double limit_of_fit_rms_m = 0.0;   // the causal limit of |F|² (the check), constant bias
};

FromStartResult error_from_start(const FromStartOptions& options);

// The same yardstick without a model of the sea. The fitted shaping filter's flanks are
// heavier than the sea's, and the curve above settles at its own limit, 21–27 % above the
// sea's. Here the estimator is the least-squares linear estimate of p(t) from every sample since
// power-on: a FIR whose length grows with t, solved on the true spectrum's sampled correlations
// (limit/wiener.h). The unknown turn-on bias is a prior, σb² added to every R_aa(mT). One
// Levinson recursion over the orders gives every t at once, in O(n²): 0.2 s for 600 s at
// 16 Hz. It is exact for the sampled problem, and settled it is the causal limit.
struct ExactFromStart {
  std::vector<double> t_s, heave_rms_m;  // once a second, from the first sample
  double settled_rms_m = 0.0;            // at the end
  double time_to_within_10pct_s = 0.0;   // from which the error stays within 1.1 × settled
  double limit_rms_m = 0.0;              // the causal limit on the same grid (the check)
};

// `limit`: the sea and sensor (its grid is used at fir_rate_hz, 16 Hz by default); throws
// std::invalid_argument naming the field for a bad prior or duration.
ExactFromStart exact_error_from_start(LimitOptions limit, double bias_prior_m_s2, double duration_s);

}  // namespace heavekit::limit
