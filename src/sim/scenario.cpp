#include "sim/scenario.h"

#include "core/units.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace heavekit::sim {
namespace {

sea::SeaSpectrum one(double hs, double tp, double gamma) {
  sea::SeaSpectrum s;
  s.systems[0] = {hs, sea::omega_p_from_period(tp), gamma};
  return s;
}

// A supply-vessel-like hull: heave natural period 8 s, damping ratio 0.4 (assumed; the
// paper's vessel, simulated in the MSS toolbox, is not specified).
VesselResponse supply_vessel() { return {true, 8.0, 0.4}; }

// An industrial MEMS IMU like the paper's: 150 µg/√Hz (σn² = 1.08e-6 (m/s²)²·s), a 2 mg
// turn-on bias, 16-bit samples over ±4 g.
ImuModel industrial_mems() {
  ImuModel imu;
  imu.sigma2_m2_s3 = units::sigma2_from_density_ug_per_sqrt_hz(150.0);
  imu.bias_m_s2 = 0.02;
  imu.quantization_m_s2 = 8.0 * imu.gravity_m_s2 / 65536.0;
  return imu;
}

// A good MEMS IMU, the default tables' sensor (tables/default.json), as an MTi-class data
// sheet gives it: 60 µg/√Hz, a 3 mg turn-on bias, in-run bias instability 15 µg (read at
// 100 s: qb = 3B²/τ, core/units.h), 0.1 %
// scale error, 24-bit samples over ±8 g.
ImuModel good_mems() {
  ImuModel imu;
  imu.sigma2_m2_s3 = units::sigma2_from_density_ug_per_sqrt_hz(60.0);
  imu.bias_m_s2 = 3e-3 * units::standard_gravity_m_s2;
  imu.bias_random_walk_m2_s5 = units::bias_random_walk_from_instability(15e-6 * units::standard_gravity_m_s2, 100.0);
  imu.scale_error = 1e-3;
  imu.quantization_m_s2 = 16.0 * imu.gravity_m_s2 / 16777216.0;
  return imu;
}

// A fibre-optic-gyro class IMU (navigation grade; its accelerometers servo or quartz):
// 20 µg/√Hz, a 0.5 mg turn-on bias, bias instability 5 µg read at 300 s, 100 ppm scale error.
ImuModel fog_class() {
  ImuModel imu;
  imu.sigma2_m2_s3 = units::sigma2_from_density_ug_per_sqrt_hz(20.0);
  imu.bias_m_s2 = 0.5e-3 * units::standard_gravity_m_s2;
  imu.bias_random_walk_m2_s5 = units::bias_random_walk_from_instability(5e-6 * units::standard_gravity_m_s2, 300.0);
  imu.scale_error = 1e-4;
  return imu;
}

std::string system_error(const sea::WaveSystem& w, const std::string& field) {
  if (!(w.hs_m >= 0.0 && w.hs_m <= 30.0)) return field + ".hs_m must be in [0, 30] m, got " + std::to_string(w.hs_m);
  if (!(w.omega_p_rad_s >= 0.15 && w.omega_p_rad_s <= 5.0))
    return field + ".omega_p_rad_s must be in [0.15, 5] rad/s, got " + std::to_string(w.omega_p_rad_s);
  if (!(w.gamma >= 1.0 && w.gamma <= 10.0)) return field + ".gamma must be in [1, 10], got " + std::to_string(w.gamma);
  return {};
}

double peak_range(const Scenario& s, bool low) {
  double r = low ? 1e9 : 0.0;
  auto visit = [&](const sea::SeaSpectrum& sp) {
    for (const auto& w : sp.systems)
      if (w.hs_m > 0.0) r = low ? std::min(r, w.omega_p_rad_s) : std::max(r, w.omega_p_rad_s);
  };
  visit(s.sea);
  for (const auto& c : s.changes) visit(c.to);
  return r;
}

}  // namespace

double Scenario::band_low_rad_s() const { return omega_min_rad_s > 0.0 ? omega_min_rad_s : 0.35 * peak_range(*this, true); }
double Scenario::band_high_rad_s() const { return omega_max_rad_s > 0.0 ? omega_max_rad_s : 4.8 * peak_range(*this, false); }

