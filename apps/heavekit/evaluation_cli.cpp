#include "evaluation_cli.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "codegen/higher_order_writer.h"
#include "codegen/table_reader.h"
#include "commands.h"
#include "core/units.h"
#include "sea/spectra.h"
#include "io/atomic_file.h"
#include "limit/from_start.h"
#include "sim/offline.h"
#include "sim/realized_limit.h"
#include "sim/report.h"

namespace heavekit::cli {

PeakAndNoise resolve_peak_and_noise(const std::optional<double>& omega_p, const std::optional<double>& tp,
                                    const std::optional<double>& sigma2, const std::optional<double>& density,
                                    std::vector<double>& band) {
  if (!omega_p && !tp) throw std::invalid_argument("--omega-p or --tp is required");
  if (!sigma2 && !density) throw std::invalid_argument("--sigma2 or --noise-density is required");
  PeakAndNoise r;
  r.omega_p_rad_s = omega_p ? *omega_p : sea::omega_p_from_period(*tp);
  r.sigma2_m2_s3 = sigma2 ? *sigma2 : units::sigma2_from_density_ug_per_sqrt_hz(*density);
  if (band.empty()) {
    const limit::Band b = limit::default_band(r.omega_p_rad_s);
    band = {b.low_rad_s, b.high_rad_s};
  }
  return r;
}

CLI::Validator finite_in(double lo, double hi) {
  std::ostringstream range;
  range << "[" << lo << ", " << hi << "]";
  return CLI::Validator(
      [lo, hi, r = range.str()](std::string& text) -> std::string {
        try {
          std::size_t used = 0;
          const double x = std::stod(text, &used);
          if (used == text.size() && std::isfinite(x) && x >= lo && x <= hi) return {};
        } catch (const std::exception&) {
        }
        return "'" + text + "' is not a finite number in " + r;
      },
      "FLOAT in " + range.str());
}

void EvaluationCli::add_to(CLI::App& app, const std::string& series_flag) {
  app.add_option("--filters", filters, "comma-separated families: standard, lead-lag, zero-displacement, pole-zero, and each with spectral- (spectral-pole-zero: the variant for the spectrum-weighted error), higher-order, and observer (the Kalman observer of the measured spectrum)")
      ->capture_default_str();
  auto* fixed_flag = app.add_flag("--fixed", fixed, "fixed designs at the nominal sea state (no adaptation; the observer holds its default model there)");
  app.add_flag("--adaptive", "adapt the designs to the estimated sea state (the default)")->excludes(fixed_flag);
  app.add_option("--tables", tables, "table JSON written by `heavekit sweep`")->capture_default_str();
  app.add_option("--higher-order-tables", higher_order_tables, "the higher-order family's table JSON (`heavekit sweep-higher-order`)")
      ->capture_default_str();
  app.add_option("--estimator-window", estimator_window, "sea-state estimator window in samples at 4 Hz: 256, 512, 1024, 2048")
      ->capture_default_str();
  app.add_option("--settling-cycles", settling_cycles, "scoring starts this many 1/ωc after the filter's (re)start")
      ->check(finite_in(1, 100))
      ->capture_default_str();
  app.add_flag("--no-transient-correction", no_transient_correction,
               "run the filters without the runtime's power-on and bias-step corrections (for comparison)");
  app.add_flag("--no-change-following", no_change_following,
               "the sea-state estimator without its test of the newest half window for a changed sea (for comparison)");
  app.add_flag("--no-small-step-watch", no_small_step_watch,
               "the filter families without their innovation test for bias steps too small for the acceleration alone (for comparison)");
  app.add_flag("--sine-retune", sine_retune,
               "map a re-design's states for a sine at the peak frequency, not for the estimated sea (for comparison)");
  app.add_flag("--no-jump-retune", no_jump_retune,
               "the higher order warms a design up after a jump in the sea as well, instead of retuning to it (for comparison)");
  app.add_flag("--single-power-on-model", single_power_on_model,
               "the power-on estimate on the default sea's model alone, not on three and the nearest to the first estimate; "
               "the observer's first fit mapped from its own default model (for comparison)");
  app.add_option("--design-latency", design_latency_s,
                 "S: the observer's re-designs in the background, each taking over S seconds after it is asked for, "
                 "as on a controller whose worker takes that long (0-600 s; default: within the sample)")
      ->check(finite_in(0, 600));
  app.add_option("--delay", delays,
                 "D[,D2,...]: also each filter's delayed heave, estimating the heave D seconds ago (1-600 s; runtime/delayed_heave.h)")
      ->check(CLI::Validator([](std::string& text) { return text.empty() ? std::string("--delay is empty") : std::string(); },
                             "D[,D2,...]"));
  app.add_flag("--offline", offline,
               "also the offline smoother: the two-sided Wiener estimate from the whole record's own spectrum and σn² "
               "(sim/offline.h), scored, and its heave in the series");
  app.add_flag("--json", json, "print the report as JSON");
  app.add_option(series_flag, series_path, "write the time series (reference, each filter's heave, estimates, status) as CSV");
  app.add_option("--series-rate", series_rate_hz, "rows per second in the time-series CSV [Hz]")
      ->check(finite_in(0.01, 2000))
      ->capture_default_str();
}

std::vector<std::string> split_comma_list(const std::string& text, const std::string& option) {
  std::vector<std::string> items;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) items.push_back(item);
  if (items.empty()) throw std::invalid_argument(option + " is empty");
  return items;
}

