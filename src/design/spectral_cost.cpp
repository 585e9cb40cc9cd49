#include "design/spectral_cost.h"

#include <Eigen/Core>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <sstream>
#include <unsupported/Eigen/AutoDiff>

#include "laws/drift.h"
#include "laws/lead_lag.h"
#include "laws/numeric.h"
#include "laws/zero_displacement.h"
#include "sea/spectra.h"
#include "variance/phillips.h"
#include "variance/variance.h"

namespace heavekit::design {

std::string SpectralSea::validate() const {
  std::ostringstream m;
  if (!heave_density) m << "heave_density must be set";
  else if (!(band_low_rad_s > 0 && band_high_rad_s > band_low_rad_s && std::isfinite(band_high_rad_s)))
    m << "band must satisfy 0 < low < high, got [" << band_low_rad_s << ", " << band_high_rad_s << "]";
  else if (!(omega_p_rad_s > 0 && std::isfinite(omega_p_rad_s))) m << "omega_p_rad_s must be finite and > 0, got " << omega_p_rad_s;
  else if (!(sigma2 > 0 && std::isfinite(sigma2))) m << "sigma2 must be finite and > 0, got " << sigma2;
  else if (!(drift_m2_s5 >= 0 && std::isfinite(drift_m2_s5))) m << "drift_m2_s5 must be finite and >= 0, got " << drift_m2_s5;
  return m.str();
}

SpectralError spectral_error(const TransferFunction& h, const SpectralSea& sea) {
  SpectralError e;
  const VarianceResult noise = noise_variance(h, sea.sigma2, VarianceMethod::analytic);
  const VarianceResult drift = drift_variance(h, sea.drift_m2_s5, VarianceMethod::analytic);
  if (!noise.ok() || !drift.ok()) return e;
  auto integrand = [&](double w) { return std::norm(1.0 + w * w * h.at_frequency(w)) * sea.heave_density(w); };
  // Split at the peak so the narrow JONSWAP peak is resolved.
  const double mid = std::clamp(sea.omega_p_rad_s, sea.band_low_rad_s, sea.band_high_rad_s);
  using GK = boost::math::quadrature::gauss_kronrod<double, 61>;
  e.wave_m2 = (mid > sea.band_low_rad_s ? GK::integrate(integrand, sea.band_low_rad_s, mid, 15, 1e-12) : 0.0) +
              GK::integrate(integrand, mid, sea.band_high_rad_s, 15, 1e-12);
  e.noise_m2 = noise.value;
  e.drift_m2 = drift.value;
  e.ok = std::isfinite(e.total_m2());
  return e;
}

SpectralGrid spectral_grid(const SpectralSea& sea, int panels) {
  using G = boost::math::quadrature::gauss<double, 8>;
  SpectralGrid g;
  // Panels uniform in log ω: the spectrum's peak and its ω⁻⁵ tail both get resolution.
  const double a = std::log(sea.band_low_rad_s), b = std::log(sea.band_high_rad_s), h = (b - a) / panels;
  for (int p = 0; p < panels; ++p) {
    const double c = a + (p + 0.5) * h;
    auto add = [&](double x, double weight) {
      const double w = std::exp(c + 0.5 * h * x);
      g.omega.push_back(w);
      g.weight.push_back(weight * 0.5 * h * w * sea.heave_density(w));  // dω = ω d(ln ω)
    };
    for (std::size_t i = 0; i < G::abscissa().size(); ++i) {
      add(G::abscissa()[i], G::weights()[i]);
      if (G::abscissa()[i] != 0.0) add(-G::abscissa()[i], G::weights()[i]);
    }
  }
  return g;
}

namespace {

template <class T>
bool spectral_pole_zero_mse(const T* u, const SpectralSea& sea, const SpectralGrid& grid, double zeta, T& out) {
  const T omega_c = T(exp(u[0]) * sea.omega_p_rad_s);
  std::vector<T> num, den;
  pole_zero_coefficients(omega_c, u[1], T(u[2] * omega_c), T(u[3] * omega_c), T(zeta), num, den);
  T noise, drift(0.0);
  if (phillips_integral(den, num, noise) != PhillipsStatus::ok) return false;
  if (sea.drift_m2_s5 > 0.0) {
    const std::vector<T> integrated(num.begin(), num.end() - 1);
    if (phillips_integral(den, integrated, drift) != PhillipsStatus::ok) return false;
  }
  T wave(0.0);
  for (std::size_t i = 0; i < grid.omega.size(); ++i) {
    const T w(grid.omega[i]);
    T nr, ni, dr, di;
    poly_eval_imag_axis(num, w, nr, ni);
    poly_eval_imag_axis(den, w, dr, di);
    const T er = T(dr + w * w * nr), ei = T(di + w * w * ni);
    wave += grid.weight[i] * (er * er + ei * ei) / (dr * dr + di * di);
  }
  out = wave + sea.sigma2 * noise + sea.drift_m2_s5 * drift;
  return true;
}

}  // namespace

PoleZeroVariables spectral_pole_zero_from(const SpectralSea& sea, const SpectralGrid& grid, const DesignOptions& options,
                                          const std::vector<PoleZeroVariables>& starts, SolveReport& report) {
  double m0 = 0.0;
  for (double w : grid.weight) m0 += w;
  const std::function<bool(const PoleZeroAD*, PoleZeroAD&)> cost = [&](const PoleZeroAD* v, PoleZeroAD& E) {
    return spectral_pole_zero_mse(v, sea, grid, options.zeta, E);
  };
  PoleZeroVariables best_u{};
  double best = INFINITY;
  for (PoleZeroVariables u : starts) {
    const LocalSolve r = solve_pole_zero_local(cost, std::max(m0 * 1e-3, 1e-300), options, u);
    report.evaluations += r.evaluations;
    ++report.local_solves;
    if (r.value < best && band_gain_constraint(u.data(), options.constraints.band_gain_min, nullptr) <= 1e-9) {
      best = r.value;
      best_u = u;
      report.status = r.status;
    }
  }
  report.variables = best_u;
  return best_u;
}

namespace {
SeaState point_of(const SpectralSea& sea, const SpectralGrid& grid) {
  double m0 = 0.0;
  for (double w : grid.weight) m0 += w;
  return {sea.omega_p_rad_s, std::sqrt(2.0 * m0), sea.sigma2, sea.drift_m2_s5};
}
}  // namespace

Design spectral_pole_zero_design(const SpectralSea& sea, const DesignOptions& options, SolveReport& report) {
  if (const std::string m = sea.validate(); !m.empty()) throw std::invalid_argument("spectral sea: " + m);
  const SpectralGrid grid = spectral_grid(sea);
  const SeaState point = point_of(sea, grid);
  SolveReport warm_report;
  pole_zero_design(point, options, nullptr, warm_report);
  report = SolveReport{};
  report.evaluations = warm_report.evaluations;
  const PoleZeroVariables u =
      spectral_pole_zero_from(sea, grid, options, global_starts(point, options, &warm_report.variables), report);
  Design d = pole_zero_from_variables(point, options, u);
  d.note = "minimizes the spectrum-weighted error (spectral_cost.h), not (31)";
  return d;
}

SpectralSea table_point_sea(const SeaState& point, double gamma) {
  SpectralSea sea;
  const double hs = 2.0 * std::sqrt(2.0) * point.amplitude_m, wp = point.omega_p_rad_s;
  sea.heave_density = [hs, wp, gamma](double w) { return sea::jonswap(w, hs, wp, gamma); };
  sea.band_low_rad_s = 0.35 * wp;
  sea.band_high_rad_s = 4.8 * wp;
  sea.omega_p_rad_s = wp;
  sea.sigma2 = point.sigma2;
  sea.drift_m2_s5 = point.drift_m2_s5;
  return sea;
}

SpectralGrid variant_grid(const SpectralSea& sea) { return spectral_grid(sea, 48); }

SpectralDesigns spectral_designs_from(const SpectralSea& sea, const SeaState& point, const DesignOptions& options,
                                      const PoleZeroVariables& u) {
  const SpectralGrid grid = variant_grid(sea);
  // Raw Phillips integrals (the designs are stable by construction; a failure gives +inf).
  auto error_of = [&](const TransferFunction& h) -> double {
    const std::vector<double>& num = h.numerator().coefficients();
    const std::vector<double>& den = h.denominator().coefficients();
    double noise = 0.0, drift = 0.0;
    if (phillips_integral(den, num, noise) != PhillipsStatus::ok) return INFINITY;
    if (sea.drift_m2_s5 > 0.0) {
      if (num.empty() || num.back() != 0.0) return INFINITY;
      const std::vector<double> integrated(num.begin(), num.end() - 1);
      if (phillips_integral(den, integrated, drift) != PhillipsStatus::ok) return INFINITY;
    }
    double wave = 0.0;
    for (std::size_t i = 0; i < grid.omega.size(); ++i)
      wave += grid.weight[i] * std::norm(1.0 + grid.omega[i] * grid.omega[i] * h.at_frequency(grid.omega[i]));
    return wave + sea.sigma2 * noise + sea.drift_m2_s5 * drift;
  };
  const double wp = sea.omega_p_rad_s, lo = options.constraints.omega_c_ratio_min * wp,
               hi = options.constraints.omega_c_ratio_max * wp;
  auto lead_lag_of = [&](double wc) {
    const laws::LeadLagParameters vw = laws::lead_lag_parameters_as_printed(wc, wp);
    return LeadLagFilter{wc, vw.v, vw.w_rad_s, options.zeta};
  };
  SpectralDesigns out;
  // The settling time and the Lyapunov cross-check (an ODE run of 40 000 samples, most of a
  // point's cost) only for pole-zero, the variant a user would ship.
  auto finish = [&](Design& d, bool full) {
    evaluate_design(d, point, options, full);
    d.spectral_rms_m = std::sqrt(error_of(d.transfer_function(options.zeta)));
    d.note = "minimizes the spectrum-weighted error (spectral_cost.h)";
  };
  // A log scan of the cutoff's range, then Brent around the best: fewer points than
  // laws::minimize_on_log_interval, the range being the constraints' ωc/ωp bounds.
  auto minimize = [&](const std::function<double(double)>& f) {
    const int n = 32;
    const double span = std::log(hi / lo);
    int best = 0;
    double best_value = INFINITY;
    for (int i = 0; i <= n; ++i)
      if (const double v = f(lo * std::exp(span * i / n)); v < best_value) best_value = v, best = i;
    const double a = std::log(lo) + span * std::max(best - 1, 0) / n, b = std::log(lo) + span * std::min(best + 1, n) / n;
    return std::exp(boost::math::tools::brent_find_minima([&](double x) { return f(std::exp(x)); }, a, b, 30).first);
  };
  out.standard.family = Family::standard;
  out.standard.omega_c_rad_s = minimize([&](double wc) { return error_of(transfer_function(StandardFilter{wc, options.zeta})); });
  out.standard.zero_rad_s = out.standard.pole_rad_s = -out.standard.omega_c_rad_s;
  finish(out.standard, false);
  out.lead_lag.family = Family::lead_lag;
  out.lead_lag.omega_c_rad_s = minimize([&](double wc) { return error_of(transfer_function(lead_lag_of(wc))); });
  const LeadLagFilter ll = lead_lag_of(out.lead_lag.omega_c_rad_s);
  out.lead_lag.v = ll.v;
  out.lead_lag.w_rad_s = ll.w_rad_s;
  out.lead_lag.gain = ll.v;
  out.lead_lag.zero_rad_s = -ll.w_rad_s;
  out.lead_lag.pole_rad_s = -ll.v * ll.w_rad_s;
  out.lead_lag.admissible = false;  // v < 0, as for (22): outside the pole-zero bounds
  finish(out.lead_lag, false);
  out.zero_displacement.family = Family::zero_displacement;
  out.zero_displacement.omega_c_rad_s = minimize(
      [&](double wc) { return error_of(transfer_function(ZeroDisplacementFilter{wc, laws::zd_optimal_a(wc, wp), options.zeta})); });
  out.zero_displacement.a_rad_s = laws::zd_optimal_a(out.zero_displacement.omega_c_rad_s, wp);
  finish(out.zero_displacement, false);
  out.pole_zero.family = Family::pole_zero;
  out.pole_zero.omega_c_rad_s = std::exp(u[0]) * wp;
  out.pole_zero.gain = u[1];
  out.pole_zero.zero_rad_s = u[2] * out.pole_zero.omega_c_rad_s;
  out.pole_zero.pole_rad_s = u[3] * out.pole_zero.omega_c_rad_s;
  finish(out.pole_zero, true);
  return out;
}

}  // namespace heavekit::design
