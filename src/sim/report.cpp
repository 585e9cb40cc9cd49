#include "sim/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "heavekit/runtime/adaptive_heave_filter.h"

namespace heavekit::sim {
namespace {

nlohmann::json number_or_null(double x, bool ok) { return ok && std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json status_names(unsigned bits) {
  nlohmann::json j = nlohmann::json::array();
  const std::pair<unsigned, const char*> names[] = {
      {runtime::heave_settling, "settling"},          {runtime::heave_calm_sea, "calm_sea"},
      {runtime::heave_out_of_table, "out_of_table"},  {runtime::heave_sample_rejected, "sample_rejected"},
      {runtime::heave_gap, "gap"},                    {runtime::heave_design_refused, "design_refused"},
      {runtime::heave_sensor_stuck, "sensor_stuck"},  {runtime::heave_spike, "spike"},
      {runtime::heave_saturated, "saturated"},        {runtime::heave_recovering, "recovering"},
      {runtime::heave_drift, "drift"},                {runtime::heave_redesigning, "redesigning"},
      {runtime::heave_bias_step, "bias_step"}};
  for (const auto& [bit, name] : names)
    if (bits & bit) j.push_back(name);
  return j;
}

nlohmann::json wave_system(const sea::WaveSystem& w) {
  return {{"hs_m", w.hs_m}, {"omega_p_rad_s", w.omega_p_rad_s}, {"tp_s", 2.0 * M_PI / w.omega_p_rad_s}, {"gamma", w.gamma}};
}

nlohmann::json spectrum(const sea::SeaSpectrum& s) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& w : s.systems)
    if (w.hs_m > 0.0) j.push_back(wave_system(w));
  return j;
}

nlohmann::json truth(const sea::SeaSpectrum& sp, const Scenario& s) {
  const HeaveTruth t = heave_truth(sp, s.vessel, s.band_low_rad_s(), s.band_high_rad_s());
  return {{"omega_p_rad_s", t.omega_p_rad_s}, {"amplitude_m", t.amplitude_m}, {"heave_hs_m", t.hs_m}};
}

// The report's order: the paper's four, then their spectral variants.
const std::vector<std::string>& reported_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (Family f : all_families) n.push_back(json_name(f));
    for (Family f : all_families) n.push_back(std::string("spectral_") + json_name(f));
    n.push_back("higher_order");
    n.push_back("observer");
    return n;
  }();
  return names;
}

}  // namespace

nlohmann::json filters_report(const std::vector<FilterRun>& runs, const std::vector<Score>& scores) {
  const Score* standard = nullptr;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (runs[i].family == Family::standard && !runs[i].spectral && !runs[i].higher_order && !runs[i].observer && scores[i].settled)
      standard = &scores[i];
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Score& s = scores[i];
    const bool ok = s.settled;
    j[runs[i].name()] = {
        {"settled", s.settled},
        {"settling_time_s", number_or_null(s.settling_time_s, ok)},
        {"scored_s", s.scored_s},
        {"rms_m", number_or_null(s.rms_m, ok)},
        {"max_m", number_or_null(s.max_m, ok)},
        {"rms_from_start_m", s.rms_from_start_m},
        {"max_from_start_m", s.max_from_start_m},
        {"rms_pct_of_standard", number_or_null(standard ? 100.0 * s.rms_m / standard->rms_m : NAN, ok)},
        {"max_pct_of_standard", number_or_null(standard ? 100.0 * s.max_m / standard->max_m : NAN, ok)},
        {"spec_tolerance_m", number_or_null(s.spec_tolerance_m, ok)},
        {"within_spec_pct", number_or_null(100.0 * s.within_spec_share, ok)},
        {"best_lag_s", number_or_null(s.best_lag_s, ok)},
        {"omega_p_estimated_rad_s", number_or_null(s.omega_p_mean_rad_s, ok)},
        {"amplitude_estimated_m", number_or_null(s.amplitude_mean_m, ok)},
        {"omega_c_mean_rad_s", number_or_null(s.omega_c_mean_rad_s, ok)},
        {"rejected_samples", runs[i].rejected_samples},
        {"bias_steps_detected", runs[i].bias_steps_detected},
        {"sea_changes_followed", runs[i].sea_changes_followed},
        {"status_seen", status_names(s.status_seen)},
    };
  }
  return j;
}

namespace {
nlohmann::json bias_steps_json(const std::vector<BiasStep>& steps) {
  nlohmann::json j = nlohmann::json::array();
  for (const BiasStep& b : steps) j.push_back({{"t_s", b.t_s}, {"delta_m_s2", b.delta_m_s2}});
  return j;
}
}  // namespace