sim::RunOptions EvaluationCli::run_options() const {
  sim::RunOptions o;
  o.families.clear();
  for (const std::string& name : split_comma_list(filters, "--filters")) {
    if (name == "observer") {
      if (o.observer) throw std::invalid_argument("--filters names 'observer' twice");
      o.observer = true;
      continue;
    }
    if (name == "higher-order") {
      if (o.higher_order) throw std::invalid_argument("--filters names 'higher-order' twice");
      o.higher_order = true;
      continue;
    }
    const bool spectral = name.rfind("spectral-", 0) == 0;
    const Family f = family_from_cli_name(spectral ? name.substr(9) : name);
    std::vector<Family>& list = spectral ? o.spectral_families : o.families;
    for (Family g : list)
      if (g == f) throw std::invalid_argument("--filters names '" + name + "' twice");
    list.push_back(f);
  }
  o.adaptive = !fixed;
  o.estimator_window = estimator_window;
  o.settling_cycles = settling_cycles;
  o.transient_correction = !no_transient_correction;
  o.follow_sea_changes = !no_change_following;
  o.small_step_watch = !no_small_step_watch;
  o.sea_retune_map = !sine_retune;
  o.jump_retune = !no_jump_retune;
  o.power_on_bank = !single_power_on_model;
  o.design_latency_s = design_latency_s;
  if (!delays.empty())
    for (const std::string& item : split_comma_list(delays, "--delay")) {
      std::size_t used = 0;
      double d = NAN;
      try {
        d = std::stod(item, &used);
      } catch (const std::exception&) {
      }
      if (used != item.size() || !(d >= 1.0 && d <= 600.0))
        throw std::invalid_argument("--delay: '" + item + "' is not a delay in [1, 600] s");
      o.delays_s.push_back(d);
    }
  return o;
}

namespace {

// What the limit's sensor model holds, in words, for the report.
std::string assumptions(const limit::LimitOptions& o) {
  std::ostringstream m;
  m << "the heave spectrum, σn² (quantization included where the sensor has it), an unknown constant bias, a bias walk of qb = "
    << o.bias_random_walk_m2_s5 << " (m/s²)²/s and a scale error of " << o.scale_error << " (its floor s·√m0)";
  return m.str();
}

}  // namespace

