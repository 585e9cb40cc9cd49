// heavekit simulate: a synthetic sea, vessel and IMU (src/sim), and the runtime's adaptive
// filters run over it through the generated tables; the report has the form of Table 1.
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.h"
#include "core/units.h"
#include "evaluation_cli.h"
#include "heavekit/runtime/transient_correction.h"
#include "limit/wiener.h"
#include "sim/events.h"
#include "sim/report.h"
#include "sim/scenario.h"

namespace heavekit::cli {
namespace {

struct SimulateOptions {
  std::string scenario = "paper-table1";
  bool list = false, no_limit = false;
  std::optional<double> hs, tp, omega_p, gamma, swell_hs, swell_tp, swell_gamma;
  std::string vessel;
  std::optional<double> vessel_period, vessel_damping;
  std::optional<double> duration, rate;
  std::optional<std::uint64_t> seed;
  std::optional<double> noise_density, sigma2, noise_per_sample, bias, bias_walk, scale_error, quantization;
  std::optional<double> change_hs, change_tp, change_start, change_duration;
  std::optional<double> design_sigma2;
  std::optional<std::string> bias_steps;
  EvaluationCli evaluation;
};

// "T:B[,T:B…]" (seconds : m/s²) -> steps; throws naming the option and the bad item.
std::vector<sim::BiasStep> parse_bias_steps(const std::string& text) {
  std::vector<sim::BiasStep> steps;
  for (const std::string& item : split_comma_list(text, "--bias-steps")) {
    const auto colon = item.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      std::size_t used_t = 0, used_b = 0;
      const std::string t = item.substr(0, colon), b = item.substr(colon + 1);
      sim::BiasStep step{std::stod(t, &used_t), std::stod(b, &used_b)};
      if (used_t != t.size() || used_b != b.size()) throw std::invalid_argument("trailing characters");
      steps.push_back(step);
    } catch (const std::exception&) {
      throw std::invalid_argument("--bias-steps: '" + item + "' is not T:B (seconds : m/s², e.g. 1300:0.1)");
    }
  }
  return steps;
}

template <class T>
void set_if(const std::optional<T>& value, T& field) {
  if (value) field = *value;
}

sim::Scenario build(const SimulateOptions& o) {
  sim::Scenario s = sim::scenario(o.scenario);
  if (o.tp && o.omega_p) throw std::invalid_argument("give --tp or --omega-p, not both");
  set_if(o.hs, s.sea.systems[0].hs_m);
  if (o.tp) s.sea.systems[0].omega_p_rad_s = sea::omega_p_from_period(*o.tp);
  set_if(o.omega_p, s.sea.systems[0].omega_p_rad_s);
  set_if(o.gamma, s.sea.systems[0].gamma);
  set_if(o.swell_hs, s.sea.systems[1].hs_m);
  if (o.swell_tp) s.sea.systems[1].omega_p_rad_s = sea::omega_p_from_period(*o.swell_tp);
  set_if(o.swell_gamma, s.sea.systems[1].gamma);
  if (!o.vessel.empty()) s.vessel.enabled = o.vessel == "rao";
  set_if(o.vessel_period, s.vessel.natural_period_s);
  set_if(o.vessel_damping, s.vessel.damping_ratio);
  set_if(o.duration, s.duration_s);
  set_if(o.rate, s.sample_rate_hz);
  set_if(o.seed, s.seed);
  if (int(bool(o.noise_density)) + int(bool(o.sigma2)) + int(bool(o.noise_per_sample)) > 1)
    throw std::invalid_argument("give one of --noise-density, --sigma2, --noise-per-sample");
  if (o.noise_density) s.imu.sigma2_m2_s3 = units::sigma2_from_density_ug_per_sqrt_hz(*o.noise_density);
  set_if(o.sigma2, s.imu.sigma2_m2_s3);
  if (o.noise_per_sample) s.imu.sigma2_m2_s3 = units::sigma2_from_per_sample_variance(*o.noise_per_sample, s.sample_rate_hz);
  set_if(o.bias, s.imu.bias_m_s2);
  set_if(o.bias_walk, s.imu.bias_random_walk_m2_s5);
  set_if(o.scale_error, s.imu.scale_error);
  set_if(o.quantization, s.imu.quantization_m_s2);
  if (o.bias_steps) s.imu.bias_steps = parse_bias_steps(*o.bias_steps);
  if (o.change_hs || o.change_tp || o.change_start || o.change_duration) {
    if (s.changes.empty()) s.changes.push_back(sim::SeaStateChange{s.sea, s.duration_s / 2.0, 300.0});
    sim::SeaStateChange& change = s.changes.front();  // the options set the (first) change
    set_if(o.change_hs, change.to.systems[0].hs_m);
    if (o.change_tp) change.to.systems[0].omega_p_rad_s = sea::omega_p_from_period(*o.change_tp);
    set_if(o.change_start, change.start_s);
    set_if(o.change_duration, change.duration_s);
  }
  if (const std::string e = s.validate(); !e.empty()) throw std::invalid_argument(e);
  return s;
}

}  // namespace

