#pragma once
// The higher-order family's table. Its spectral error, divided by Ap², depends on the sea
// and sensor only through two numbers (scale the filter with ωp: design/higher_order.h),
//     noise number  ν = σn² / (Ap² ωp³),     drift number  β = q / (Ap² ωp⁵),
// so one design at ωp = 1 rad/s, Ap = 1 m, σn² = ν, q = β serves every (ωp, Ap, σn²) with
// those numbers: a 2-D table replaces the 3-D one (hundreds of points, not thousands, at
// about half a second each). Its axes span what the configuration's grid reaches.
//
// Lines of constant β are solved in ascending ν, each point warm-started from its
// neighbour (smooth tables); threads take whole lines, so the result does not depend on
// their number.
#include <functional>
#include <string>
#include <vector>

#include "design/higher_order.h"
#include "heavekit/runtime/design_table.h"
#include "sweep/config.h"

namespace heavekit::sweep {

struct HigherOrderPoint {
  design::HigherOrderFilter filter;  // at ωp = 1 rad/s (multiply its frequencies by ωp)
  double omega_c_ratio = 0.0;        // the spectral pole-zero start's ωc / ωp (the runtime's settling scale)
  double rms_over_amplitude = 0.0;   // √E / Ap
  double start_rms_over_amplitude = 0.0;  // the same for the pole-zero start
  int evaluations = 0;
};

// The nearest-point look-up's cost off the grid: E(nearest point's design)/E(optimized there) − 1.
struct HigherOrderLookupQuality {
  int samples = 0;
  double max_rel_excess = 0.0, median_rel_excess = 0.0;
  double worst_noise_number = 0.0, worst_drift_number = 0.0;
  int unstable = 0;
  // Where the filter is worth having: √E below 10 % of Ap (the table spans sea states no
  // filter serves with that IMU, where neighbouring optima are far apart).
  int useful_samples = 0;
  double useful_max_rel_excess = 0.0, useful_median_rel_excess = 0.0;
};

struct HigherOrderSweepResult {
  int order = 8;
  std::vector<double> noise_number, drift_number;  // the axes (log spaced; β = {0} without drift)
  std::vector<HigherOrderPoint> points;            // index i_noise · n_drift + i_drift
  HigherOrderLookupQuality lookup_quality;
};

std::vector<double> noise_number_axis(const SweepConfig& config);
std::vector<double> drift_number_axis(const SweepConfig& config);

// Throws std::invalid_argument when the configuration has no higher_order section, or a
// settling-time bound (a time in seconds breaks the scaling the table rests on).
HigherOrderSweepResult run_higher_order_sweep(const SweepConfig& config, int jobs,
                                              const std::function<void(std::size_t, std::size_t)>& progress = {});

// One point, as the sweep computes it (`warm` is its neighbour's filter, or null).
HigherOrderPoint higher_order_point(const SweepConfig& config, double noise_number, double drift_number,
                                    const design::HigherOrderFilter* warm);

// The table as the runtime reads it: one column per parameter (what the header holds).
struct HigherOrderColumns {
  int pole_pairs = 0;
  double drift_m2_s5 = 0.0;
  std::vector<double> noise_number, drift_number, single{0.0};
  std::vector<double> gain, omega_c_ratio;
  std::vector<double> pole_omega_ratio[runtime::max_pole_pairs], pole_zeta[runtime::max_pole_pairs];
  std::vector<double> zero_c_ratio[runtime::max_pole_pairs - 2], zero_d_ratio[runtime::max_pole_pairs - 2];
  runtime::HigherOrderTableView view() const;  // valid while this object lives
};
HigherOrderColumns columns_of(const HigherOrderSweepResult& result, double drift_m2_s5);

// A runtime higher-order design as the design side's filter.
design::HigherOrderFilter filter_of(const runtime::FilterDesign<double>& d);

// The filter the runtime's own lookup gives at (ν, β), at ωp = 1 rad/s.
design::HigherOrderFilter nearest_point_filter(const runtime::HigherOrderTableView& view, double noise_number,
                                              double drift_number, double& omega_c_ratio);

}  // namespace heavekit::sweep