std::string Scenario::validate() const {
  for (int i = 0; i < 2; ++i) {
    if (auto e = system_error(sea.systems[i], "sea.systems[" + std::to_string(i) + "]"); !e.empty()) return e;
    for (std::size_t c = 0; c < changes.size(); ++c)
      if (auto e = system_error(changes[c].to.systems[i], "changes[" + std::to_string(c) + "].to.systems[" + std::to_string(i) + "]");
          !e.empty())
        return e;
  }
  if (!(sea.systems[0].hs_m > 0.0 || sea.systems[1].hs_m > 0.0)) return "sea: at least one wave system needs hs_m > 0";
  if (!(duration_s >= 60.0 && duration_s <= 86400.0)) return "duration_s must be in [60, 86400] s, got " + std::to_string(duration_s);
  if (!(sample_rate_hz >= 5.0 && sample_rate_hz <= 2000.0))
    return "sample_rate_hz must be in [5, 2000] Hz, got " + std::to_string(sample_rate_hz);
  if (!(components >= 10 && components <= 5000)) return "components must be in [10, 5000], got " + std::to_string(components);
  if (vessel.enabled && !(vessel.natural_period_s >= 1.0 && vessel.natural_period_s <= 60.0))
    return "vessel.natural_period_s must be in [1, 60] s, got " + std::to_string(vessel.natural_period_s);
  if (vessel.enabled && !(vessel.damping_ratio > 0.0 && vessel.damping_ratio <= 2.0))
    return "vessel.damping_ratio must be in (0, 2], got " + std::to_string(vessel.damping_ratio);
  double previous_end = 0.0;
  for (std::size_t c = 0; c < changes.size(); ++c) {
    const SeaStateChange& ch = changes[c];
    if (!(ch.start_s >= previous_end && ch.duration_s >= 1.0 && ch.start_s + ch.duration_s <= duration_s))
      return "changes[" + std::to_string(c) + "] must start after the previous change, last >= 1 s and end within duration_s, got start " +
             std::to_string(ch.start_s) + " s, duration " + std::to_string(ch.duration_s) + " s";
    previous_end = ch.start_s + ch.duration_s;
  }
  if (!(band_low_rad_s() > 0.0 && band_high_rad_s() > band_low_rad_s()))
    return "the synthesis band [" + std::to_string(band_low_rad_s()) + ", " + std::to_string(band_high_rad_s()) +
           "] rad/s must be increasing and positive";
  if (band_high_rad_s() >= M_PI * sample_rate_hz / 2.0)
    return "omega_max_rad_s " + std::to_string(band_high_rad_s()) + " rad/s must be below half the Nyquist frequency";
  return imu.validate();
}

const std::vector<std::string>& scenario_names() {
  static const std::vector<std::string> names{"paper-table1", "long-swell",     "wind-sea",       "bimodal",      "sea-state-change",
                                               "calm",         "constant-bias", "realistic-mems", "realistic-fog", "transients"};
  return names;
}