nlohmann::json scenario_json(const Scenario& s) {
  nlohmann::json j{{"name", s.name},
                   {"description", s.description},
                   {"spectrum", "JONSWAP (DNV-RP-C205 3.5.5)"},
                   {"sea", spectrum(s.sea)},
                   {"truth", truth(s.sea, s)},
                   {"vessel", s.vessel.enabled ? nlohmann::json{{"natural_period_s", s.vessel.natural_period_s},
                                                                {"damping_ratio", s.vessel.damping_ratio}}
                                               : nlohmann::json("none")},
                   {"imu",
                    {{"gravity_m_s2", s.imu.gravity_m_s2},
                     {"bias_m_s2", s.imu.bias_m_s2},
                     {"bias_random_walk_m2_s5", s.imu.bias_random_walk_m2_s5},
                     {"sigma2_m2_s3", s.imu.sigma2_m2_s3},
                     {"scale_error", s.imu.scale_error},
                     {"quantization_m_s2", s.imu.quantization_m_s2},
                     {"bias_steps", bias_steps_json(s.imu.bias_steps)}}},
                   {"duration_s", s.duration_s},
                   {"sample_rate_hz", s.sample_rate_hz},
                   {"seed", s.seed},
                   {"components", s.components},
                   {"band_rad_s", {s.band_low_rad_s(), s.band_high_rad_s()}}};
  if (!s.changes.empty()) {
    j["changes"] = nlohmann::json::array();
    for (const auto& c : s.changes)
      j["changes"].push_back({{"to", spectrum(c.to)}, {"start_s", c.start_s}, {"duration_s", c.duration_s}, {"truth", truth(c.to, s)}});
    j["truth_after_change"] = truth(s.changes.back().to, s);
  }
  return j;
}

nlohmann::json paper_table1() {
  return {{"rms_pct_of_standard", {{"standard", 100.0}, {"lead_lag", 55.6}, {"zero_displacement", 59.6}, {"pole_zero", 43.4}}},
          {"max_pct_of_standard", {{"standard", 100.0}, {"lead_lag", 59.1}, {"zero_displacement", 66.4}, {"pole_zero", 49.7}}}};
}

