#include "design/shaping_filter.h"

#include <cmath>
#include <nlopt.hpp>

#include "core/polynomial.h"
#include "variance/phillips.h"

namespace heavekit::design {
namespace {

constexpr int kPairs = 4;

struct Fit {
  std::vector<double> omega, weight, target;  // nodes, trapezoid weights in ω, Φp
  double target_square = 0.0, floor = 0.0, scale = 1.0;
};

std::vector<double> denominator(const double* x) {
  std::vector<double> d{1.0};
  for (int k = 0; k < kPairs; ++k) {
    const double w = std::exp(x[1 + k]), z = std::exp(x[1 + kPairs + k]);
    d = poly_multiply(d, std::vector<double>{1.0, 2.0 * z * w, w * w});
  }
  return d;
}

// K s³ (s² + 2 ζz ωz s + ωz²): a zero pair shapes the rise and the tail.
std::vector<double> numerator(const double* x) {
  const double K = std::exp(x[0]), w = std::exp(x[1 + 2 * kPairs]), z = std::exp(x[2 + 2 * kPairs]);
  return {K, 2.0 * z * w * K, w * w * K, 0.0, 0.0, 0.0};
}

TransferFunction filter_of(const double* x) { return TransferFunction(numerator(x), denominator(x)); }

double misfit(unsigned, const double* x, double*, void* data) {
  const auto* f = static_cast<const Fit*>(data);
  const std::vector<double> den = denominator(x), num = numerator(x);
  double sum = 0.0;
  for (std::size_t i = 0; i < f->omega.size(); ++i) {
    const double w = f->omega[i];
    double re = 0.0, im = 0.0, nr = 0.0, ni = 0.0;
    poly_eval_imag_axis(den, w, re, im);
    poly_eval_imag_axis(num, w, nr, ni);
    const double model = (nr * nr + ni * ni) / (re * re + im * im);
    // χ²-like: relative errors weighted by the spectrum, so the flanks (where a good heave
    // filter's residual lives) count, not only the peak.
    sum += f->weight[i] * (model - f->target[i]) * (model - f->target[i]) / (f->target[i] + f->floor);
  }
  return sum / f->scale;
}

}  // namespace

ShapingFilter fit_shaping_filter(const SpectralSea& sea) {
  if (const std::string m = sea.validate(); !m.empty()) throw std::invalid_argument("spectral sea: " + m);
  Fit fit;
  const int n = 3000;
  const double a = std::log(sea.band_low_rad_s), b = std::log(sea.band_high_rad_s);
  for (int i = 0; i < n; ++i) fit.omega.push_back(std::exp(a + (b - a) * i / (n - 1)));
  double m0 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double lo = i > 0 ? fit.omega[i - 1] : fit.omega[i], hi = i + 1 < n ? fit.omega[i + 1] : fit.omega[i];
    fit.weight.push_back(0.5 * (hi - lo));
    fit.target.push_back(M_PI * sea.heave_density(fit.omega[i]));
    fit.target_square += fit.weight.back() * fit.target.back() * fit.target.back();
    m0 += fit.weight.back() * sea.heave_density(fit.omega[i]);
  }
  const double wp = sea.omega_p_rad_s;
  double peak = 0.0;
  for (double t : fit.target) peak = std::max(peak, t);
  fit.floor = 1e-4 * peak;
  fit.scale = 0.0;
  for (std::size_t i = 0; i < fit.omega.size(); ++i) fit.scale += fit.weight[i] * fit.target[i];
  std::vector<double> x{0.0,           std::log(0.9 * wp), std::log(1.0 * wp), std::log(1.2 * wp), std::log(2.0 * wp),
                        std::log(0.08), std::log(0.05),    std::log(0.15),     std::log(0.5),      std::log(3.0 * wp),
                        std::log(0.5)};
  {  // scale K so the model matches the spectrum at its peak
    const TransferFunction f = filter_of(x.data());
    x[0] = 0.5 * std::log(M_PI * sea.heave_density(wp) / std::norm(f.at_frequency(wp)));
  }
  nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(x.size()));
  std::vector<double> lo(x.size()), hi(x.size());
  lo[0] = x[0] - 20.0, hi[0] = x[0] + 20.0;
  for (int k = 0; k < kPairs; ++k) {
    lo[1 + k] = std::log(sea.band_low_rad_s), hi[1 + k] = std::log(sea.band_high_rad_s);
    lo[1 + kPairs + k] = std::log(0.005), hi[1 + kPairs + k] = std::log(2.0);
  }
  lo[1 + 2 * kPairs] = std::log(0.1 * sea.band_low_rad_s), hi[1 + 2 * kPairs] = std::log(10.0 * sea.band_high_rad_s);
  lo[2 + 2 * kPairs] = std::log(0.005), hi[2 + 2 * kPairs] = std::log(2.0);
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_min_objective(misfit, &fit);
  opt.set_xtol_rel(1e-10);
  opt.set_ftol_rel(1e-14);
  opt.set_maxeval(20000);
  double f = 0.0;
  opt.set_maxeval(40000);
  try {
    opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    f = misfit(0, x.data(), nullptr, &fit);
  }
  ShapingFilter out;
  out.F = filter_of(x.data());
  {  // the plain relative RMS spectral error, as documented
    const std::vector<double> den = denominator(x.data()), num = numerator(x.data());
    double sum = 0.0;
    for (std::size_t i = 0; i < fit.omega.size(); ++i) {
      double re = 0.0, im = 0.0, nr = 0.0, ni = 0.0;
      poly_eval_imag_axis(den, fit.omega[i], re, im);
      poly_eval_imag_axis(num, fit.omega[i], nr, ni);
      const double d = (nr * nr + ni * ni) / (re * re + im * im) - fit.target[i];
      sum += fit.weight[i] * d * d;
    }
    out.spectrum_rel_rms_error = std::sqrt(sum / fit.target_square);
  }
  double fit_var = 0.0;
  const auto status = phillips_integral(out.F.denominator().coefficients(), out.F.numerator().coefficients(), fit_var);
  out.m0_fit = status == PhillipsStatus::ok ? fit_var : NAN;  // (1/2π)∫|F|² over all ω = ∫_0^∞ |F|²/π
  out.m0_true = m0;
  out.hs_rel_error = std::sqrt(out.m0_fit / m0) - 1.0;
  return out;
}

double shaped_wave_error(const TransferFunction& h, const ShapingFilter& s) {
  // 1 − s²H = (D − s²N)/D
  const std::vector<double>& num = h.numerator().coefficients();
  const std::vector<double>& den = h.denominator().coefficients();
  std::vector<double> e = den;
  std::vector<double> s2n = num;
  s2n.push_back(0.0);
  s2n.push_back(0.0);
  if (s2n.size() > e.size()) e.insert(e.begin(), s2n.size() - e.size(), 0.0);
  for (std::size_t i = 0; i < s2n.size(); ++i) e[e.size() - s2n.size() + i] -= s2n[i];
  double value = 0.0;
  const auto status = phillips_integral(poly_multiply(den, s.F.denominator().coefficients()),
                                        poly_multiply(e, s.F.numerator().coefficients()), value);
  return status == PhillipsStatus::ok && std::isfinite(value) ? value : INFINITY;
}

}  // namespace heavekit::design
