#include "limit/observer_check.h"

#include <cmath>
#include <complex>
#include <sstream>
#include <stdexcept>

#include "heavekit/runtime/spectrum_nodes.h"
#include "limit/wiener.h"

namespace heavekit::limit {

std::string ObserverCheckOptions::validate() const {
  std::ostringstream m;
  if (!heave_density) m << "heave_density is missing";
  else if (!(omega_p_rad_s > 0.01 && omega_p_rad_s < 20.0)) m << "omega_p_rad_s must be in (0.01, 20), got " << omega_p_rad_s;
  else if (!(band_low_rad_s > 0.0 && band_high_rad_s > band_low_rad_s && std::isfinite(band_high_rad_s)))
    m << "band must have 0 < low < high, got " << band_low_rad_s << ", " << band_high_rad_s;
  else if (!(sigma2 > 0.0 && sigma2 < 10.0)) m << "sigma2 must be in (0, 10), got " << sigma2;
  else if (!(sample_rate_hz >= 4.0 && sample_rate_hz <= 2000.0)) m << "sample_rate_hz must be in [4, 2000], got " << sample_rate_hz;
  else if (!(bias_walk_m2_s5 > 0.0 && bias_walk_m2_s5 < 1e-3)) m << "bias_walk_m2_s5 must be in (0, 1e-3), got " << bias_walk_m2_s5;
  else if (!(peak_scale >= 0.5 && peak_scale <= 2.0)) m << "peak_scale must be in [0.5, 2], got " << peak_scale;
  else if (!(variance_scale >= 0.01 && variance_scale <= 100.0)) m << "variance_scale must be in [0.01, 100], got " << variance_scale;
  else if (!(fit_evaluations >= 10 && fit_evaluations <= 10000)) m << "fit_evaluations must be in [10, 10000], got " << fit_evaluations;
  return m.str();
}

namespace {

using Complex = std::complex<double>;
constexpr std::size_t n = runtime::ObserverDesign::states;

}  // namespace

// G at z = e^{jωT}, by Gaussian elimination on the 13 × 13 complex system.
Complex observer_response(const runtime::ObserverDesign& d, double w, double T) {
  Complex a[n][n + 1];
  const Complex z_inv = std::polar(1.0, -w * T);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      double m = 0.0;  // ((I − K H) Φ)_ij
      for (std::size_t k = 0; k < n; ++k) m += ((i == k ? 1.0 : 0.0) - d.K(i, 0) * d.H(0, k)) * d.Phi(k, j);
      a[i][j] = Complex(i == j ? 1.0 : 0.0) - m * z_inv;
    }
    a[i][n] = d.K(i, 0);
  }
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t p = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
    for (std::size_t j = 0; j <= n; ++j) std::swap(a[c][j], a[p][j]);
    for (std::size_t r = 0; r < n; ++r)
      if (r != c) {
        const Complex f = a[r][c] / a[c][c];
        for (std::size_t j = c; j <= n; ++j) a[r][j] -= f * a[c][j];
      }
  }
  Complex g = 0.0;
  for (std::size_t i = 0; i < n; ++i) g += d.Cp(0, i) * a[i][n] / a[i][i];
  return g;
}

ObserverCheck check_observer(const ObserverCheckOptions& o) {
  if (const std::string m = o.validate(); !m.empty()) throw std::invalid_argument(m);
  ObserverCheck r;
  runtime::SpectrumNodes<runtime::observer_nodes> nodes;
  nodes.low_rad_s = 0.2 * o.omega_p_rad_s;
  nodes.high_rad_s = 6.0 * o.omega_p_rad_s;
  const auto density = o.heave_density;
  const double lo = o.band_low_rad_s, hi = o.band_high_rad_s;
  runtime::fill_log_nodes(nodes, [&](double w) { return w >= lo && w <= hi ? M_PI * density(w) : 0.0; });
  if (!(runtime::nodes_peak(nodes) > 0.0)) throw std::invalid_argument("heave_density: no heave on the fit's nodes (0.2–6 ωp within the band)");
  runtime::SeaModelFitter<runtime::observer_nodes> fitter;
  runtime::SeaModelFitOptions fit;
  fit.evaluations = o.fit_evaluations;
  const runtime::SeaModelFitResult fitted = fitter.fit(nodes, runtime::start_around_peak(o.omega_p_rad_s, runtime::nodes_peak(nodes)), fit);
  if (!std::isfinite(fitted.misfit)) throw std::runtime_error("the fit found no finite model");
  r.fit_rms_log_error = std::sqrt(fitted.misfit);
  r.model = fitted.model;
  const double log_scale = std::log(o.peak_scale);  // a model error, on purpose
  for (int k = 0; k < runtime::SeaModel::pairs; ++k) r.model.log_omega[k] += log_scale;
  r.model.log_omega_zero += log_scale;
  r.model.omega_lowpass *= o.peak_scale;
  r.model.log_gain += 0.5 * std::log(o.variance_scale);
  runtime::ObserverDesignOptions design;
  design.sample_rate_hz = o.sample_rate_hz;
  design.sigma2 = o.sigma2;
  design.bias_walk_m2_s5 = o.bias_walk_m2_s5;
  r.design = runtime::design_observer(r.model, design);
  if (!r.design.valid) throw std::runtime_error("the Riccati solve of the fitted model did not converge");
  r.own_rms_m = r.design.heave_sd_m;
  const double T = 1.0 / o.sample_rate_hz, a = std::log(0.005), b = std::log(M_PI * o.sample_rate_hz);
  const int points = 6000;
  double sea = 0.0, noise = 0.0;
  for (int i = 0; i < points; ++i) {
    const double w = std::exp(a + (b - a) * (i + 0.5) / points), dw = w * (b - a) / points;
    const Complex g = observer_response(r.design, w, T);
    if (w >= lo && w <= hi) sea += std::norm(1.0 + w * w * g) * density(w) * dw;
    noise += std::norm(g) * o.sigma2 / M_PI * dw;
  }
  r.missed_sea_rms_m = std::sqrt(sea);
  r.passed_noise_rms_m = std::sqrt(noise);
  r.actual_rms_m = std::sqrt(sea + noise);
  LimitOptions lim;
  lim.heave_density = density;
  lim.band_low_rad_s = lo;
  lim.band_high_rad_s = hi;
  lim.sigma2 = o.sigma2;
  lim.fir_check = false;
  lim.omega_max_rad_s = grid_omega_max(hi, lim.edge_taper);
  r.limit_rms_m = causal_limit(lim).causal_rms_m;
  return r;
}

}  // namespace heavekit::limit