std::string report_text(const nlohmann::json& r) {
  std::ostringstream out;
  char line[512];
  auto num = [](const nlohmann::json& x, const char* format) {
    char b[64];
    if (x.is_null()) return std::string("-");
    std::snprintf(b, sizeof b, format, x.get<double>());
    return std::string(b);
  };
  const bool hs = r.contains("truth") && r["truth"].contains("heave_hs_m");
  std::snprintf(line, sizeof line, "%-26s %9s %9s %9s %8s %8s %8s %8s %8s %8s %8s %s\n", "filter", "settle_s", "rms_m",
                "max_m", "rms_%std", "max_%std", "in_spec%", "lag_s", "wp_est", "Ap_est", "wc_mean",
                hs ? "  rms_%Hs  from_start_rms_m from_start_%Hs" : "  from_start_rms_m");
  out << line;
  for (const std::string& name : reported_names()) {
    if (!r.at("filters").contains(name)) continue;
    const nlohmann::json& f = r["filters"][name];
    std::string tail;
    if (hs) {
      const double h = r["truth"]["heave_hs_m"].get<double>();
      tail = "  " + num(f["rms_m"].is_null() ? f["rms_m"] : nlohmann::json(100.0 * f["rms_m"].get<double>() / h), "%7.2f") +
             "  " + num(f["rms_from_start_m"], "%16.4f") + " " +
             num(nlohmann::json(100.0 * f["rms_from_start_m"].get<double>() / h), "%14.2f");
    } else {
      tail = "  " + num(f["rms_from_start_m"], "%16.4f");
    }
    std::snprintf(line, sizeof line, "%-26s %9s %9s %9s %8s %8s %8s %8s %8s %8s %8s%s\n", name.c_str(),
                  num(f["settling_time_s"], "%.0f").c_str(), num(f["rms_m"], "%.4f").c_str(), num(f["max_m"], "%.4f").c_str(),
                  num(f["rms_pct_of_standard"], "%.1f").c_str(), num(f["max_pct_of_standard"], "%.1f").c_str(),
                  num(f["within_spec_pct"], "%.1f").c_str(), num(f["best_lag_s"], "%.3f").c_str(),
                  num(f["omega_p_estimated_rad_s"], "%.3f").c_str(), num(f["amplitude_estimated_m"], "%.3f").c_str(),
                  num(f["omega_c_mean_rad_s"], "%.4f").c_str(), tail.c_str());
    out << line;
  }
  if (r.contains("fixed_window_s")) {
    out << "over the fixed window " << num(r["fixed_window_s"][0], "%.0f") << "-" << num(r["fixed_window_s"][1], "%.0f")
        << " s, RMS [m]:";
    for (const std::string& name : reported_names())
      if (r.at("filters").contains(name)) out << " " << name << " " << num(r["filters"][name]["rms_fixed_window_m"], "%.4f");
    if (r.contains("fixed_window_vs_offline_smoother_s")) {
      out << "\nagainst the offline smoother instead of the reference, " << num(r["fixed_window_vs_offline_smoother_s"][0], "%.0f") << "-"
          << num(r["fixed_window_vs_offline_smoother_s"][1], "%.0f") << " s (where it is two-sided), RMS [m]:";
      for (const std::string& name : reported_names())
        if (r.at("filters").contains(name)) out << " " << name << " " << num(r["filters"][name]["rms_fixed_window_vs_offline_smoother_m"], "%.4f");
    }
    out << "\nevents (peak error / RMS of the first 60 s [m] / time to spec [s] against 2x the RMS of the 300 s before the next):\n";
    for (const std::string& name : reported_names()) {
      if (!r.at("filters").contains(name) || !r["filters"][name].contains("events")) continue;
      std::string row = "  " + name + ":";
      for (const auto& e : r["filters"][name]["events"])
        row += " " + e["kind"].get<std::string>() + "@" + num(e["t_s"], "%.0f") + " " + num(e["peak_error_m"], "%.3f") + "/" +
               num(e["rms_first_60s_m"], "%.3f") + "/" + num(e["time_to_spec_s"], "%.0f") + ";";
      out << row << "\n";
    }
  }
  for (const std::string& name : reported_names()) {
    if (r.at("filters").contains(name) && r["filters"][name].contains("offline_smoother_rms_m"))
      out << "offline smoother (non-causal Wiener, the record's own spectrum) over " << name << "'s window: rms "
          << num(r["filters"][name]["offline_smoother_rms_m"], "%.4f") << " m; " << name << " at "
          << num(r["filters"][name]["rms_pct_of_offline_smoother"], "%.0f") << " % of it\n";
  }
  if (r.contains("offline_smoother") && r["offline_smoother"].contains("scored_s")) {
    out << "offline smoother over " << num(r["offline_smoother"]["scored_s"][0], "%.0f") << "-" << num(r["offline_smoother"]["scored_s"][1], "%.0f") << " s (its ends, one-sided, left out): rms " << num(r["offline_smoother"]["rms_m"], "%.4f") << " m, max "
        << num(r["offline_smoother"]["max_m"], "%.4f") << " m";
    if (r["offline_smoother"].contains("rms_over_noncausal_limit"))
      out << ", " << num(r["offline_smoother"]["rms_over_noncausal_limit"], "%.2f") << "x the non-causal limit "
          << num(r["causal_limit"]["noncausal_rms_m"], "%.4f") << " m";
    out << "\n";
  }
  if (r.contains("causal_limit")) {
    out << "causal limit (Wiener-Kolmogorov; " << r["causal_limit"]["sea"].get<std::string>() << ", its σn², a constant bias): "
        << num(r["causal_limit"]["causal_rms_m"], "%.4f") << " m";
    const nlohmann::json& check = r["causal_limit"]["check"];
    if (check.value("status", "") == "failed") {
      out << "; its check failed, so no multiples of it: " << check.value("reason", "") << "\n";
    } else {
      out << "; RMS as a multiple of it:";
      for (const std::string& name : reported_names()) {
        if (r.at("filters").contains(name) && r["filters"][name].contains("rms_over_causal_limit"))
          out << " " << name << " " << num(r["filters"][name]["rms_over_causal_limit"], "%.1f");
      }
      out << "\n";
      if (r["causal_limit"].contains("realized")) {
        const nlohmann::json& z = r["causal_limit"]["realized"];
        out << "the limit realized on this record (its FIR at " << num(z["fir_rate_hz"], "%.4g") << " Hz on these waves) over "
            << num(z["scored_s"][0], "%.0f") << "-" << num(z["scored_s"][1], "%.0f") << " s: " << num(z["rms_fixed_window_m"], "%.4f")
            << " m (the FIR " << num(z["fir_rms_fixed_window_m"], "%.4f") << " m, " << num(z["realized_over_expected"], "%.2f")
            << "x its expected " << num(z["fir_expected_rms_m"], "%.4f") << " m); fixed-window RMS as a multiple of it:";
        for (const std::string& name : reported_names())
          if (r.at("filters").contains(name) && r["filters"][name].contains("fixed_window_over_realized_limit"))
            out << " " << name << " " << num(r["filters"][name]["fixed_window_over_realized_limit"], "%.2f");
        out << "\n";
        if (z.contains("fir_rms_fixed_window_vs_offline_smoother_m"))
          out << "  the FIR against the offline smoother, where the filters are scored against it: "
              << num(z["fir_rms_fixed_window_vs_offline_smoother_m"], "%.4f") << " m\n";
        if (z["realized_over_expected"].is_number() && z["realized_over_expected"].get<double>() > 1.5)
          out << "  the FIR is over 1.5x its expected error here: the record holds an error the limit's model lacks "
                 "(sensor against reference), and the limit is no yardstick for it\n";
      }
    }
  }
  // The delays the filters ran, in their order; each with its limit where one was computed
  // (--no-limit: the errors alone).
  std::vector<double> delays;
  for (const std::string& name : reported_names())
    if (r.at("filters").contains(name) && r["filters"][name].contains("delayed"))
      for (const auto& d : r["filters"][name]["delayed"])
        if (std::find(delays.begin(), delays.end(), d["delay_s"].get<double>()) == delays.end()) delays.push_back(d["delay_s"].get<double>());
  if (!delays.empty()) {
    out << "delayed heave (RMS [m] / multiple of the delayed limit / share within max(2 cm, 2 %) [%]):\n";
    for (const double delay : delays) {
      out << "  D " << num(nlohmann::json(delay), "%.0f") << " s";
      if (r.contains("causal_limit") && r["causal_limit"].contains("delayed"))
        for (const auto& limit : r["causal_limit"]["delayed"])
          if (limit["delay_s"].get<double>() == delay) out << ", limit " << num(limit["rms_m"], "%.4f") << " m";
      out << ":";
      for (const std::string& name : reported_names()) {
        if (!r.at("filters").contains(name) || !r["filters"][name].contains("delayed")) continue;
        for (const auto& d : r["filters"][name]["delayed"])
          if (d["delay_s"].get<double>() == delay)
            out << " " << name << (d.value("method", "fir") == "fir" ? "" : "/" + d["method"].get<std::string>()) << " " << num(d["rms_m"], "%.4f") << "/" << num(d.value("rms_over_delayed_limit", nlohmann::json()), "%.2f")
                << "/" << num(d["within_delayed_spec_pct"], "%.1f");
      }
      out << "\n";
    }
  }
  if (r.contains("truth"))
    out << "truth: wp " << num(r["truth"]["omega_p_rad_s"], "%.3f") << " rad/s, Ap " << num(r["truth"]["amplitude_m"], "%.3f")
        << " m\n";
  if (r.contains("scenario") && r["scenario"].contains("truth_after_change"))
    out << "truth after the change: wp " << num(r["scenario"]["truth_after_change"]["omega_p_rad_s"], "%.3f") << " rad/s, Ap "
        << num(r["scenario"]["truth_after_change"]["amplitude_m"], "%.3f") << " m\n";
  if (r.contains("paper_table1")) {
    out << "paper Table 1 (% of standard):";
    for (const char* key : {"rms_pct_of_standard", "max_pct_of_standard"}) {
      out << (key[0] == 'r' ? " RMS" : "; MAX");
      for (Family family : all_families) out << " " << json_name(family) << " " << r["paper_table1"][key][json_name(family)].get<double>();
    }
    out << "\n";
  }
  return out.str();
}

