#include "sim/imu.h"

#include <cmath>
#include <random>

namespace heavekit::sim {

namespace {
std::string bad(const std::string& field, double value, const std::string& rule) {
  return "imu." + field + " must be " + rule + ", got " + std::to_string(value);
}
}  // namespace

std::string ImuModel::validate() const {
  if (!(gravity_m_s2 > 0.0 && gravity_m_s2 < 20.0)) return bad("gravity_m_s2", gravity_m_s2, "in (0, 20)");
  if (!std::isfinite(bias_m_s2) || std::fabs(bias_m_s2) > 5.0) return bad("bias_m_s2", bias_m_s2, "within ±5");
  if (!(bias_random_walk_m2_s5 >= 0.0 && std::isfinite(bias_random_walk_m2_s5)))
    return bad("bias_random_walk_m2_s5", bias_random_walk_m2_s5, ">= 0 and finite");
  if (!(sigma2_m2_s3 >= 0.0 && sigma2_m2_s3 <= 1.0)) return bad("sigma2_m2_s3", sigma2_m2_s3, "in [0, 1]");
  if (!(std::fabs(scale_error) < 0.5)) return bad("scale_error", scale_error, "within ±0.5");
  if (!(quantization_m_s2 >= 0.0 && quantization_m_s2 < 1.0)) return bad("quantization_m_s2", quantization_m_s2, "in [0, 1)");
  for (std::size_t i = 0; i < bias_steps.size(); ++i) {
    const std::string at = "bias_steps[" + std::to_string(i) + "]";
    if (!(bias_steps[i].t_s >= 0.0 && std::isfinite(bias_steps[i].t_s))) return bad(at + ".t_s", bias_steps[i].t_s, ">= 0 and finite");
    if (!(std::fabs(bias_steps[i].delta_m_s2) <= 5.0)) return bad(at + ".delta_m_s2", bias_steps[i].delta_m_s2, "within ±5");
    if (i > 0 && !(bias_steps[i].t_s > bias_steps[i - 1].t_s)) return bad(at + ".t_s", bias_steps[i].t_s, "after the step before");
  }
  return {};
}

std::vector<double> measure(const ImuModel& imu, const std::vector<double>& acceleration, double rate_hz,
                            std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double noise_sd = std::sqrt(imu.sigma2_m2_s3 * rate_hz);
  const double walk_sd = std::sqrt(imu.bias_random_walk_m2_s5 / rate_hz);
  double bias = imu.bias_m_s2;
  std::size_t next_step = 0;
  std::vector<double> a(acceleration.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (; next_step < imu.bias_steps.size() && static_cast<double>(k) >= imu.bias_steps[next_step].t_s * rate_hz; ++next_step)
      bias += imu.bias_steps[next_step].delta_m_s2;
    double sample = (1.0 + imu.scale_error) * (acceleration[k] + imu.gravity_m_s2) + bias + noise_sd * normal(rng);
    if (imu.quantization_m_s2 > 0.0) sample = imu.quantization_m_s2 * std::round(sample / imu.quantization_m_s2);
    a[k] = sample;
    bias += walk_sd * normal(rng);
  }
  return a;
}

}  // namespace heavekit::sim