void add_causal_limit(nlohmann::json& report, limit::LimitOptions options, const std::string& sea) {
  // A check cheap enough for every run: the causal FIR at its first length only (limit/wiener.h).
  options.fir_check = true;
  options.fir_taps = options.fir_taps_max = 4000;
  const limit::LimitResult lim = limit::causal_limit(options);
  report["causal_limit"] = {{"causal_rms_m", lim.causal_rms_m},
                            {"noncausal_rms_m", lim.noncausal_rms_m},
                            {"sea", sea},
                            {"band_rad_s", {options.band_low_rad_s, options.band_high_rad_s}},
                            {"check", {{"status", limit::to_string(lim.check)}, {"reason", lim.check_reason}}},
                            {"fir_check", {{"rms_m", lim.fir.rms_m}, {"taps", lim.fir.taps}, {"rel_diff", lim.fir.rel_diff}}},
                            {"bias_random_walk_m2_s5", options.bias_random_walk_m2_s5},
                            {"scale_error", options.scale_error},
                            {"scale_floor_rms_m", lim.scale_floor_rms_m},
                            {"assumes", assumptions(options)}};
  if (lim.check == limit::CheckStatus::failed) {
    std::cerr << "heavekit: the causal limit failed its check (" << lim.check_reason << "); no multiples of it are reported\n";
    return;
  }
  for (auto& [name, f] : report["filters"].items()) {
    (void)name;
    if (!f["rms_m"].is_null()) f["rms_over_causal_limit"] = f["rms_m"].get<double>() / lim.causal_rms_m;
  }
  if (report.contains("offline_smoother") && report["offline_smoother"].value("rms_m", nlohmann::json()).is_number())
    report["offline_smoother"]["rms_over_noncausal_limit"] = report["offline_smoother"]["rms_m"].get<double>() / lim.noncausal_rms_m;
  // The delayed outputs against the delayed limit at their own D (the grid's, unchecked: the
  // causal check above vouches for the grid).
  std::vector<double> delays;
  for (auto& [name, f] : report["filters"].items()) {
    (void)name;
    if (f.contains("delayed"))
      for (const auto& d : f["delayed"])
        if (std::find(delays.begin(), delays.end(), d["delay_s"].get<double>()) == delays.end()) delays.push_back(d["delay_s"]);
  }
  report["causal_limit"]["delayed"] = nlohmann::json::array();
  for (double delay : delays) {
    options.fir_check = false;
    options.delay_s = delay;
    const double limit = limit::causal_limit(options).delayed_rms_m;
    report["causal_limit"]["delayed"].push_back({{"delay_s", delay}, {"rms_m", limit}});
    for (auto& [name, f] : report["filters"].items()) {
      (void)name;
      for (auto& d : f["delayed"])
        if (d["delay_s"].get<double>() == delay) {
          if (!d["rms_m"].is_null()) d["rms_over_delayed_limit"] = d["rms_m"].get<double>() / limit;
          if (d.contains("rms_fixed_window_m") && !d["rms_fixed_window_m"].is_null())
            d["fixed_window_over_delayed_limit"] = d["rms_fixed_window_m"].get<double>() / limit;
        }
    }
  }
}

namespace {
// add_causal_limit ran and its check did not fail: its multiples may be taken.
bool limit_holds(const nlohmann::json& report) {
  return report.contains("causal_limit") && report["causal_limit"]["check"].value("status", "") != "failed";
}
// A report's number, or null where there is none to give (JSON has no NaN).
nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
}  // namespace

void add_realized_limit(nlohmann::json& report, const limit::LimitOptions& options, const std::vector<double>& motion,
                        const std::vector<double>& heave, double rate, bool remove_reference_mean,
                        const sim::OfflineSmoother* offline) {
  if (!limit_holds(report) || !report.contains("fixed_window_s")) return;
  const double limit = report["causal_limit"]["causal_rms_m"].get<double>();
  const sim::RealizedLimit r =
      sim::realized_limit(options, motion, heave, rate, report["fixed_window_s"][0].get<double>(), report["fixed_window_s"][1].get<double>(),
                          sim::RealizedLimitOptions{}, remove_reference_mean);
  const auto number = finite_or_null;
  const double realized = r.realized_limit_m();
  report["causal_limit"]["realized"] = {
      {"rms_fixed_window_m", number(realized)},
      {"fir_rms_fixed_window_m", number(r.rms_m)},
      {"fir_expected_rms_m", r.expected_rms_m},
      {"fir_grid_limit_rms_m", r.limit_rms_m},
      {"realized_over_expected", number(r.rms_m / r.expected_rms_m)},
      {"scored_s", {r.begin_s, r.end_s}},
      {"fir_rate_hz", r.rate_hz},
      {"fir_taps", r.taps},
      {"method", "the limit's causal FIR Wiener filter (bias constrained) on block means of the record's acceleration, "
                 "scored against the true heave at the block centres, times the limit over the FIR's expected error "
                 "(sim/realized_limit.h)"}};
  if (offline && report.contains("fixed_window_vs_offline_smoother_s")) {
    const auto& w = report["fixed_window_vs_offline_smoother_s"];
    report["causal_limit"]["realized"]["fir_rms_fixed_window_vs_offline_smoother_m"] =
        number(sim::realized_rms_against(r, offline->heave_m, rate, w[0].get<double>(), w[1].get<double>()));
  }
  for (auto& [name, f] : report["filters"].items()) {
    (void)name;
    if (!f["rms_fixed_window_m"].is_number()) continue;
    f["fixed_window_over_causal_limit"] = f["rms_fixed_window_m"].get<double>() / limit;
    if (std::isfinite(realized) && realized > 0.0) f["fixed_window_over_realized_limit"] = f["rms_fixed_window_m"].get<double>() / realized;
  }
}