std::string time_series_csv(const std::vector<FilterRun>& runs, const std::vector<double>& reference, double rate,
                            std::size_t every, const std::vector<double>* offline) {
  std::ostringstream out;
  out.precision(9);
  out << "time_s,reference_m";
  for (const auto& r : runs) {
    const std::string n = r.name();
    out << "," << n << "_heave_m," << n << "_omega_p_rad_s," << n << "_amplitude_m," << n << "_omega_c_rad_s," << n << "_status";
    for (const DelayedRun& d : r.delayed) out << "," << n << (d.method == "fir" ? "_delayed_" : "_" + d.method + "_") << d.delay_s << "_heave_m";
  }
  if (offline) out << ",offline_smoother_heave_m";
  out << "\n";
  for (std::size_t k = 0; k < reference.size(); k += every) {
    out << static_cast<double>(k) / rate << "," << reference[k];
    for (const auto& r : runs) {
      out << "," << r.heave_m[k] << "," << r.omega_p_rad_s[k] << "," << r.amplitude_m[k] << "," << r.omega_c_rad_s[k] << ","
          << r.status[k];
      for (const DelayedRun& d : r.delayed) {  // empty where the runtime has not produced it yet
        out << ",";
        if (!std::isnan(d.heave_m[k])) out << d.heave_m[k];
      }
    }
    if (offline) out << "," << (k < offline->size() ? (*offline)[k] : NAN);
    out << "\n";
  }
  return out.str();
}

}  // namespace heavekit::sim
