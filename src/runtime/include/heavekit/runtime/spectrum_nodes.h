#pragma once
// What the observer's fit (sea_model_fit.h) is given: a heave spectrum on log-spaced nodes,
// from the sea-state estimator's averaged acceleration spectrum, and the JONSWAP shape every
// cold fit starts from. Allocation-free and noexcept.
#include <cmath>
#include <complex>
#include <cstddef>

#include "heavekit/runtime/jonswap_density.h"
#include "heavekit/runtime/numbers.h"
#include "heavekit/runtime/sea_model_fit.h"
#include "heavekit/runtime/sea_state_estimator.h"

namespace heavekit::runtime {

inline constexpr std::size_t observer_nodes = 64;

template <class Density>
inline void fill_log_nodes(SpectrumNodes<observer_nodes>& nodes, Density density) noexcept {
  const double a = std::log(nodes.low_rad_s), b = std::log(nodes.high_rad_s);
  nodes.count = observer_nodes;
  for (std::size_t i = 0; i < observer_nodes; ++i) {
    const double w = std::exp(a + (b - a) * (double(i) + 0.5) / double(observer_nodes));
    nodes.omega[i] = w;
    nodes.weight[i] = std::exp(a + (b - a) * double(i + 1) / double(observer_nodes)) - std::exp(a + (b - a) * double(i) / double(observer_nodes));
    nodes.target[i] = density(w);
  }
}

inline double nodes_peak(const SpectrumNodes<observer_nodes>& nodes) noexcept {
  double p = 0.0;
  for (std::size_t i = 0; i < nodes.count; ++i) p = std::fmax(p, nodes.target[i]);
  return p;
}


// S_η on log nodes from the estimator's averaged acceleration spectrum: the anti-alias
// undone, σn²/π (one-sided) removed, ÷ ω⁴; Φ = π S_η.
template <class T, std::size_t N>
bool measured_nodes(const SeaStateEstimator<T, N>& estimator, double omega_p, double sigma2, double omega_min_rad_s,
                    SpectrumNodes<observer_nodes>& nodes) noexcept {
  const double dw = double(estimator.bin_width_rad_s()), dt = double(estimator.analysis_dt_s());
  const std::size_t length = estimator.spectrum_window_samples() ? estimator.spectrum_window_samples() : N;
  const double lowest = std::fmax(omega_min_rad_s, 6.0 * pi / (double(length) * dt));
  nodes.low_rad_s = std::fmax(lowest, 0.2 * omega_p);
  // To 10 ωp (at most 6 rad/s, under the 4-Hz Nyquist's 12.6): the fit sees where the sea
  // ends, not only its peak and flank. At 6 ωp the simulator's band edge (4.8 ωp) was 1.25×
  // inside the top node, and the model carried the sea on past it. Over constant-bias seeds
  // 1–12, × the realized limit: 1.187 → 1.175 on average (8 ωp 1.185, 12 ωp 1.180); the
  // flume replays unchanged (measured, 2026-12-22).
  nodes.high_rad_s = std::fmin(6.0, std::fmax(10.0 * omega_p, 3.0));
  if (!(nodes.high_rad_s > 2.0 * nodes.low_rad_s)) return false;
  const auto& S = estimator.acceleration_psd();
  const double noise = sigma2 / pi, a = std::log(nodes.low_rad_s), b = std::log(nodes.high_rad_s);
  nodes.count = observer_nodes;
  for (std::size_t i = 0; i < observer_nodes; ++i) {
    const double lo = std::exp(a + (b - a) * double(i) / double(observer_nodes)), hi = std::exp(a + (b - a) * double(i + 1) / double(observer_nodes));
    const double w = std::sqrt(lo * hi);
    nodes.omega[i] = w, nodes.weight[i] = hi - lo;
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t k = std::size_t(std::ceil(lo / dw)); double(k) * dw < hi && k < N / 2; ++k) sum += double(S[k]), ++count;
    double s_a;
    if (count) s_a = sum / double(count);
    else {  // a node narrower than a bin: between the two bins around it
      const double f = w / dw;
      const std::size_t k = std::size_t(f);
      if (k + 1 >= N / 2) return false;
      s_a = double(S[k]) + (f - double(k)) * (double(S[k + 1]) - double(S[k]));
    }
    const double l2 = std::norm(estimator.anti_alias_response(w));
    nodes.target[i] = pi * std::fmax(0.0, s_a / std::fmax(l2, 1e-6) - noise) / (w * w * w * w);
  }
  return nodes_peak(nodes) > 0.0;
}