Command add_simulate_command(CLI::App& root) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* app = root.add_subcommand(
      "simulate", "Run the runtime's adaptive filters on a simulated sea, vessel and IMU; report errors as in Table 1");
  app->add_option("--scenario", o->scenario, "named scenario to start from (--list-scenarios); options below override it")
      ->capture_default_str();
  app->add_flag("--list-scenarios", o->list, "print the named scenarios and exit");
  app->add_flag("--no-limit", o->no_limit, "skip the causal limit (about 0.5 s) and the scores against it");
  app->add_option("--hs", o->hs, "significant wave height of the (first) wave system [m]")->check(finite_in(0, 30));
  app->add_option("--tp", o->tp, "peak period [s]")->check(finite_in(1.3, 40));
  app->add_option("--omega-p", o->omega_p, "peak frequency [rad/s]")->check(finite_in(0.15, 5));
  app->add_option("--gamma", o->gamma, "JONSWAP peak enhancement (1: Pierson-Moskowitz)")->check(finite_in(1, 10));
  app->add_option("--swell-hs", o->swell_hs, "a second wave system's Hs [m] (0: none)")->check(finite_in(0, 30));
  app->add_option("--swell-tp", o->swell_tp, "the second system's peak period [s]")->check(finite_in(1.3, 40));
  app->add_option("--swell-gamma", o->swell_gamma, "the second system's peak enhancement")->check(finite_in(1, 10));
  app->add_option("--vessel", o->vessel, "heave response: rao (second order) or none (heave = wave)")
      ->check(CLI::IsMember({"rao", "none"}));
  app->add_option("--vessel-period", o->vessel_period, "the RAO's natural heave period [s]")->check(finite_in(1, 60));
  app->add_option("--vessel-damping", o->vessel_damping, "the RAO's damping ratio")->check(finite_in(0.01, 2));
  app->add_option("--duration", o->duration, "record length [s]")->check(finite_in(60, 86400));
  app->add_option("--rate", o->rate, "IMU sample rate [Hz]")->check(finite_in(5, 2000));
  app->add_option("--seed", o->seed, "random seed of the sea and the IMU")->check(CLI::NonNegativeNumber);
  app->add_option("--noise-density", o->noise_density, "IMU white noise, data-sheet density [µg/√Hz]")->check(finite_in(0, 1e5));
  app->add_option("--sigma2", o->sigma2, "IMU white noise σn² [(m/s²)²·s], Snn(ω) = σn²")->check(finite_in(0, 1));
  app->add_option("--noise-per-sample", o->noise_per_sample, "IMU white noise as per-sample variance [(m/s²)²]")
      ->check(finite_in(0, 100));
  app->add_option("--bias", o->bias, "turn-on bias [m/s²]")->check(finite_in(-5, 5));
  app->add_option("--bias-walk", o->bias_walk, "bias random walk intensity q_b [(m/s²)²/s]")->check(finite_in(0, 1));
  app->add_option("--bias-steps", o->bias_steps, "bias steps T:B[,T:B...] (seconds : m/s²), in time order");
  app->add_option("--scale-error", o->scale_error, "scale factor error ε of eq. (1)")->check(finite_in(-0.5, 0.5));
  app->add_option("--quantization", o->quantization, "quantization step [m/s²] (0: none)")->check(finite_in(0, 0.99));
  app->add_option("--change-hs", o->change_hs, "Hs the sea changes to [m]")->check(finite_in(0, 30));
  app->add_option("--change-tp", o->change_tp, "Tp the sea changes to [s]")->check(finite_in(1.3, 40));
  app->add_option("--change-start", o->change_start, "when the change starts [s]")->check(finite_in(0, 86400));
  app->add_option("--change-duration", o->change_duration, "how long the change takes [s] (a step: a short one)")
      ->check(finite_in(1, 86400));
  app->add_option("--design-sigma2", o->design_sigma2, "σn² the designs assume [(m/s²)²·s] (default: the IMU's)")
      ->check(finite_in(1e-12, 1));
  o->evaluation.add_to(*app, "--csv");
  auto run = [o]() {
    if (o->list) {
      for (const auto& name : sim::scenario_names()) std::cout << name << ": " << sim::scenario(name).description << "\n";
      return 0;
    }
    const sim::Scenario s = build(*o);
    sim::RunOptions options = o->evaluation.run_options();
    options.sigma2_m2_s3 = o->design_sigma2 ? *o->design_sigma2 : std::max(s.imu.sigma2_m2_s3, 1e-12);
    options.bias_walk_m2_s5 = s.imu.bias_random_walk_m2_s5;  // the observer models the sensor's walk
    if (options.adaptive == false) {  // fixed designs for the true heave sea state; adaptive ones start from the defaults
      const sim::HeaveTruth truth = sim::heave_truth(s.sea, s.vessel, s.band_low_rad_s(), s.band_high_rad_s());
      options.nominal_omega_p_rad_s = truth.omega_p_rad_s;
      options.nominal_amplitude_m = std::max(truth.amplitude_m, 0.01);
    }
    const auto start = std::chrono::steady_clock::now();
    const sim::Trial trial = sim::run_trial(s);
    const auto synthesized = std::chrono::steady_clock::now();
    std::vector<double> motion(trial.accelerometer_m_s2.size());  // gravity removed: the smoother's and the limits' input
    for (std::size_t k = 0; k < motion.size(); ++k) motion[k] = trial.accelerometer_m_s2[k] - options.gravity_m_s2;
    nlohmann::json smoother;
    std::optional<sim::OfflineSmoother> offline;
    if (o->evaluation.offline) offline = offline_heave(motion, s.sample_rate_hz, options.sigma2_m2_s3, 0.0, smoother);
    nlohmann::json report = evaluate(o->evaluation, options, trial.accelerometer_m_s2, trial.truth.heave_m, s.sample_rate_hz,
                                     false, sim::events_of(s), offline ? &*offline : nullptr);
    if (o->evaluation.offline) report["offline_smoother"]["design"] = smoother;
    const auto done = std::chrono::steady_clock::now();
    const double synthesis_s = std::chrono::duration<double>(synthesized - start).count();
    const double filters_s = std::chrono::duration<double>(done - synthesized).count();
    report["scenario"] = sim::scenario_json(s);
    report["truth"] = report["scenario"]["truth"];
    const double hs = report["truth"]["heave_hs_m"].get<double>();
    for (auto& [name, f] : report["filters"].items()) {
      (void)name;
      for (const char* key : {"rms_m", "max_m", "rms_from_start_m", "max_from_start_m"})
        if (!f[key].is_null()) f[std::string(key).substr(0, std::string(key).size() - 2) + "_pct_of_hs"] = 100.0 * f[key].get<double>() / hs;
    }
    if (s.name == "paper-table1") report["paper_table1"] = sim::paper_table1();
    if (!o->no_limit) {
      // Scores against the best causal linear estimator for this sea and sensor (limit/wiener.h).
      const limit::LimitOptions limit = sim::limit_options(s);
      add_causal_limit(report, limit, s.changes.empty() ? "the scenario's sea" : "the sea after the last change");
      // And what the optimum did on these waves: the limit's FIR on this record.
      add_realized_limit(report, limit, motion, trial.truth.heave_m, s.sample_rate_hz, false, offline ? &*offline : nullptr);
      sim::Scenario first_sea = s;  // power-on meets the sea before any change
      first_sea.changes.clear();
      add_power_on_optimum(report, sim::limit_options(first_sea), double(runtime::TransientOptions<double>{}.bias_prior_m_s2), s.duration_s);
    }
    report["run"]["synthesis_s"] = synthesis_s;
    report["run"]["filters_s"] = filters_s;
    report["run"]["simulated_seconds_per_second"] = s.duration_s / (synthesis_s + filters_s);
    if (o->evaluation.json) {
      std::cout << report.dump(2) << "\n";
    } else {
      std::cout << "scenario " << s.name << ": " << s.description << "\n" << sim::report_text(report);
      std::cout << "simulated " << s.duration_s << " s at " << s.sample_rate_hz << " Hz in " << synthesis_s + filters_s
                << " s (" << report["run"]["simulated_seconds_per_second"].get<double>() << " simulated s/s)\n";
    }
    return 0;
  };
  return {app, run};
}

}  // namespace heavekit::cli