void add_power_on_optimum(nlohmann::json& report, const limit::LimitOptions& first_sea, double bias_prior, double duration_s) {
  if (!limit_holds(report)) return;
  const double span = std::min(300.0, std::max(10.0, std::floor(duration_s)));
  const limit::ExactFromStart e = limit::exact_error_from_start(first_sea, bias_prior, span);
  auto rms_first = [&](double seconds) {  // the per-second curve's mean square over [0, seconds)
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < e.t_s.size() && e.t_s[i] < seconds; ++i) sum += e.heave_rms_m[i] * e.heave_rms_m[i], ++n;
    return n ? std::sqrt(sum / static_cast<double>(n)) : NAN;
  };
  const double first60 = rms_first(60.0);
  report["causal_limit"]["from_power_on"] = {
      {"bias_prior_m_s2", bias_prior},
      {"rms_first_60s_m", first60},
      {"rms_first_300s_m", span >= 300.0 ? nlohmann::json(rms_first(300.0)) : nlohmann::json()},
      {"time_to_within_10pct_s", e.time_to_within_10pct_s},
      {"method", "the least-squares linear estimate from every sample since power-on, on the first sea's spectrum, the bias "
                 "unknown with the runtime's prior (limit/from_start.h); an expectation"}};
  for (auto& [name, f] : report["filters"].items()) {
    (void)name;
    for (auto& event : f["events"])
      if (event["kind"] == "power_on" && event["rms_first_60s_m"].is_number())
        event["rms_first_60s_over_optimum"] = event["rms_first_60s_m"].get<double>() / first60;
  }
}

sim::OfflineSmoother offline_heave(const std::vector<double>& motion, double rate, double sigma2, double omega_p,
                                   nlohmann::json& about) {
  const double peak = omega_p > 0.0 ? omega_p : sim::dominant_frequency(motion, rate, 0.15);
  sim::OfflineSmootherOptions o;
  o.sigma2 = sigma2;
  sim::OfflineSmoother smoother = sim::offline_smoother(motion, rate, peak, o);
  about = {{"method", "two-sided Wiener from the record's own periodogram and σn² (sim/offline.h)"},
           {"omega_p_rad_s", peak},
           {"band_low_rad_s", smoother.band_low_rad_s},
           {"smoothing_bins", smoother.smoothing_bins},
           {"valid_s", {double(smoother.valid_begin) / rate, double(smoother.valid_end) / rate}},
           {"sigma2_m2_s3", sigma2}};
  return smoother;
}

