#include "design/spectral_cost.h"

#include <Eigen/Core>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <nlopt.hpp>
#include <sstream>
#include <unsupported/Eigen/AutoDiff>

#include "laws/drift.h"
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

using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 4, 1>>;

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

struct Problem {
  const SpectralSea* sea;
  const SpectralGrid* grid;
  const DesignOptions* options;
  double scale;
  int evaluations = 0;
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* p = static_cast<Problem*>(data);
  ++p->evaluations;
  AD u[4];
  for (unsigned i = 0; i < n; ++i) u[i] = AD(x[i], 4, static_cast<int>(i));
  AD E;
  if (!spectral_pole_zero_mse(u, *p->sea, *p->grid, p->options->zeta, E)) {
    if (grad) std::fill(grad, grad + n, 0.0);
    return 1e30;
  }
  if (grad)
    for (unsigned i = 0; i < n; ++i) grad[i] = E.derivatives()(static_cast<int>(i)) / p->scale;
  return E.value() / p->scale;
}

double band_gain(unsigned, const double* x, double* grad, void* data) {
  return band_gain_constraint(x, static_cast<Problem*>(data)->options->constraints.band_gain_min, grad);
}

}  // namespace

Design spectral_pole_zero_design(const SpectralSea& sea, const DesignOptions& options, SolveReport& report) {
  if (const std::string m = sea.validate(); !m.empty()) throw std::invalid_argument("spectral sea: " + m);
  const SpectralGrid grid = spectral_grid(sea);
  double m0 = 0.0;
  for (double w : grid.weight) m0 += w;
  const SeaState point{sea.omega_p_rad_s, std::sqrt(2.0 * m0), sea.sigma2, sea.drift_m2_s5};
  PoleZeroVariables lo, hi;
  variable_bounds(options.constraints, lo, hi);
  SolveReport warm_report;
  pole_zero_design(point, options, nullptr, warm_report);
  std::vector<PoleZeroVariables> starts = global_starts(point, options, &warm_report.variables);
  report = SolveReport{};
  report.evaluations = warm_report.evaluations;
  double best = INFINITY;
  const double scale = std::max(m0 * 1e-3, 1e-300);
  for (PoleZeroVariables u : starts) {
    for (int i = 0; i < 4; ++i) u[i] = std::clamp(u[i], lo[i], hi[i]);
    Problem problem{&sea, &grid, &options, scale};
    nlopt::opt opt(nlopt::LD_SLSQP, 4);
    opt.set_lower_bounds(std::vector<double>(lo.begin(), lo.end()));
    opt.set_upper_bounds(std::vector<double>(hi.begin(), hi.end()));
    opt.set_min_objective(objective, &problem);
    opt.add_inequality_constraint(band_gain, &problem, 1e-12);
    opt.set_ftol_rel(options.solver.relative_tolerance);
    opt.set_xtol_rel(1e-10);
    opt.set_maxeval(options.solver.max_evaluations);
    std::vector<double> x(u.begin(), u.end());
    double f = 0.0;
    std::string status = "ok";
    try {
      if (opt.optimize(x, f) == nlopt::MAXEVAL_REACHED) status = "max_evaluations";
    } catch (const nlopt::roundoff_limited&) {
      f = objective(4, x.data(), nullptr, &problem);
    } catch (const std::exception&) {
      status = "failed";
      f = objective(4, x.data(), nullptr, &problem);
    }
    report.evaluations += problem.evaluations;
    ++report.local_solves;
    if (f < best && band_gain_constraint(x.data(), options.constraints.band_gain_min, nullptr) <= 1e-9) {
      best = f;
      for (int i = 0; i < 4; ++i) report.variables[i] = x[static_cast<std::size_t>(i)];
      report.status = status;
    }
  }
  Design d = pole_zero_from_variables(point, options, report.variables);
  d.note = "minimizes the spectrum-weighted error (spectral_cost.h), not (31)";
  return d;
}

}  // namespace heavekit::design