// The JONSWAP shape at ωp = 1 rad/s fitted by the runtime's own fitter from the design's
// start with a generous budget: every cold fit starts from it, scaled to the measured peak.
inline SeaModel jonswap_shape(double gamma) noexcept {
  SpectrumNodes<observer_nodes> nodes;
  nodes.low_rad_s = 0.3, nodes.high_rad_s = 6.0;
  fill_log_nodes(nodes, [gamma](double w) { return jonswap_density(w, gamma, pi); });
  SeaModelFitter<observer_nodes> fitter;
  SeaModelFitOptions fo;
  fo.lowpass_ratio = 2.0;
  fo.evaluations = 400;
  fo.floor_fraction = 1e-7;
  // Once, at reset: from three starts (LM finds local minima; the design side's start alone
  // left the peak at half its height with the low-pass in, measured), the best kept.
  SeaModelFitResult best = fitter.fit(nodes, start_around_peak(1.0, nodes_peak(nodes)), fo);
  const double widths[2] = {0.7, 1.4};
  for (double width : widths) {
    SeaModel start = start_around_peak(1.0, nodes_peak(nodes));
    for (int k = 0; k < SeaModel::pairs; ++k) {
      start.log_omega[k] *= width;  // the pairs spread less or more about ωp = 1
      start.log_zeta[k] += std::log(width);
    }
    start.log_gain = 0.0;
    start.log_gain = 0.5 * std::log(nodes_peak(nodes) / start.power(1.0));
    const SeaModelFitResult r = fitter.fit(nodes, start, fo);
    if (r.misfit < best.misfit) best = r;
  }
  return best.model;
}

// jonswap_shape(3.3), the default γ, as this host's build computes it, in hexadecimal (exact):
// a controller then spends neither the three fits at start-up (about 10⁸ instructions in
// software double) nor their 10 kB of stack, and every platform starts from the same shape.
// tests/observer_test.cpp fails when it differs from jonswap_shape(3.3) by a bit.
inline SeaModel jonswap_shape_default() noexcept {
  SeaModel m;
  m.log_gain = 0x1.950fa944bbdcap+1;
  m.log_omega[0] = -0x1.57ff5963cea68p-2, m.log_zeta[0] = -0x1.9dcc840895e3fp+1;
  m.log_omega[1] = -0x1.576db01ddbe3ap-5, m.log_zeta[1] = -0x1.6d4e6fdb12889p+1;
  m.log_omega[2] = 0x1.0b6533747d4f2p-2, m.log_zeta[2] = -0x1.87ace3d8ba6d5p+0;
  m.log_omega[3] = 0x1.ab50bc73cbacap-1, m.log_zeta[3] = -0x1.7a75f3a2060c5p-1;
  m.log_omega[4] = 0x1.dcade41495057p+0, m.log_zeta[4] = -0x1.5f4fbca59abf5p-1;
  m.log_omega_zero = -0x1.b88dd196c0b2ap-1, m.log_zeta_zero = -0x1.9c041f7ed8d33p+0;
  m.omega_lowpass = 0x1.8p+3;
  return m;
}
inline SeaModel jonswap_shape_for(double gamma) noexcept { return gamma == 3.3 ? jonswap_shape_default() : jonswap_shape(gamma); }


}  // namespace heavekit::runtime
