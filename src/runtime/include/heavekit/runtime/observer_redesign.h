#pragma once
// One re-design of the observer family (heave_observer.h), apart from the filter so that it
// may run in the background (ObserverOptions::background_design, design_handoff.h): what it
// needs (the measured spectrum's nodes, the sea state, the model in use) and what it decides
// (keep the model, refuse the spectrum, or adopt a new model with its design). run() reads
// only the job, the fitter and the settings; no heap, no exceptions.
#include <cmath>
#include <cstddef>

#include "heavekit/runtime/innovation_step_test.h"
#include "heavekit/runtime/observer_design.h"
#include "heavekit/runtime/sea_model_fit.h"
#include "heavekit/runtime/spectrum_nodes.h"

namespace heavekit::runtime {

// The JONSWAP shape `shape` (fitted at ωp = 1) moved to omega_p and scaled to peak_value there.
inline SeaModel shape_at(const SeaModel& shape, double omega_p, double peak_value) noexcept {
  SeaModel m = shape;
  const double log_scale = std::log(omega_p);
  for (int k = 0; k < SeaModel::pairs; ++k) m.log_omega[k] += log_scale;
  m.log_omega_zero += log_scale;
  m.omega_lowpass *= omega_p;
  m.log_gain = 0.0;
  m.log_gain = 0.5 * std::log(std::fmax(peak_value, 1e-300) / m.power(omega_p));
  return m;
}

// What a re-design reads of the observer's options (ObserverOptions documents each).
struct RedesignSettings {
  SeaModelFitOptions fit;
  double refit_ratio = 1.3, switch_gain = 1.5;
  std::size_t cold_starts = 3;
  double sample_rate_hz = 100.0;
  ObserverDesignOptions design;
  SeaModel shape;  // every cold fit's start
};

template <class T, std::size_t Nodes>
struct ObserverRedesign {
  enum Outcome : unsigned char { nothing, keep, refuse, adopt } outcome = nothing;
  SpectrumNodes<Nodes> nodes;
  double omega_p = 0.0, amplitude = 0.0, adopted_misfit = HUGE_VAL;
  bool keep_possible = false;  // a model to keep, on the sea it was fitted to
  bool warm = false;           // fit from the model in use alone
  bool full_window = false, fitted = false;
  bool shape_fallback = false;  // out: the model adopted is the estimated sea's JONSWAP shape, no fit
  SeaModel model;              // in: the model in use; out: the one to adopt
  SeaModelFitResult fit;       // out: the fit whose error is reported
  ObserverDesign design;       // out: the design to adopt
  typename InnovationStepTest<T>::Signature signature;  // out: the design's step signature

  void run(SeaModelFitter<Nodes>& fitter, const RedesignSettings& s) noexcept {
    fitted = false;
    shape_fallback = false;
    const double peak = nodes_peak(nodes);
    // Cold (the JONSWAP shape at the measured peak) while young or after a jump; then warm,
    // from the model in use alone (a cold fit each time doubled the re-design's cost and
    // found no better model once settled, measured).
    SeaModelFitResult best, kept;
    if (keep_possible) kept = fitter.assess(nodes, model, s.fit);
    if (warm) {  // the model in use still fits as well as when it was adopted: no fit needed
      if (kept.misfit <= s.refit_ratio * adopted_misfit) return keep_model(kept);
    } else {  // from the JONSWAP shape, and from it narrowed and widened: LM finds local minima
      best = fitter.fit(nodes, shape_at(s.shape, omega_p, peak), s.fit);
      for (int start = 1; start < int(s.cold_starts); ++start) {
        SeaModel m = shape_at(s.shape, omega_p, peak);
        const double spread = start % 2 ? 0.8 : 1.25;
        for (int k = 0; k < SeaModel::pairs; ++k) m.log_omega[k] = std::log(omega_p) + spread * (m.log_omega[k] - std::log(omega_p));
        m.log_gain = 0.0;
        m.log_gain = 0.5 * std::log(peak / m.power(omega_p));
        const SeaModelFitResult r = fitter.fit(nodes, m, s.fit);
        if (r.misfit < best.misfit) best = r;
      }
    }
    if (keep_possible) {
      const SeaModelFitResult from_model = fitter.fit(nodes, model, s.fit);
      if (from_model.misfit < best.misfit) best = from_model;
    }
    fitted = true;
    // Hysteresis: a sea that has not jumped keeps its model unless the new one fits the new
    // spectrum clearly better: every switch costs a little (the mapping is not exact), and
    // switching more often lost more than the better fits gained (measured: 12 runs, the
    // provisional spectrum's model kept as well, 0.0240 against 0.0246 m on constant-bias).
    if (keep_possible && kept.misfit <= s.switch_gain * best.misfit) return keep_model(kept);
    outcome = refuse;
    if (!(best.misfit < HUGE_VAL) || !(best.m0_ratio > 0.5 && best.m0_ratio < 2.0)) {
      // No fit to trust, and no model to keep (none measured yet, or the sea has jumped from
      // it): the JONSWAP shape at the estimated ωp and Ap, what the other families design for,
      // rather than the default sea's or the old sea's model. On the flume record 4101_2 the
      // fits of a narrow peak read misfits of 2–3 and m0 at 0.05–0.6 of the spectrum's, and
      // the observer ran on its default sea's model until a fit passed: 21.2 → 20.4 mm
      // against the camera, 2.4 → 1.7 mm against the two-sided estimate (measured). The
      // model's own misfit is reported (heave_model_misfit beyond the limit).
      if (keep_possible || !estimated_shape(fitter, s, best)) return;
      shape_fallback = true;
    }
    design = design_observer(best.model, s.design);
    if (!design.valid) return;
    InnovationStepTest<T>::step_signature(design, s.sample_rate_hz, signature);
    fit = best;
    model = best.model;
    outcome = adopt;
  }

 private:
  // The shape at omega_p scaled to the heave variance amplitude²/2, as the estimate has it
  // (amplitude_variance_scale), into `into` with its misfit on the nodes.
  bool estimated_shape(SeaModelFitter<Nodes>& fitter, const RedesignSettings& s, SeaModelFitResult& into) noexcept {
    SeaModel m = shape_at(s.shape, omega_p, 1.0);
    ObserverDesign sampled;
    discretize_sea_model(m, s.design, sampled);  // its heave RMS, without a Riccati solve
    if (!(sampled.heave_rms_m > 0.0) || !std::isfinite(sampled.heave_rms_m) || !(amplitude > 0.0)) return false;
    m.log_gain += 0.5 * std::log(amplitude_variance_scale(amplitude, sampled.heave_rms_m));
    into = fitter.assess(nodes, m, s.fit);
    into.model = m;
    return true;
  }

  void keep_model(const SeaModelFitResult& kept) noexcept {
    fit = kept;
    outcome = keep;
  }
};

}  // namespace heavekit::runtime
