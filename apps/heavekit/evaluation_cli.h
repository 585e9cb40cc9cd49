#pragma once
// What `simulate` and `replay` share: which filters run and how (adaptive or fixed, which
// tables, the estimator's window), the outputs, and the run-score-report step itself.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "limit/wiener.h"
#include "sim/evaluation.h"
#include "sim/events.h"
#include "sim/offline.h"

namespace heavekit::cli {

struct EvaluationCli {
  std::string filters = "standard,lead-lag,zero-displacement,pole-zero";
  bool fixed = false;
  std::string tables = "tables/heave_tables.json";
  std::string higher_order_tables = "tables/heave_higher_order.json";  // read when higher-order runs
  std::size_t estimator_window = 2048;
  double settling_cycles = 16.0;
  bool json = false;
  bool no_transient_correction = false;
  bool no_change_following = false;  // --no-change-following: the estimator's full windows only
  bool no_small_step_watch = false;  // --no-small-step-watch: the acceleration-alone bias-step detector only
  bool sine_retune = false;          // --sine-retune: re-designs map the states for a sine at ωp (DiscreteHeaveFilter::retune)
  bool no_jump_retune = false;       // --no-jump-retune: the higher order warms every jumped design up
  bool single_power_on_model = false;  // --single-power-on-model: the power-on estimate on the default sea alone
  std::string delays;       // --delay: comma-separated seconds, empty: none
  bool offline = false;     // --offline: score and write the offline smoother too
  std::string series_path;  // time series CSV, empty: none
  double series_rate_hz = 10.0;
  double design_latency_s = -1.0;  // --design-latency: the observer's re-designs in the background

  // series_flag: the option naming the time-series file ("--csv" in simulate).
  void add_to(CLI::App& app, const std::string& series_flag);
  // The run options with the parsed families; throws std::invalid_argument naming the option.
  sim::RunOptions run_options() const;
};

// Runs the filters over `accelerometer_m_s2` through the tables, scores each against
// `reference_m` (after its own settling, over the fixed window, and after each of `events`:
// sim/events.h), writes the series file if asked, and returns {"filters": ..., "run": ...}.
// A given `offline` smoother (sim/offline.h) is scored over each filter's window too (within
// its valid interior), and with --offline on its own (report["offline_smoother"]) and in the series.
nlohmann::json evaluate(const EvaluationCli& cli, sim::RunOptions options, const std::vector<double>& accelerometer_m_s2,
                        const std::vector<double>& reference_m, double sample_rate_hz, bool remove_reference_mean,
                        const std::vector<sim::Event>& events, const sim::OfflineSmoother* offline = nullptr);

// The offline smoother of a record (gravity removed), designed for its dominant frequency
// (or `omega_p_rad_s` when > 0) and the run's σn²; its settings in `about`.
sim::OfflineSmoother offline_heave(const std::vector<double>& motion_m_s2, double sample_rate_hz, double sigma2,
                                   double omega_p_rad_s, nlohmann::json& about);

// Adds report["causal_limit"] (limit/wiener.h for `options`, `sea` saying which sea) and
// each filter's rms_over_causal_limit; the delayed outputs' and the offline smoother's
// multiples of their limits.
void add_causal_limit(nlohmann::json& report, limit::LimitOptions options, const std::string& sea);

// After add_causal_limit, on a record whose true heave is known: report["causal_limit"]
// ["realized"], the limit's FIR run on the record over the fixed window (sim/realized_limit.h),
// and each filter's fixed_window_over_causal_limit and fixed_window_over_realized_limit.
// Nothing when the limit's check failed. With the offline smoother (evaluate's), the FIR is
// also scored against it over fixed_window_vs_offline_smoother_s, as the filters are there.
void add_realized_limit(nlohmann::json& report, const limit::LimitOptions& options, const std::vector<double>& motion_m_s2,
                        const std::vector<double>& heave_m, double sample_rate_hz, bool remove_reference_mean = false,
                        const sim::OfflineSmoother* offline = nullptr);

// report["causal_limit"]["from_power_on"]: the exact optimum from power-on for `first_sea`
// (limit/from_start.h), the turn-on bias unknown with 1σ `bias_prior_m_s2` (the runtime's
// own prior), its RMS over the first 60 and 300 s; and each filter's power-on event its
// rms_first_60s_over_optimum. An expectation, as the limit is.
void add_power_on_optimum(nlohmann::json& report, const limit::LimitOptions& first_sea, double bias_prior_m_s2, double duration_s);

// "a,b,c" -> {"a", "b", "c"}; throws std::invalid_argument naming `option` when empty.
std::vector<std::string> split_comma_list(const std::string& text, const std::string& option);

// A CLI11 check: a finite number within [lo, hi].
CLI::Validator finite_in(double lo, double hi);

// `limit` and `observe`: --omega-p|--tp and --sigma2|--noise-density resolved (one of each
// required), and an empty --band filled with the default band for the peak.
struct PeakAndNoise {
  double omega_p_rad_s = 0.0, sigma2_m2_s3 = 0.0;
};
PeakAndNoise resolve_peak_and_noise(const std::optional<double>& omega_p, const std::optional<double>& tp,
                                    const std::optional<double>& sigma2, const std::optional<double>& density,
                                    std::vector<double>& band);

}  // namespace heavekit::cli