Scenario scenario(const std::string& name) {
  Scenario s;
  s.name = name;
  s.vessel = supply_vessel();
  s.imu = industrial_mems();
  if (name == "paper-table1") {
    s.description = "The paper's experiment (Sec. 4): JONSWAP Hs 6 m, ωp 0.63 rad/s, γ 3.3, through a vessel heave RAO";
    s.sea = one(6.0, 2.0 * M_PI / 0.63, 3.3);
    s.omega_min_rad_s = 0.2;
    s.omega_max_rad_s = 3.0;
  } else if (name == "long-swell") {
    s.description = "Long swell: JONSWAP Hs 3 m, Tp 20 s, γ 6";
    s.sea = one(3.0, 20.0, 6.0);
  } else if (name == "wind-sea") {
    s.description = "Short wind sea: JONSWAP Hs 2 m, Tp 5 s, γ 3.3";
    s.sea = one(2.0, 5.0, 3.3);
  } else if (name == "bimodal") {
    s.description = "Swell plus wind sea: JONSWAP Hs 2 m, Tp 16 s, γ 6 and JONSWAP Hs 3 m, Tp 7 s, γ 3.3";
    s.sea = one(2.0, 16.0, 6.0);
    s.sea.systems[1] = {3.0, sea::omega_p_from_period(7.0), 3.3};
  } else if (name == "sea-state-change") {
    s.description = "A rising sea: JONSWAP Hs 2 m, Tp 8 s turning into Hs 6 m, Tp 11 s over 300 s from t = 1800 s";
    s.sea = one(2.0, 8.0, 3.3);
    s.changes = {SeaStateChange{one(6.0, 11.0, 3.3), 1800.0, 300.0}};
    s.duration_s = 5400.0;
  } else if (name == "calm") {
    s.description = "Calm sea: JONSWAP Hs 0.04 m, Tp 6 s: below the estimator's calm threshold";
    s.sea = one(0.04, 6.0, 3.3);
  } else if (name == "constant-bias") {
    s.description = "A constant bias: JONSWAP Hs 6 m, ωp 0.63 rad/s, γ 3.3, no vessel, 30 min; bias 0.02 m/s², "
                    "white noise 0.01 m/s² per sample at 100 Hz (σn² = 1e-6), nothing else";
    s.sea = one(6.0, 2.0 * M_PI / 0.63, 3.3);
    s.omega_min_rad_s = 0.2;
    s.omega_max_rad_s = 3.0;
    s.vessel = {};
    s.imu = ImuModel{};
    s.imu.bias_m_s2 = 0.02;
    s.imu.sigma2_m2_s3 = 1e-4 / s.sample_rate_hz;
    s.duration_s = 1800.0;
  } else if (name == "realistic-mems") {
    s.description = "A good MEMS IMU (60 µg/√Hz, 3 mg turn-on bias, 15 µg bias instability, 0.1 % scale) on a supply "
                    "vessel: JONSWAP Hs 4 m, Tp 10 s, γ 3.3, 1 h";
    s.sea = one(4.0, 10.0, 3.3);
    s.imu = good_mems();
  } else if (name == "realistic-fog") {
    s.description = "A FOG-class IMU (20 µg/√Hz, 0.5 mg turn-on bias, 5 µg bias instability, 100 ppm scale) on a supply "
                    "vessel: JONSWAP Hs 4 m, Tp 10 s, γ 3.3, 1 h";
    s.sea = one(4.0, 10.0, 3.3);
    s.imu = fog_class();
  } else if (name == "transients") {
    s.description = "Power-on and bias steps: JONSWAP Hs 4 m, Tp 11 s, γ 3.3, no vessel, 40 min at 100 Hz; white noise "
                    "0.01 m/s² per sample (σn² = 1e-6), turn-on bias -0.025 m/s², steps of +0.1 m/s² at 1300 s and "
                    "-0.01 m/s² (1 mg) at 1900 s";
    s.sea = one(4.0, 11.0, 3.3);
    s.vessel = {};
    s.imu = ImuModel{};
    s.imu.bias_m_s2 = -0.025;
    s.imu.sigma2_m2_s3 = 1e-4 / s.sample_rate_hz;
    s.imu.bias_steps = {{1300.0, 0.1}, {1900.0, -0.01}};
    s.duration_s = 2400.0;
  } else {
    std::string known;
    for (const auto& n : scenario_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown scenario '" + name + "' (known: " + known + ")");
  }
  return s;
}

HeaveTruth heave_truth(const sea::SeaSpectrum& s, const VesselResponse& vessel, double lo, double hi) {
  const int n = 20000;
  const double dw = (hi - lo) / n;
  HeaveTruth t;
  double best = 0.0, m0 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double w = lo + (i + 0.5) * dw;
    const double density = s.density(w) * std::norm(vessel.at(w));
    m0 += density * dw;
    if (density > best) best = density, t.omega_p_rad_s = w;
  }
  t.amplitude_m = std::sqrt(2.0 * m0);
  t.hs_m = 4.0 * std::sqrt(m0);
  return t;
}

design::SpectralSea spectral_sea(const Scenario& s, double drift_m2_s5) {
  design::SpectralSea out;
  const sea::SeaSpectrum sp = s.sea;
  const VesselResponse vessel = s.vessel;
  out.heave_density = [sp, vessel](double w) { return sp.density(w) * std::norm(vessel.at(w)); };
  out.band_low_rad_s = s.band_low_rad_s();
  out.band_high_rad_s = s.band_high_rad_s();
  out.omega_p_rad_s = heave_truth(s.sea, s.vessel, out.band_low_rad_s, out.band_high_rad_s).omega_p_rad_s;
  out.sigma2 = s.imu.sigma2_m2_s3;
  out.drift_m2_s5 = drift_m2_s5;
  return out;
}

