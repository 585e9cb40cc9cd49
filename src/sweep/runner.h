#pragma once
// Runs the sweep: every grid point's four designs, in parallel, deterministically.
//
// Work is split in lines: a line is every ωp for one (Ap, σn²), solved in ascending ωp
// with each point warm-started from its neighbour (smooth tables). Threads take whole
// lines, so the result does not depend on the number of threads; shard K of N takes the
// lines with index ≡ K−1 (mod N), so N independent jobs together compute the same points.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "design/point_design.h"
#include "sweep/config.h"

namespace heavekit::sweep {

struct RunOptions {
  int jobs = 1;
  int shard_index = 1;  // 1-based
  int shard_count = 1;
  bool cross_check_ipopt = false;
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct PointRecord {
  bool computed = false;
  design::PointDesign design;
  std::optional<double> ipopt_rel_diff;  // (J_ipopt − J_nlopt)/J_nlopt
  std::string ipopt_status;
};

struct SweepResult {
  std::vector<PointRecord> points;  // grid order: (i_ωp · n_A + i_A) · n_σ + i_σ
};

std::size_t point_index(const SweepConfig& c, int i_omega_p, int i_amplitude, int i_sigma2);
SweepResult run_sweep(const SweepConfig& config, const RunOptions& options);

// Rebuilds a grid point from the optimizer's variables and solver statistics (what a shard
// stores): the same code path as a direct run, so merged files are byte-identical.
// `evaluated_pole_zero`, when given, is that design already evaluated by the solve.
// `spectral_solve`, when given, holds the spectral pole-zero variables (spectral_cost.h).
design::PointDesign rebuild_point(const SweepConfig& config, const design::SeaState& sea,
                                  const design::SolveReport& solve,
                                  const design::Design* evaluated_pole_zero = nullptr,
                                  const design::SolveReport* spectral_solve = nullptr);

struct InterpolationQuality {
  int samples = 0;
  double max_rel_excess = 0.0;     // max over samples of J(interpolated)/J(direct) − 1
  double median_rel_excess = 0.0;
  int unstable = 0;                // interpolated designs that were not stable
  int within_one_percent = 0;
  std::map<std::string, double> worst_at;
  // The same over the useful region only: sea states where the direct design beats
  // outputting zero (J < Ap²/2). Outside it the tables cover sea states no linear heave
  // filter can serve with that IMU, and neighbouring optima there are far apart.
  int useful_samples = 0;
  int useful_within_one_percent = 0;
  double useful_max_rel_excess = 0.0;
};
// At off-grid sea states (Halton points in the axes' log coordinates): J of the pole-zero
// parameters interpolated by the runtime's own code, against a direct optimization there.
InterpolationQuality interpolation_quality(const SweepConfig& config, const SweepResult& result);

struct SweepSummary {
  std::size_t points = 0;
  bool all_stable = true, all_admissible = true, all_solver_ok = true;
  int pole_zero_worse_than_standard = 0;     // should be 0: H is a special case of Hpz
  int pole_zero_worse_than_lead_lag = 0;     // among points where the lead-lag design is admissible
  int lead_lag_admissible = 0;
  double max_variance_check_rel_diff = 0.0;  // Åström against Lyapunov, all designs
  double median_evaluations = 0.0;
  double median_J_ratio_pole_zero_to_standard = 0.0;
  std::optional<double> max_ipopt_rel_diff;
};
SweepSummary summarize(const SweepResult& result);

}  // namespace heavekit::sweep
