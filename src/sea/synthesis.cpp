#include "sea/synthesis.h"

#include <cmath>
#include <random>

namespace heavekit::sea {

std::vector<WaveComponent> draw_components(const std::function<double(double)>& spectrum, double lo, double hi,
                                           int count, std::uint64_t seed,
                                           const std::function<std::complex<double>(double)>& response) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double bin = (hi - lo) / count;
  std::vector<WaveComponent> c(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double omega = lo + bin * (static_cast<double>(i) + unit(rng));
    const std::complex<double> gain = response ? response(omega) : 1.0;
    c[i] = {std::abs(gain) * std::sqrt(2.0 * spectrum(omega) * bin), omega, 2.0 * M_PI * unit(rng) + std::arg(gain)};
  }
  return c;
}

SeaRecord evaluate(const std::vector<WaveComponent>& components, std::size_t n, double rate_hz) {
  // Each component as a rotating phasor z = a·e^{i(ωt+φ)}, advanced by one complex product
  // per sample and recomputed exactly every `exact_every` samples, so rounding cannot grow
  // (a sin/cos per component and sample is ten times slower).
  constexpr std::size_t exact_every = 1024;
  const std::size_t m = components.size();
  std::vector<double> re(m), im(m), step_re(m), step_im(m);
  for (std::size_t i = 0; i < m; ++i) {
    step_re[i] = std::cos(components[i].omega_rad_s / rate_hz);
    step_im[i] = std::sin(components[i].omega_rad_s / rate_hz);
  }
  SeaRecord r;
  r.sample_rate_hz = rate_hz;
  r.heave_m.resize(n);
  r.velocity_m_s.resize(n);
  r.acceleration_m_s2.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (k % exact_every == 0) {
      const double t = static_cast<double>(k) / rate_hz;
      for (std::size_t i = 0; i < m; ++i) {
        const double arg = components[i].omega_rad_s * t + components[i].phase_rad;
        re[i] = components[i].amplitude_m * std::cos(arg);
        im[i] = components[i].amplitude_m * std::sin(arg);
      }
    }
    double x = 0.0, v = 0.0, a = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const double w = components[i].omega_rad_s;
      x += im[i];
      v += w * re[i];
      a -= w * w * im[i];
      const double next_re = re[i] * step_re[i] - im[i] * step_im[i];
      im[i] = re[i] * step_im[i] + im[i] * step_re[i];
      re[i] = next_re;
    }
    r.heave_m[k] = x;
    r.velocity_m_s[k] = v;
    r.acceleration_m_s2[k] = a;
  }
  return r;
}

SeaRecord synthesize(const std::function<double(double)>& spectrum, double lo, double hi, double duration_s,
                     double rate_hz, std::uint64_t seed, int components) {
  return evaluate(draw_components(spectrum, lo, hi, components, seed),
                  static_cast<std::size_t>(duration_s * rate_hz), rate_hz);
}

}  // namespace heavekit::sea
