#include "sea/synthesis.h"

#include <cmath>
#include <random>

namespace heavekit::sea {

SeaRecord synthesize(const std::function<double(double)>& spectrum, double lo, double hi, double duration_s,
                     double rate_hz, std::uint64_t seed, int components) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double bin = (hi - lo) / components;
  std::vector<double> omega(static_cast<std::size_t>(components)), amp(omega.size()), phase(omega.size());
  for (std::size_t i = 0; i < omega.size(); ++i) {
    omega[i] = lo + bin * (static_cast<double>(i) + unit(rng));
    amp[i] = std::sqrt(2.0 * spectrum(omega[i]) * bin);
    phase[i] = 2.0 * M_PI * unit(rng);
  }
  SeaRecord r;
  r.sample_rate_hz = rate_hz;
  const std::size_t n = static_cast<std::size_t>(duration_s * rate_hz);
  r.heave_m.resize(n);
  r.velocity_m_s.resize(n);
  r.acceleration_m_s2.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    double x = 0.0, v = 0.0, a = 0.0;
    for (std::size_t i = 0; i < omega.size(); ++i) {
      const double arg = omega[i] * t + phase[i], s = std::sin(arg), c = std::cos(arg);
      x += amp[i] * s;
      v += amp[i] * omega[i] * c;
      a -= amp[i] * omega[i] * omega[i] * s;
    }
    r.heave_m[k] = x;
    r.velocity_m_s[k] = v;
    r.acceleration_m_s2[k] = a;
  }
  return r;
}

}  // namespace heavekit::sea
