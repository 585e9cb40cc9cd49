// heavekit observe: the observer family (runtime/heave_observer.h) for a given sea: the
// runtime's own fit of its spectrum, the Kalman design, and the filter's error on that
// sea beside the causal limit; with --peak-error/--variance-scale, what a model error costs
// (limit/observer_check.h).
#include <complex>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "core/units.h"
#include "evaluation_cli.h"
#include "limit/observer_check.h"
#include "limit/wiener.h"
#include "sea/spectra.h"

namespace heavekit::cli {

Command add_observe_command(CLI::App& root) {
  struct Options {
    double hs = 0.0, gamma = 3.3, rate = 100.0, bias_walk = 1e-10, peak_error = 0.0, variance_scale = 1.0;
    std::optional<double> omega_p, tp, sigma2, density;
    std::vector<double> band;
    bool json = false, response = false;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app = root.add_subcommand("observe", "The observer family for a sea: its fitted model, its Kalman gain, and its error against the causal limit");
  app->add_option("--hs", o->hs, "significant wave height Hs [m]")->required()->check(finite_in(0.001, 30));
  auto* wp = app->add_option("--omega-p", o->omega_p, "peak frequency ωp [rad/s]")->check(finite_in(0.05, 10));
  app->add_option("--tp", o->tp, "peak period [s]")->check(finite_in(0.6, 120))->excludes(wp);
  app->add_option("--gamma", o->gamma, "JONSWAP peak enhancement (1: Pierson-Moskowitz)")->capture_default_str()->check(finite_in(1, 10));
  app->add_option("--band", o->band, "LO,HI: the sea's energy band [rad/s], zero outside (default: as `limit`)")->delimiter(',')->expected(2);
  auto* s2 = app->add_option("--sigma2", o->sigma2, "white noise σn² [(m/s²)²·s], Snn(ω) = σn²")->check(finite_in(1e-14, 10));
  app->add_option("--noise-density", o->density, "white noise as a data-sheet density [µg/√Hz]")->check(finite_in(1e-6, 1e5))->excludes(s2);
  app->add_option("--rate", o->rate, "the filter's sample rate [Hz]")->capture_default_str()->check(finite_in(4, 2000));
  app->add_option("--model-bias-walk", o->bias_walk, "the model's bias walk qb [(m/s²)²/s] (the runtime's floor)")->capture_default_str()->check(finite_in(1e-14, 1e-3));
  app->add_option("--peak-error", o->peak_error, "design for a peak this far off, relative (0.1: 10 % high)")->capture_default_str()->check(finite_in(-0.5, 1.0));
  app->add_option("--variance-scale", o->variance_scale, "design for the sea's variance times this")->capture_default_str()->check(finite_in(0.01, 100));
  app->add_flag("--json", o->json, "print JSON");
  app->add_flag("--response", o->response,
                "with --json: the steady filter's response, acceleration to heave, at 300 log-spaced ω in 0.01-10 rad/s");
  app->add_option("--out", o->out, "write to this file (atomically) instead of stdout");
  auto run = [o]() {
    const PeakAndNoise sea_noise = resolve_peak_and_noise(o->omega_p, o->tp, o->sigma2, o->density, o->band);
    const double omega_p = sea_noise.omega_p_rad_s, sigma2 = sea_noise.sigma2_m2_s3;
    limit::ObserverCheckOptions c;
    const double hs = o->hs, gamma = o->gamma;
    c.heave_density = [hs, omega_p, gamma](double w) { return sea::jonswap(w, hs, omega_p, gamma); };
    c.omega_p_rad_s = omega_p;
    c.band_low_rad_s = o->band[0], c.band_high_rad_s = o->band[1];
    c.sigma2 = sigma2;
    c.sample_rate_hz = o->rate;
    c.bias_walk_m2_s5 = o->bias_walk;
    c.peak_scale = 1.0 + o->peak_error;
    c.variance_scale = o->variance_scale;
    const limit::ObserverCheck r = limit::check_observer(c);
    nlohmann::json pairs = nlohmann::json::array();
    for (int k = 0; k < runtime::SeaModel::pairs; ++k) pairs.push_back({{"omega_rad_s", r.model.omega(k)}, {"zeta", r.model.zeta(k)}});
    std::vector<double> gain;
    double feedthrough = 0.0;  // Cp K: heave per m/s² of a new sample, at once; the gain at high frequency
    for (std::size_t i = 0; i < runtime::ObserverDesign::states; ++i) gain.push_back(r.design.K(i, 0)), feedthrough += r.design.Cp(0, i) * r.design.K(i, 0);
    nlohmann::json j{
        {"sea", {{"hs_m", hs}, {"omega_p_rad_s", omega_p}, {"gamma", gamma}, {"band_rad_s", o->band}, {"sigma2_m2_s3", sigma2}}},
        {"model", {{"form", "K s^4 (s^2 + 2 zeta_z omega_z s + omega_z^2) / prod_5 (s^2 + 2 zeta_k omega_k s + omega_k^2) * Butterworth(omega_L)"},
                   {"gain", std::exp(r.model.log_gain)},
                   {"pairs", pairs},
                   {"zero", {{"omega_rad_s", std::exp(r.model.log_omega_zero)}, {"zeta", std::exp(r.model.log_zeta_zero)}}},
                   {"lowpass_rad_s", r.model.omega_lowpass},
                   {"fit_rms_log_error", r.fit_rms_log_error},
                   {"peak_error", o->peak_error},
                   {"variance_scale", o->variance_scale}}},
        {"kalman", {{"rate_hz", o->rate}, {"gain", gain}, {"riccati_iterations", r.design.riccati_iterations},
                    {"direct_feedthrough_m_per_m_s2", feedthrough}, {"model_bias_walk_m2_s5", o->bias_walk}}},
        {"own_rms_m", r.own_rms_m},
        {"rms_m", r.actual_rms_m},
        {"missed_sea_rms_m", r.missed_sea_rms_m},
        {"passed_noise_rms_m", r.passed_noise_rms_m},
        {"causal_limit_rms_m", r.limit_rms_m},
        {"rms_over_causal_limit", r.actual_rms_m / r.limit_rms_m}};
    if (o->response) {  // as `response` gives it: magnitude, unwrapped phase, e = |1 − (iω)² G|
      nlohmann::json& f = j["response"];
      double previous = 0.0, turns = 0.0;
      const std::vector<double> omega = log_spaced(0.01, 10.0, 300);
      for (std::size_t i = 0; i < omega.size(); ++i) {
        const double w = omega[i];
        const std::complex<double> g = limit::observer_response(r.design, w, 1.0 / o->rate);
        double phase = std::arg(g) * 180.0 / M_PI;
        if (i > 0) turns += std::round((previous - phase) / 360.0);
        previous = phase;
        f["omega_rad_s"].push_back(w);
        f["magnitude_db"].push_back(20.0 * std::log10(std::abs(g)));
        f["phase_deg"].push_back(phase + 360.0 * turns);
        f["rel_error"].push_back(std::abs(1.0 + w * w * g));
      }
    }
    std::ostringstream text;
    text << std::setprecision(4) << "sea: JONSWAP Hs " << hs << " m, ωp " << omega_p << " rad/s, γ " << gamma << ", band " << o->band[0] << "-"
         << o->band[1] << " rad/s; σn² " << sigma2 << " (m/s²)²·s\n"
         << "model (the runtime's fit, RMS log error " << r.fit_rms_log_error << "):";
    if (o->peak_error != 0.0 || o->variance_scale != 1.0)
      text << " its peak moved by " << 100.0 * o->peak_error << " %, its variance × " << o->variance_scale << ",";
    text << "\n";
    for (int k = 0; k < runtime::SeaModel::pairs; ++k) text << "  pair " << k + 1 << ": ω " << r.model.omega(k) << " rad/s, ζ " << r.model.zeta(k) << "\n";
    text << "  zero pair: ω " << std::exp(r.model.log_omega_zero) << " rad/s, ζ " << std::exp(r.model.log_zeta_zero) << "; low-pass "
         << r.model.omega_lowpass << " rad/s\n"
         << "Kalman gain at " << o->rate << " Hz (" << r.design.riccati_iterations << " doubling steps):";
    for (double g : gain) text << " " << g;
    text << "\ndirect feedthrough Cp K " << feedthrough << " m per m/s² (the heave's gain at high frequency)";
    text << "\nits own 1σ           " << r.own_rms_m << " m\n"
         << "its error on the sea " << r.actual_rms_m << " m (sea missed " << r.missed_sea_rms_m << ", noise passed " << r.passed_noise_rms_m << ")\n"
         << "causal limit         " << r.limit_rms_m << " m: the observer at " << r.actual_rms_m / r.limit_rms_m << "×\n";
    emit(o->json ? j.dump(2) + "\n" : text.str(), o->out);
    return 0;
  };
  return {app, run};
}

}  // namespace heavekit::cli