limit::LimitOptions limit_options(const Scenario& s) {
  limit::LimitOptions o;
  const sea::SeaSpectrum sp = s.changes.empty() ? s.sea : s.changes.back().to;
  const VesselResponse vessel = s.vessel;
  o.heave_density = [sp, vessel](double w) { return sp.density(w) * std::norm(vessel.at(w)); };
  o.band_low_rad_s = s.band_low_rad_s();
  o.band_high_rad_s = s.band_high_rad_s();
  o.omega_max_rad_s = limit::grid_omega_max(o.band_high_rad_s, o.edge_taper);
  // The scenario's own sensor: white noise and quantization (q²/12 per sample), the bias
  // walk, the scale error's floor; the constant bias rejected.
  const double q = s.imu.quantization_m_s2;
  o.sigma2 = std::max(s.imu.sigma2_m2_s3 + q * q / (12.0 * s.sample_rate_hz), 1e-14);
  o.bias = limit::Bias::constant;
  o.bias_random_walk_m2_s5 = s.imu.bias_random_walk_m2_s5;
  o.scale_error = s.imu.scale_error;
  o.fir_check = false;
  o.log2_points = 20;
  return o;
}

namespace {

std::vector<sea::WaveComponent> components_of(const Scenario& s, const sea::SeaSpectrum& sp, std::uint64_t seed) {
  return sea::draw_components([&](double w) { return sp.density(w); }, s.band_low_rad_s(), s.band_high_rad_s(),
                              s.components, seed, [&](double w) { return s.vessel.at(w); });
}

// x = cos θ · x1 + sin θ · x2 with θ(t) = (π/2)·(6u⁵ − 15u⁴ + 10u³), u the change's progress;
// velocity and acceleration by the product rule, exactly.
void blend(sea::SeaRecord& a, const sea::SeaRecord& b, const SeaStateChange& c) {
  for (std::size_t k = 0; k < a.heave_m.size(); ++k) {
    const double t = static_cast<double>(k) / a.sample_rate_hz;
    const double u = std::clamp((t - c.start_s) / c.duration_s, 0.0, 1.0);
    const bool ramping = u > 0.0 && u < 1.0;
    const double theta = M_PI / 2.0 * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    const double d1 = ramping ? M_PI / 2.0 * 30.0 * u * u * (1.0 - u) * (1.0 - u) / c.duration_s : 0.0;
    const double d2 = ramping ? M_PI / 2.0 * 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (c.duration_s * c.duration_s) : 0.0;
    const double co = std::cos(theta), si = std::sin(theta);
    const double co1 = -si * d1, si1 = co * d1;                           // d/dt cos θ, sin θ
    const double co2 = -co * d1 * d1 - si * d2, si2 = -si * d1 * d1 + co * d2;  // second derivatives
    const double x1 = a.heave_m[k], v1 = a.velocity_m_s[k], a1 = a.acceleration_m_s2[k];
    const double x2 = b.heave_m[k], v2 = b.velocity_m_s[k], a2 = b.acceleration_m_s2[k];
    a.heave_m[k] = co * x1 + si * x2;
    a.velocity_m_s[k] = co * v1 + si * v2 + co1 * x1 + si1 * x2;
    a.acceleration_m_s2[k] = co * a1 + si * a2 + 2.0 * (co1 * v1 + si1 * v2) + co2 * x1 + si2 * x2;
  }
}

}  // namespace

Trial run_trial(const Scenario& s) {
  if (const std::string e = s.validate(); !e.empty()) throw std::invalid_argument(e);
  const auto samples = static_cast<std::size_t>(std::llround(s.duration_s * s.sample_rate_hz));
  Trial trial;
  trial.truth = sea::evaluate(components_of(s, s.sea, s.seed), samples, s.sample_rate_hz);
  for (std::size_t c = 0; c < s.changes.size(); ++c)
    blend(trial.truth, sea::evaluate(components_of(s, s.changes[c].to, s.seed + 3 + c), samples, s.sample_rate_hz), s.changes[c]);
  trial.accelerometer_m_s2 = measure(s.imu, trial.truth.acceleration_m_s2, s.sample_rate_hz, s.seed + 2);
  return trial;
}

}  // namespace heavekit::sim
