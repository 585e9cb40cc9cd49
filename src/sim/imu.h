#pragma once
// The vertical accelerometer after eq. (1), a_z = (1+ε)(p̈z + g) + b + n, with
//   b(t) = b0 + a random walk of intensity q_b [(m/s²)²/s]: b_{k+1} = b_k + √(q_b·Ts)·N(0,1),
//          + steps Δb at given times (a temperature shift, a mode change),
//   n    white, two-sided density σn² [(m/s²)²·s] (core/units.h): per-sample variance σn²·fs,
//   then quantized to steps of q [m/s²] (q = 0: none). (1)'s misalignment term m is left out:
//   the earth-frame vertical axis is assumed known, as in Sec. 2.
#include <cstdint>
#include <string>
#include <vector>

namespace heavekit::sim {

struct BiasStep {
  double t_s = 0.0;         // when [s]
  double delta_m_s2 = 0.0;  // by how much the bias jumps [m/s²]
};

struct ImuModel {
  double gravity_m_s2 = 9.80665;        // the true local g (the runtime subtracts its nominal)
  double bias_m_s2 = 0.0;               // b0, turn-on bias
  double bias_random_walk_m2_s5 = 0.0;  // q_b, bias random walk intensity
  double sigma2_m2_s3 = 1e-4;           // σn², white-noise density
  double scale_error = 0.0;             // ε
  double quantization_m_s2 = 0.0;       // q
  std::vector<BiasStep> bias_steps;     // in time order

  // Empty when valid, else a message naming the field and its value.
  std::string validate() const;
};

// The IMU's samples of the true vertical acceleration, sampled at sample_rate_hz.
std::vector<double> measure(const ImuModel& imu, const std::vector<double>& acceleration_m_s2, double sample_rate_hz,
                            std::uint64_t seed);

}  // namespace heavekit::sim
