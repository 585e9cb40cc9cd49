#pragma once
// A simulated trial: a sea (optionally changing to another during the run), a vessel, an
// IMU, and the sampling. Named scenarios are documented in docs/simulation.md.
#include <cstdint>
#include <string>
#include <vector>

#include "design/spectral_cost.h"
#include "limit/wiener.h"
#include "sea/spectra.h"
#include "sea/synthesis.h"
#include "sim/imu.h"
#include "sim/vessel.h"

namespace heavekit::sim {

// The sea turns from the previous one (at first `Scenario::sea`) into `to` between start_s
// and start_s + duration_s,
// with power-complementary weights cos θ, sin θ (θ: 0 → π/2, C² in time), so that a
// change between equal spectra keeps the variance constant.
struct SeaStateChange {
  sea::SeaSpectrum to;
  double start_s = 1800.0;
  double duration_s = 300.0;
};

struct Scenario {
  std::string name = "custom";
  std::string description;
  sea::SeaSpectrum sea;
  std::vector<SeaStateChange> changes;  // in time order, not overlapping
  VesselResponse vessel;
  ImuModel imu;
  double duration_s = 3600.0;
  double sample_rate_hz = 100.0;
  std::uint64_t seed = 1;
  int components = 300;
  double omega_min_rad_s = 0.0, omega_max_rad_s = 0.0;  // synthesis band; 0: 0.35 / 4.8 × the peaks

  std::string validate() const;  // empty when valid, else a message naming field and value
  double band_low_rad_s() const;
  double band_high_rad_s() const;
};

// The names `scenario(name)` accepts, in the documented order.
const std::vector<std::string>& scenario_names();
// Throws std::invalid_argument naming the unknown scenario and the known ones.
Scenario scenario(const std::string& name);

// The heave the vessel makes in sea `s`: its spectrum's peak and amplitude √(2 m0).
struct HeaveTruth {
  double omega_p_rad_s = 0.0, amplitude_m = 0.0, hs_m = 0.0;
};
HeaveTruth heave_truth(const sea::SeaSpectrum& s, const VesselResponse& vessel, double lo, double hi);

// The scenario's first sea as the spectral cost sees it: heave spectrum S(ω)|RAO|² over the
// synthesis band, the IMU's σn², and the drift intensity the design assumes.
design::SpectralSea spectral_sea(const Scenario& s, double drift_m2_s5);

// The causal limit's inputs for the scenario's last sea (after any change): its heave
// spectrum over the synthesis band, the IMU's σn² (with quantization), bias walk and scale
// error, a constant bias to reject; no FIR check.
limit::LimitOptions limit_options(const Scenario& s);

// The true heave (and derivatives) and the IMU's samples of it.
struct Trial {
  sea::SeaRecord truth;
  std::vector<double> accelerometer_m_s2;
};
Trial run_trial(const Scenario& s);

}  // namespace heavekit::sim
