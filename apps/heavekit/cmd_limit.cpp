// heavekit limit: the RMS error of the best causal linear heave estimator for a sea and a
// sensor (limit/wiener.h), the delayed and non-causal bounds, and an independent FIR check.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "core/units.h"
#include "evaluation_cli.h"
#include "limit/from_start.h"
#include "limit/wiener.h"
#include "sea/spectra.h"

namespace heavekit::cli {

Command add_limit_command(CLI::App& root) {
  struct Options {
    double hs = 0.0, gamma = 3.3, delay = 0.0, bias_walk = 0.0, scale_error = 0.0;
    std::optional<double> omega_p, tp, sigma2, density;
    std::vector<double> band;
    std::string spectrum = "jonswap", bias = "constant", out;
    int taps = 8000;
    double fir_rate = 16.0, edge_taper = 0.01;
    bool no_check = false, json = false, from_start = false;
    double bias_prior = 0.03, from_start_duration = 600.0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app = root.add_subcommand("limit", "The best causal linear estimator's RMS error for a sea and a sensor (Wiener-Kolmogorov)");
  app->add_option("--hs", o->hs, "significant wave height Hs [m]")->required()->check(finite_in(0.001, 30));
  auto* wp = app->add_option("--omega-p", o->omega_p, "peak frequency ωp [rad/s]")->check(finite_in(0.05, 10));
  app->add_option("--tp", o->tp, "peak period [s]")->check(finite_in(0.6, 120))->excludes(wp);
  app->add_option("--gamma", o->gamma, "JONSWAP peak enhancement (1: Pierson-Moskowitz)")->capture_default_str()->check(finite_in(1, 10));
  app->add_option("--spectrum", o->spectrum, "jonswap | pm (Pierson-Moskowitz, γ = 1)")->capture_default_str()->check(CLI::IsMember({"jonswap", "pm"}));
  app->add_option("--band", o->band, "LO,HI: the sea's energy band [rad/s], zero outside (default: 0.2-3 widened to 0.35-4.8 ωp)")
      ->delimiter(',')
      ->expected(2);
  auto* s2 = app->add_option("--sigma2", o->sigma2, "white noise σn² [(m/s²)²·s], Snn(ω) = σn²")->check(finite_in(1e-14, 10));
  app->add_option("--noise-density", o->density, "white noise as a data-sheet density [µg/√Hz]")->check(finite_in(1e-6, 1e5))->excludes(s2);
  app->add_option("--bias", o->bias, "none | constant | ramp: the bias the estimator must reject")->capture_default_str()->check(CLI::IsMember({"none", "constant", "ramp"}));
  app->add_option("--bias-walk", o->bias_walk, "the bias's random walk qb [(m/s²)²/s] (15 µg at 100 s: 6.5e-10; core/units.h)")
      ->capture_default_str()->check(finite_in(0, 1e-3));
  app->add_option("--scale-error", o->scale_error, "the scale-factor error s (1e-3: 0.1 %); its floor s·√m0 is in every bound")
      ->capture_default_str()->check(finite_in(0, 0.1));
  app->add_option("--delay", o->delay, "also the error of estimating p(t − D) [s]")->capture_default_str()->check(finite_in(0, 600));
  app->add_option("--fir-taps", o->taps, "first length of the FIR Wiener check (lengthened to 4x while over 5 % above)")->capture_default_str()->check(CLI::Range(16, 20000));
  app->add_option("--fir-rate", o->fir_rate, "sample rate of the FIR check [Hz]: 1, 2, 4, 8 or 16 (below the grid's 16 Hz it cannot judge the limit)")->capture_default_str()->check(CLI::IsMember({1.0, 2.0, 4.0, 8.0, 16.0}));
  app->add_option("--edge-taper", o->edge_taper, "roll-off outside each band edge, a fraction of its frequency (0: a sharp cut)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  app->add_flag("--no-check", o->no_check, "skip the FIR check");
  app->add_flag("--from-start", o->from_start,
                "also the optimal estimator's error against time after power-on (Kalman on the fitted sea, bias unknown)");
  app->add_option("--bias-prior", o->bias_prior, "with --from-start: 1σ of the unknown turn-on bias [m/s²]")
      ->capture_default_str()
      ->check(finite_in(0, 5));
  app->add_option("--from-start-duration", o->from_start_duration, "with --from-start: how long after power-on [s]")
      ->capture_default_str()
      ->check(finite_in(10, 7200));
  app->add_flag("--json", o->json, "print JSON");
  app->add_option("--out", o->out, "write to this file (atomically) instead of stdout");
  auto run = [o]() {
    const PeakAndNoise sea_noise = resolve_peak_and_noise(o->omega_p, o->tp, o->sigma2, o->density, o->band);
    const double omega_p = sea_noise.omega_p_rad_s, sigma2 = sea_noise.sigma2_m2_s3;
    const double gamma = o->spectrum == "pm" ? 1.0 : o->gamma;
    if (!(o->band[0] > 0.0 && o->band[1] > o->band[0] && std::isfinite(o->band[1])))
      throw std::invalid_argument("--band must be LO,HI with 0 < LO < HI, got " + std::to_string(o->band[0]) + "," + std::to_string(o->band[1]));
    limit::LimitOptions options;
    const double hs = o->hs;
    options.heave_density = [hs, omega_p, gamma](double w) { return sea::jonswap(w, hs, omega_p, gamma); };
    options.band_low_rad_s = o->band[0];
    options.band_high_rad_s = o->band[1];
    options.sigma2 = sigma2;
    options.bias = limit::bias_from_string(o->bias);
    options.bias_random_walk_m2_s5 = o->bias_walk;
    options.scale_error = o->scale_error;
    options.delay_s = o->delay;
    options.fir_check = !o->no_check;
    options.fir_taps = o->taps;
    options.edge_taper = o->edge_taper;
    options.fir_taps_max = 4 * o->taps;
    options.fir_rate_hz = o->fir_rate;
    options.omega_max_rad_s = limit::grid_omega_max(o->band[1], options.edge_taper);
    if (const std::string m = options.validate(); !m.empty()) throw std::invalid_argument(m);
    const auto start = std::chrono::steady_clock::now();
    const limit::LimitResult r = limit::causal_limit(options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::json j{{"causal_rms_m", r.causal_rms_m},
                     {"delayed_rms_m", r.delayed_rms_m},
                     {"delay_s", o->delay},
                     {"noncausal_rms_m", r.noncausal_rms_m},
                     {"signal_rms_m", r.signal_rms_m},
                     {"causal_pct_of_hs", 100.0 * r.causal_rms_m / hs},
                     {"sea", {{"spectrum", o->spectrum}, {"hs_m", hs}, {"omega_p_rad_s", omega_p}, {"gamma", gamma}, {"band_rad_s", o->band}}},
                     {"sensor", {{"sigma2_m2_s3", sigma2}, {"bias", o->bias}, {"bias_random_walk_m2_s5", o->bias_walk},
                                 {"scale_error", o->scale_error}, {"scale_floor_rms_m", r.scale_floor_rms_m}}},
                     {"method", "Wiener-Kolmogorov spectral factorization by the folded cepstrum on 2^" +
                                    std::to_string(options.log2_points) + " points over |ω| ≤ " + std::to_string(options.omega_max_rad_s) + " rad/s"},
                     {"parseval_rel_error", r.parseval_rel_error},
                     {"seconds", seconds}};
    auto fir_json = [&](const limit::FirCheck& f) {
      return nlohmann::json{{"rms_m", f.rms_m}, {"unconstrained_rms_m", f.unconstrained_rms_m}, {"taps", f.taps},
                            {"rate_hz", o->fir_rate}, {"rel_diff", f.rel_diff}};
    };
    if (r.fir.checked) j["fir_check"] = fir_json(r.fir);
    if (r.delayed_fir.checked) j["delayed_fir_check"] = fir_json(r.delayed_fir);
    j["check"] = {{"status", limit::to_string(r.check)}, {"reason", r.check_reason}};
    std::ostringstream text;
    text << std::setprecision(5) << "sea: " << o->spectrum << " Hs " << hs << " m, ωp " << omega_p << " rad/s, γ " << gamma << ", band "
         << o->band[0] << "-" << o->band[1] << " rad/s; σn² " << sigma2 << " (m/s²)²·s, bias " << o->bias;
    if (o->bias_walk > 0.0) text << ", bias walk qb " << o->bias_walk << " (m/s²)²/s";
    if (o->scale_error > 0.0) text << ", scale error " << o->scale_error << " (floor " << r.scale_floor_rms_m << " m)";
    text << "\n"
         << "heave RMS            " << r.signal_rms_m << " m\n"
         << "causal limit         " << r.causal_rms_m << " m (" << 100.0 * r.causal_rms_m / hs << " % of Hs)\n"
         << "delayed by " << o->delay << " s" << std::string(o->delay < 10 ? 6 : 5, ' ') << r.delayed_rms_m << " m\n"
         << "non-causal bound     " << r.noncausal_rms_m << " m\n";
    if (r.fir.checked)
      text << "check: FIR Wiener, " << r.fir.taps << " taps at " << o->fir_rate << " Hz, bias " << o->bias << ": " << r.fir.rms_m
           << " m (" << std::showpos << 100.0 * r.fir.rel_diff << std::noshowpos << " %)\n";
    if (r.delayed_fir.checked)
      text << "check: FIR Wiener of lag " << o->delay << " s, " << r.delayed_fir.taps << " taps: " << r.delayed_fir.rms_m << " m ("
           << std::showpos << 100.0 * r.delayed_fir.rel_diff << std::noshowpos << " %)\n";
    text << "check " << limit::to_string(r.check) << ": " << r.check_reason << "\n";
    if (o->from_start) {
      limit::FromStartOptions fs;
      fs.sea.heave_density = options.heave_density;
      fs.sea.band_low_rad_s = options.band_low_rad_s;
      fs.sea.band_high_rad_s = options.band_high_rad_s;
      fs.sea.omega_p_rad_s = omega_p;
      fs.sea.sigma2 = sigma2;
      fs.bias_prior_m_s2 = o->bias_prior;
      fs.duration_s = o->from_start_duration;
      const limit::FromStartResult f = limit::error_from_start(fs);
      const limit::ExactFromStart x = limit::exact_error_from_start(options, o->bias_prior, o->from_start_duration);
      j["from_start"] = {{"t_s", f.t_s},
                         {"heave_rms_m", f.heave_rms_m},
                         {"bias_rms_m_s2", f.bias_rms_m_s2},
                         {"settled_rms_m", f.settled_rms_m},
                         {"time_to_within_10pct_s", f.time_to_within_10pct_s},
                         {"limit_of_fit_rms_m", f.limit_of_fit_rms_m},
                         {"bias_prior_m_s2", o->bias_prior},
                         {"shaping_fit", {{"hs_rel_error", f.shaping.hs_rel_error},
                                          {"spectrum_rel_rms_error", f.shaping.spectrum_rel_rms_error}}},
                         {"method", "Kalman filter on the fitted shaping filter (8 poles) with a bias state, from the sea's "
                                    "stationary covariance; 16 Hz samples"},
                         {"exact", {{"t_s", x.t_s},
                                    {"heave_rms_m", x.heave_rms_m},
                                    {"settled_rms_m", x.settled_rms_m},
                                    {"time_to_within_10pct_s", x.time_to_within_10pct_s},
                                    {"limit_rms_m", x.limit_rms_m},
                                    {"method", "the least-squares linear estimate from every sample since power-on: a FIR growing "
                                               "with t on the true spectrum's correlations, the bias a prior (limit/from_start.h)"}}}};
      text << "from power-on (bias unknown, 1σ " << o->bias_prior << " m/s²): the exact optimum on the sea's spectrum, "
           << "and the Kalman filter on the fitted sea:\n"
           << "  t [s]   exact heave RMS [m]   Kalman heave RMS [m]   Kalman bias RMS [m/s²]\n";
      for (double t : {0.0, 10.0, 20.0, 30.0, 60.0, 90.0, 120.0, 180.0, 300.0, 600.0, 1200.0, 3600.0}) {
        const auto i = static_cast<std::size_t>(t);
        if (i >= f.t_s.size() || i >= x.t_s.size()) break;
        char row[112];
        std::snprintf(row, sizeof row, "  %5.0f   %19.5g   %20.5g   %22.3g\n", f.t_s[i], x.heave_rms_m[i], f.heave_rms_m[i], f.bias_rms_m_s2[i]);
        text << row;
      }
      text << "  exact: settled " << x.settled_rms_m << " m (the causal limit on its grid: " << x.limit_rms_m << " m), within 10 % of it from "
           << x.time_to_within_10pct_s << " s\n";
      text << "  Kalman: settled " << f.settled_rms_m << " m (the fitted spectrum's causal limit: " << f.limit_of_fit_rms_m
           << " m), within 10 % of it from " << f.time_to_within_10pct_s << " s\n";
    }
    emit(o->json ? j.dump(2) + "\n" : text.str(), o->out);
    if (r.check == limit::CheckStatus::failed) {
      std::cerr << "heavekit limit: the check failed: " << r.check_reason << "\n";
      return 3;
    }
    return 0;
  };
  return {app, run};
}

}  // namespace heavekit::cli
