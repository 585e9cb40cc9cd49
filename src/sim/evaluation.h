#pragma once
// Runs the runtime's AdaptiveHeaveFilter, the code a controller runs, over a record of
// accelerometer samples for each chosen family, and scores its heave against a reference.
#include <cstddef>
#include <string>
#include <vector>

#include "filters/families.h"
#include "heavekit/runtime/design_table.h"

namespace heavekit::sim {

struct RunOptions {
  std::vector<Family> families{std::begin(all_families), std::end(all_families)};
  std::vector<Family> spectral_families;  // the spectral variants to run as well (tables' spectral_* columns)
  bool higher_order = false;              // the higher-order family too (the table view's higher_order table)
  bool observer = false;                  // the Kalman observer of the measured spectrum (runtime/heave_observer.h)
  double bias_walk_m2_s5 = 0.0;           // the sensor's qb, for the observer's model
  bool adaptive = true;                 // false: fixed designs at the nominal sea state
  double sigma2_m2_s3 = 1e-4;           // the σn² the design assumes (the data sheet's)
  double nominal_omega_p_rad_s = 0.63;  // the fixed design's sea state, and the estimator's start
  double nominal_amplitude_m = 1.0;
  std::size_t estimator_window = 2048;  // samples at 4 Hz: 256, 512, 1024 or 2048
  double gravity_m_s2 = 9.80665;        // the runtime's nominal g
  double settling_cycles = 16.0;        // the filter counts as settling for this many 1/ωc
  bool transient_correction = true;     // the runtime's power-on and bias-step corrections (false: as before them)
  bool power_on_estimate = true;        // with them, the power-on estimate's blend (runtime/power_on_estimate.h)
  bool power_on_hold = true;            // its fade waits for a ready family (false: it fades from power_on_max_s)
  bool follow_sea_changes = true;       // the sea-state estimator's recent-window test (SeaStateOptions::recent_fraction)
  bool small_step_watch = true;         // with the corrections, the families' test for small bias steps (runtime/small_step_watch.h)
  bool sea_retune_map = true;           // re-designs map the states for the estimated sea (runtime/retune_map.h), not a sine at ωp
  bool jump_retune = true;              // the higher order retunes on a jump its output agrees with (AdaptiveOptions::jump_retune_agreement)
  bool power_on_bank = true;            // the power-on estimate on three sea models, the nearest chosen at the first estimate (runtime/power_on_bank.h); the observer's first fit maps from it
  std::vector<double> delays_s;         // delayed outputs to run beside each filter (runtime/delayed_heave.h), 1–600 s
  // The observer's re-designs: < 0 within the sample (the default); ≥ 0 in the background
  // (ObserverOptions::background_design), each taking over this long after step() asked for
  // it, as on a controller whose worker needs that long for the fits and the Riccati solve.
  double design_latency_s = -1.0;

  std::string validate() const;  // empty when valid
};

// A delayed output, aligned with the reference: heave_m[k] estimates the heave at sample k
// (the runtime produced it at k + delay); NaN where the record ends before it was produced.
struct DelayedRun {
  double delay_s = 0.0;
  std::string method = "fir";  // "fir": delayed_heave.h; "fixed_lag": the observer's smoother (fixed_lag_smoother.h)
  std::vector<double> heave_m;
  std::vector<unsigned> status;  // runtime::HeaveStatus bits, for the instant estimated
};

struct FilterRun {
  Family family = Family::standard;
  bool spectral = false;
  bool higher_order = false;  // then `family` is meaningless
  bool observer = false;      // and so then
  std::string name() const {
    if (observer) return "observer";
    return higher_order ? "higher_order" : (spectral ? "spectral_" : "") + std::string(json_name(family));
  }
  std::vector<double> heave_m;
  std::vector<unsigned> status;               // runtime::HeaveStatus bits per sample
  std::vector<float> omega_p_rad_s, amplitude_m, omega_c_rad_s;  // estimates and design per sample
  std::size_t rejected_samples = 0;
  std::size_t bias_steps_detected = 0;
  double last_bias_step_m_s2 = 0.0;      // the size of the last one detected
  std::size_t sea_changes_followed = 0;  // changes the sea-state estimator declared and followed
  std::vector<DelayedRun> delayed;
};

std::vector<FilterRun> run_filters(const runtime::DesignTableView& table, const std::vector<double>& accelerometer_m_s2,
                                   double sample_rate_hz, const RunOptions& options);

struct Score {
  bool settled = false;
  double settling_time_s = 0.0;  // first sample after which the status never says settling again
  double scored_s = 0.0;
  double rms_m = 0.0, max_m = 0.0;
  // Over the whole record, from the first sample: what an operator sees from power-up,
  // the turn-on transient included (scored whether or not the filter settled).
  double rms_from_start_m = 0.0, max_from_start_m = 0.0;
  double spec_tolerance_m = 0.0;  // max(5 cm, 5 % of the reference amplitude √2·std)
  double within_spec_share = 0.0;
  double best_lag_s = 0.0;        // delay of the estimate against the reference (> 0: late)
  double omega_p_mean_rad_s = 0.0, amplitude_mean_m = 0.0, omega_c_mean_rad_s = 0.0;
  unsigned status_seen = 0;       // every status bit raised in the scored window
};

// The reference over [begin, end) (non-empty): its mean and amplitude √2·std.
struct ReferenceStats {
  double mean = 0.0, amplitude_m = 0.0;
};
ReferenceStats reference_stats(const std::vector<double>& reference_m, std::size_t begin, std::size_t end);

// RMS and largest |estimate − (reference − reference_mean)| over [begin, end) (non-empty),
// and the share within `tolerance_m`.
struct ErrorStats {
  double rms_m = 0.0, max_m = 0.0, within_share = 0.0;
};
ErrorStats error_stats(const std::vector<double>& estimate_m, const std::vector<double>& reference_m, std::size_t begin,
                       std::size_t end, double reference_mean, double tolerance_m);

// A delayed output's score, after its status last said settling: RMS and largest error, and
// the share within max(2 cm, 2 % of the reference amplitude √2·std) (the delayed heave's
// usual specification).
struct DelayedScore {
  double delay_s = 0.0;
  bool settled = false;
  double settling_time_s = 0.0, scored_s = 0.0;
  double rms_m = 0.0, max_m = 0.0, spec_tolerance_m = 0.0, within_spec_share = 0.0;
};
DelayedScore score_delayed(const DelayedRun& run, const std::vector<double>& reference_m, double sample_rate_hz,
                           bool remove_reference_mean = false);

// remove_reference_mean: compare against the reference minus its mean over the window
// (a recorded position has an arbitrary zero; the filters' output has none).
Score score(const FilterRun& run, const std::vector<double>& reference_m, double sample_rate_hz,
            bool remove_reference_mean = false);

}  // namespace heavekit::sim
