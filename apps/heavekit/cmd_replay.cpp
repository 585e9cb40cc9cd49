// heavekit replay: the runtime's filters over recorded vertical acceleration, scored
// against a recorded reference heave, with the report of `simulate`.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.h"
#include "core/units.h"
#include "evaluation_cli.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "sim/offline.h"
#include "sim/noise_estimate.h"
#include "sim/record.h"
#include "sim/report.h"

namespace heavekit::cli {
namespace {

struct ReplayOptions {
  std::string csv, time_col, accel_cols, reference_col;
  bool gravity_included = false, gravity_removed = false;
  double time_scale = 1.0, length_scale = 1.0, reference_delay_s = 0.0;
  std::optional<double> sigma2, noise_density, omega_p, amplitude;
  bool no_limit = false;
  EvaluationCli evaluation;
};

}  // namespace

Command add_replay_command(CLI::App& root) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* app = root.add_subcommand(
      "replay", "Run the runtime's filters over recorded acceleration and score them against a recorded heave");
  app->add_option("--csv", o->csv, "the record: CSV with one header line")->required();
  app->add_option("--time-col", o->time_col, "time column [s]")->required();
  app->add_option("--accel-col", o->accel_cols, "vertical acceleration column(s) [m/s²], averaged when several")->required();
  app->add_option("--reference-col", o->reference_col, "reference heave column [m]")->required();
  auto* included = app->add_flag("--gravity-included", o->gravity_included, "the acceleration contains g (default: detected)");
  app->add_flag("--gravity-removed", o->gravity_removed, "the acceleration has g removed (default: detected)")->excludes(included);
  app->add_option("--time-scale", o->time_scale, "multiply time by this (Froude scale 1:λ: √λ)")
      ->check(finite_in(1e-3, 1e3))
      ->capture_default_str();
  app->add_option("--length-scale", o->length_scale, "multiply lengths by this (Froude: λ); acceleration × length/time²")
      ->check(finite_in(1e-3, 1e6))
      ->capture_default_str();
  app->add_option("--reference-delay", o->reference_delay_s, "the reference lags the accelerometer by this [s] (after scaling)")
      ->check(finite_in(0, 10))
      ->capture_default_str();
  app->add_option("--sigma2", o->sigma2, "accelerometer σn² the designs assume [(m/s²)²·s] (default: from the record)")
      ->check(finite_in(1e-12, 1));
  app->add_option("--noise-density", o->noise_density, "accelerometer noise density [µg/√Hz] instead of --sigma2")
      ->check(finite_in(1e-3, 1e5));
  app->add_option("--omega-p", o->omega_p, "nominal ωp [rad/s]: the fixed design's, the estimator's start (--fixed needs it)")
      ->check(finite_in(0.01, 10));
  app->add_option("--amplitude", o->amplitude, "nominal Ap [m] (--fixed needs it)")->check(finite_in(1e-4, 100));
  app->add_flag("--no-limit", o->no_limit, "skip the causal limit for the reference's spectrum and the scores against it");
  o->evaluation.estimator_window = 0;  // 0: chosen from the record's length
  o->evaluation.add_to(*app, "--series");
  app->get_option("--estimator-window")
      ->description("sea-state estimator window in samples at 4 Hz: 256, 512, 1024, 2048; 0: the longest the record holds three times");
  auto run = [o]() {
    if (o->sigma2 && o->noise_density) throw std::invalid_argument("give --sigma2 or --noise-density, not both");
    sim::RunOptions options = o->evaluation.run_options();
    if (options.adaptive == false && !(o->omega_p && o->amplitude))
      throw std::invalid_argument("--fixed needs --omega-p and --amplitude (the sea state to design for)");
    const std::vector<std::string> accel_columns = split_comma_list(o->accel_cols, "--accel-col");
    std::vector<std::string> names = accel_columns;
    names.insert(names.begin(), {o->time_col, o->reference_col});
    const auto columns = io::read_csv_columns(io::read_file(o->csv), o->csv, names);
    const double dt = sim::regular_time_step(columns[0], o->csv, o->time_col) * o->time_scale;
    const double rate = 1.0 / dt;
    const std::size_t n = columns[0].size();
    std::vector<double> accel(n, 0.0), reference(n);
    for (std::size_t c = 2; c < columns.size(); ++c)
      for (std::size_t k = 0; k < n; ++k) accel[k] += columns[c][k] / static_cast<double>(columns.size() - 2);
    double mean = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      accel[k] *= o->length_scale / (o->time_scale * o->time_scale);
      reference[k] = columns[1][k] * o->length_scale;
      mean += accel[k] / static_cast<double>(n);
    }
    bool has_gravity = o->gravity_included;
    std::string gravity = o->gravity_included ? "included (--gravity-included)" : "removed (--gravity-removed)";
    if (!o->gravity_included && !o->gravity_removed) {
      if (std::fabs(mean - units::standard_gravity_m_s2) < 1.0) has_gravity = true, gravity = "included (detected)";
      else if (std::fabs(mean) < 1.0) gravity = "removed (detected)";
      else
        throw std::invalid_argument("cannot tell whether the acceleration contains g: its mean is " + std::to_string(mean) +
                                    " m/s²; give --gravity-included or --gravity-removed");
    }
    if (!has_gravity)
      for (double& a : accel) a += units::standard_gravity_m_s2;
    const auto shift = static_cast<std::size_t>(std::llround(o->reference_delay_s * rate));
    if (shift >= n / 2) throw std::invalid_argument("--reference-delay " + std::to_string(o->reference_delay_s) + " s is too long for the record");
    accel.resize(n - shift);
    reference.erase(reference.begin(), reference.begin() + static_cast<std::ptrdiff_t>(shift));
    // Always estimated, so that a given σn² can be compared with the record's own floor.
    const sim::NoiseEstimate noise = sim::estimate_noise(accel, rate);
    options.sigma2_m2_s3 = o->sigma2          ? *o->sigma2
                           : o->noise_density ? units::sigma2_from_density_ug_per_sqrt_hz(*o->noise_density)
                                              : std::max(noise.sigma2_m2_s3, 1e-12);
    if (o->omega_p) options.nominal_omega_p_rad_s = *o->omega_p;
    if (o->amplitude) options.nominal_amplitude_m = *o->amplitude;
    const double duration = static_cast<double>(accel.size()) / rate;
    if (options.estimator_window == 0) {  // the longest window the record holds three times over
      options.estimator_window = 2048;
      while (options.estimator_window > 256 && 3.0 * options.estimator_window / 4.0 > duration) options.estimator_window /= 2;
    }
    std::vector<double> motion(accel.size());
    for (std::size_t k = 0; k < accel.size(); ++k) motion[k] = accel[k] - units::standard_gravity_m_s2;
    const double peak = o->omega_p ? *o->omega_p : sim::dominant_frequency(motion, rate, 0.15);
    // The yardstick: the offline smoother, the best the record's own spectrum allows with the future known.
    nlohmann::json smoother;
    const sim::OfflineSmoother offline = offline_heave(motion, rate, options.sigma2_m2_s3, peak, smoother);
    const std::vector<sim::Event> power_on{{"power_on", 0.0, 0.0, 0.0}};
    nlohmann::json report = evaluate(o->evaluation, options, accel, reference, rate, true, power_on, &offline);
    if (o->evaluation.offline) report["offline_smoother"]["design"] = smoother;
    if (!o->no_limit) {
      // The best causal linear estimator had it known the reference heave's spectrum (Welch)
      // and the σn² the designs assume: an optimistic limit (the sensor's other errors aside).
      const sim::RecordSpectrum spectrum = sim::welch_heave_spectrum(reference, rate);
      const limit::LimitOptions limit = sim::limit_options_from_reference(spectrum, options.sigma2_m2_s3);
      add_causal_limit(report, limit, "the reference heave's Welch spectrum");
      // What that optimum did on this record, against the reference: where the sensor and the
      // reference disagree, no estimator from the sensor gets nearer (sim/realized_limit.h).
      add_realized_limit(report, limit, motion, reference, rate, true, &offline);
    }
    report["record"] = {{"file", o->csv},
                        {"accel_columns", accel_columns},
                        {"reference_column", o->reference_col},
                        {"gravity", gravity},
                        {"time_scale", o->time_scale},
                        {"length_scale", o->length_scale},
                        {"reference_delay_s", o->reference_delay_s},
                        {"duration_s", duration},
                        {"dominant_omega_rad_s", peak},
                        {"offline_smoother", smoother},
                        {"sigma2_source", o->sigma2 ? "--sigma2" : o->noise_density ? "--noise-density" : "estimated from the record"},
                        {"noise_estimate",
                         {{"sigma2_m2_s3", noise.sigma2_m2_s3},
                          {"std_error_m2_s3", noise.std_error_m2_s3},
                          {"resolved", noise.resolved},
                          {"method", noise.method},
                          {"warning", noise.warning},
                          {"band_rad_s", {noise.band_low_rad_s, noise.band_high_rad_s}},
                          {"tail_exponent", noise.tail_exponent},
                          {"tail_share_at_top", noise.tail_share_at_top},
                          {"line_bins", noise.line_bins},
                          {"roll_off_rad_s", noise.roll_off_rad_s},
                          {"quantization_m_s2", noise.quantization_m_s2}}}};
    if (o->evaluation.json) {
      std::cout << report.dump(2) << "\n";
    } else {
      std::cout << "replay " << o->csv << ": " << duration << " s at " << rate << " Hz, gravity " << gravity << ", σn² "
                << options.sigma2_m2_s3 << " (" << report["record"]["sigma2_source"].get<std::string>() << ")\n"
                << "noise estimate: σn² " << noise.sigma2_m2_s3 << (noise.resolved ? " ± " : " (an upper bound; ± ")
                << noise.std_error_m2_s3 << (noise.resolved ? "" : ")") << ", " << noise.method << "\n";
      if (!noise.warning.empty()) std::cout << "noise estimate warning: " << noise.warning << "\n";
      std::cout << sim::report_text(report);
    }
    return 0;
  };
  return {app, run};
}

}  // namespace heavekit::cli
