#pragma once
// The observer family (runtime/heave_observer.h) on a known spectrum, for the design side:
// the runtime's own fit of that spectrum, its Kalman design, and the filter's RMS error on
// the spectrum it was given or on another (a model error's cost), from its frequency
// response, beside the causal limit (limit/wiener.h) of the true spectrum:
//     G(e^{jωT}) = Cp (I − (I − K H) Φ e^{−jωT})⁻¹ K          (acceleration → heave)
//     e² = ∫_band |1 + ω² G|² S(ω) dω + (1/π) ∫_0^{π fs} |G|² σn² dω,
// the first the sea the filter misses, the second the noise it passes (σn² two-sided,
// core/units.h). Sampled heave at 100 Hz is the continuous heave there: no aliasing term.
#include <complex>
#include <functional>
#include <string>

#include "heavekit/runtime/observer_design.h"
#include "heavekit/runtime/sea_model_fit.h"

namespace heavekit::limit {

struct ObserverCheckOptions {
  std::function<double(double)> heave_density;  // one-sided S(ω) [m²·s/rad], the truth
  double omega_p_rad_s = 0.63;                   // where the fit's nodes are placed (0.2–6 ωp)
  double band_low_rad_s = 0.2, band_high_rad_s = 3.0;  // S is 0 outside
  double sigma2 = 1e-6;                          // σn² [(m/s²)²·s]
  double sample_rate_hz = 100.0;
  double bias_walk_m2_s5 = 1e-10;                // the model's qb (the runtime's floor)
  double peak_scale = 1.0;                       // the model's frequencies × this: a peak estimated off
  double variance_scale = 1.0;                   // the model's variance × this
  int fit_evaluations = 400;
  std::string validate() const;                  // empty when valid, else names the field and value
};

struct ObserverCheck {
  runtime::SeaModel model;
  double fit_rms_log_error = 0.0;  // the fit's RMS of ln(model/spectrum) over its nodes
  runtime::ObserverDesign design;
  double own_rms_m = 0.0;      // the filter's own 1σ (its Riccati covariance)
  double actual_rms_m = 0.0;   // its error on the true spectrum (above)
  double missed_sea_rms_m = 0.0, passed_noise_rms_m = 0.0;  // the two parts of actual_rms_m
  double limit_rms_m = 0.0;    // the causal limit of the true spectrum
};

ObserverCheck check_observer(const ObserverCheckOptions& options);

// The steady observer as a filter, acceleration to heave: G(e^{jωT}) above, T = 1/fs [s].
std::complex<double> observer_response(const runtime::ObserverDesign& design, double omega_rad_s, double sample_period_s);

}  // namespace heavekit::limit