nlohmann::json evaluate(const EvaluationCli& cli, sim::RunOptions options, const std::vector<double>& accelerometer,
                        const std::vector<double>& reference, double rate, bool remove_reference_mean,
                        const std::vector<sim::Event>& events, const sim::OfflineSmoother* offline) {
  if (const std::string e = options.validate(); !e.empty()) throw std::invalid_argument(e);
  const codegen::LoadedDesignTables loaded =
      codegen::load_design_tables(cli.tables, options.higher_order ? cli.higher_order_tables : std::string());
  const codegen::LoadedTables& tables = loaded.tables;
  const std::optional<codegen::LoadedHigherOrder>& higher = loaded.higher_order;
  const std::vector<sim::FilterRun> runs = sim::run_filters(loaded.view(), accelerometer, rate, options);
  std::vector<sim::Score> scores;
  for (const auto& r : runs) scores.push_back(sim::score(r, reference, rate, remove_reference_mean));
  if (!cli.series_path.empty()) {
    const auto every = static_cast<std::size_t>(std::max(1.0, std::round(rate / cli.series_rate_hz)));
    io::write_file_atomically(cli.series_path, sim::time_series_csv(runs, reference, rate, every, cli.offline && offline ? &offline->heave_m : nullptr));
  }
  nlohmann::json report;
  report["filters"] = sim::filters_report(runs, scores);
  const sim::Window window = sim::fixed_window(events, static_cast<double>(accelerometer.size()) / rate);
  for (const auto& r : runs) {
    nlohmann::json& f = report["filters"][r.name()];
    const double fixed = sim::rms_over(r.heave_m, reference, rate, window, remove_reference_mean);
    f["rms_fixed_window_m"] = finite_or_null(fixed);
    const double within = sim::within_spec_share_over(r.heave_m, reference, rate, window, remove_reference_mean);
    f["within_spec_fixed_window_pct"] = finite_or_null(100.0 * within);
    f["events"] = nlohmann::json::array();
    const auto number = finite_or_null;
    for (const sim::EventScore& e : sim::score_events(r.heave_m, reference, rate, events, remove_reference_mean))
      f["events"].push_back({{"kind", e.event.kind},
                             {"t_s", e.event.t_s},
                             {"peak_error_m", number(e.peak_error_m)},
                             {"rms_first_60s_m", number(e.rms_first_60s_m)},
                             {"time_to_spec_s", number(e.time_to_spec_s)},
                             {"reference_rms_m", number(e.reference_rms_m)}});
  }
  for (const auto& r : runs) {
    nlohmann::json& f = report["filters"][r.name()];
    if (r.delayed.empty()) continue;
    f["delayed"] = nlohmann::json::array();
    auto number = [](bool ok, double x) { return ok ? finite_or_null(x) : nlohmann::json(); };
    for (const sim::DelayedRun& d : r.delayed) {
      const sim::DelayedScore s = sim::score_delayed(d, reference, rate, remove_reference_mean);
      const double fixed = sim::rms_over_produced(d.heave_m, reference, rate, window, remove_reference_mean);
      f["delayed"].push_back({{"delay_s", d.delay_s},
                              {"method", d.method},
                              {"rms_fixed_window_m", number(true, fixed)},
                              {"settling_time_s", number(s.settled, s.settling_time_s)},
                              {"rms_m", number(s.settled, s.rms_m)},
                              {"max_m", number(s.settled, s.max_m)},
                              {"within_delayed_spec_pct", number(s.settled, 100.0 * s.within_spec_share)},
                              {"delayed_spec_tolerance_m", number(s.settled, s.spec_tolerance_m)}});
    }
  }
  report["fixed_window_s"] = {window.begin_s, window.end_s};
  if (offline) {
    const std::vector<double>& heave = offline->heave_m;
    const std::size_t begin = offline->valid_begin, end = std::min({offline->valid_end, heave.size(), reference.size()});
    auto errors = [&](std::size_t from, std::size_t to) {  // against the reference, its mean over the window removed for a record
      return sim::error_stats(heave, reference, from, to, remove_reference_mean ? sim::reference_stats(reference, from, to).mean : 0.0, 0.0);
    };
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const auto settled = static_cast<std::size_t>(std::llround(scores[i].settling_time_s * rate));
      if (!scores[i].settled || std::max(settled, begin) >= end) continue;
      const double smoother = errors(std::max(settled, begin), end).rms_m;
      nlohmann::json& f = report["filters"][runs[i].name()];
      f["offline_smoother_rms_m"] = smoother;
      f["rms_pct_of_offline_smoother"] = 100.0 * scores[i].rms_m / smoother;
    }
    // Each filter against the smoother rather than the reference, over the fixed window's part
    // where the smoother is two-sided: a ranking free of where the reference and the sensor
    // disagree (on the flume records that disagreement is 4-10x any filter's error, and the
    // limit's own FIR scores no better against the camera than the filters do).
    const sim::Window two_sided{std::max(window.begin_s, double(begin) / rate), std::min(window.end_s, double(end) / rate)};
    if (two_sided.end_s > two_sided.begin_s) {
      report["fixed_window_vs_offline_smoother_s"] = {two_sided.begin_s, two_sided.end_s};
      for (const auto& r : runs)
        report["filters"][r.name()]["rms_fixed_window_vs_offline_smoother_m"] =
            finite_or_null(sim::rms_over(r.heave_m, heave, rate, two_sided, false));
    }
    if (cli.offline) {
      nlohmann::json& o = report["offline_smoother"];
      o["rms_m"] = o["max_m"] = nullptr;  // a record too short for the smoother's edge zones has no interior
      if (begin < end) {
        const sim::ErrorStats interior = errors(begin, end);
        o["rms_m"] = interior.rms_m, o["max_m"] = interior.max_m;
      }
      o["rms_whole_record_m"] = errors(0, std::min(heave.size(), reference.size())).rms_m;
      o["scored_s"] = {begin / rate, end / rate};
    }
  }
  report["run"] = {{"mode", options.adaptive ? "adaptive" : "fixed"},
                   {"design_sigma2_m2_s3", options.sigma2_m2_s3},
                   {"nominal_omega_p_rad_s", options.nominal_omega_p_rad_s},
                   {"nominal_amplitude_m", options.nominal_amplitude_m},
                   {"estimator_window_samples", options.estimator_window},
                   {"settling_cycles", options.settling_cycles},
                   {"transient_correction", options.transient_correction},
                   {"follow_sea_changes", options.follow_sea_changes},
                   {"small_step_watch", options.small_step_watch},
                   {"sea_retune_map", options.sea_retune_map},
                   {"jump_retune", options.jump_retune},
                   {"power_on_bank", options.power_on_bank},
                   {"design_latency_s", options.design_latency_s >= 0.0 ? nlohmann::json(options.design_latency_s) : nlohmann::json()},
                   {"sample_rate_hz", rate},
                   {"samples", accelerometer.size()},
                   {"tables", tables.generated}};
  if (higher) report["run"]["higher_order_tables"] = higher->generated;
  return report;
}

}  // namespace heavekit::cli
