#include "design/higher_order.h"

#include <cmath>
#include <nlopt.hpp>
#include <sstream>

#include "core/polynomial.h"
#include "variance/phillips.h"

namespace heavekit::design {

std::string HigherOrderOptions::validate() const {
  std::ostringstream m;
  if (order != 6 && order != 8 && order != 10) m << "order must be 6, 8 or 10, got " << order;
  else if (!(slowest_pole_rad_s >= 0.0 && std::isfinite(slowest_pole_rad_s)))
    m << "slowest_pole_rad_s must be finite and >= 0, got " << slowest_pole_rad_s;
  else if (!(damping_min > 0.0 && damping_min < 1.0)) m << "damping_min must be in (0, 1), got " << damping_min;
  else if (max_evaluations < 10 || max_evaluations > 1000000) m << "max_evaluations must be in [10, 1e6], got " << max_evaluations;
  return m.str();
}

namespace {

struct Model {
  int pairs;
  double sigma_min, nu_scale;  // ν = σ · nu_scale · logistic(y)
  const SpectralSea* sea;
  const SpectralGrid* grid;
  double scale;
  int evaluations = 0;
};

template <class T>
void polynomials(const Model& m, const T* x, std::vector<T>& num, std::vector<T>& den) {
  using std::exp;
  den = {T(1.0)};
  for (int k = 0; k < m.pairs; ++k) {
    const T sigma = T(m.sigma_min + exp(x[1 + 2 * k]));
    const T nu = T(sigma * m.nu_scale / (1.0 + exp(-x[2 + 2 * k])));
    den = poly_multiply(den, std::vector<T>{T(1.0), T(2.0 * sigma), T(sigma * sigma + nu * nu)});
  }
  num = {T(exp(x[0]))};
  for (int j = 0; j < m.pairs - 2; ++j) {
    const int i = 1 + 2 * m.pairs + 2 * j;
    num = poly_multiply(num, std::vector<T>{T(1.0), x[i], T(exp(x[i + 1]))});
  }
  num.push_back(T(0.0));
  num.push_back(T(0.0));  // the double zero at the origin
}

template <class T>
bool error_of(const Model& m, const T* x, T& out) {
  std::vector<T> num, den;
  polynomials(m, x, num, den);
  T noise, drift(0.0);
  if (phillips_integral(den, num, noise) != PhillipsStatus::ok) return false;
  if (m.sea->drift_m2_s5 > 0.0) {
    const std::vector<T> integrated(num.begin(), num.end() - 1);
    if (phillips_integral(den, integrated, drift) != PhillipsStatus::ok) return false;
  }
  T wave(0.0);
  for (std::size_t i = 0; i < m.grid->omega.size(); ++i) {
    const T w(m.grid->omega[i]);
    T nr, ni, dr, di;
    poly_eval_imag_axis(num, w, nr, ni);
    poly_eval_imag_axis(den, w, dr, di);
    const T er = T(dr + w * w * nr), ei = T(di + w * w * ni);
    wave += m.grid->weight[i] * (er * er + ei * ei) / (dr * dr + di * di);
  }
  out = wave + m.sea->sigma2 * noise + m.sea->drift_m2_s5 * drift;
  return true;
}

double objective(unsigned, const double* x, double*, void* data) {
  auto* m = static_cast<Model*>(data);
  ++m->evaluations;
  double E = 0.0;
  return error_of(*m, x, E) ? E / m->scale : 1e30;
}

}  // namespace

HigherOrderDesign higher_order_design(const SpectralSea& sea, const DesignOptions& options, const HigherOrderOptions& ho) {
  if (const std::string e = ho.validate(); !e.empty()) throw std::invalid_argument("higher order: " + e);
  SolveReport pz_report;
  const Design pz = spectral_pole_zero_design(sea, options, pz_report);
  const double wc = pz.omega_c_rad_s, p = pz.pole_rad_s, z = pz.zero_rad_s, zeta = options.zeta;
  Model m{ho.order / 2, ho.slowest_pole_rad_s > 0.0 ? ho.slowest_pole_rad_s : options.constraints.pole_ratio_min * wc,
          std::sqrt(1.0 / (ho.damping_min * ho.damping_min) - 1.0), &sea, nullptr, 1.0};
  m.sigma_min = std::min(m.sigma_min, std::min(-p, zeta * wc)) * (1.0 - 1e-9);  // the start must be admissible
  const SpectralGrid grid = spectral_grid(sea);
  m.grid = &grid;
  // The exact embedding of the pole-zero start (see the header).
  auto pair = [&](double sigma, double nu, std::vector<double>& x) {
    x.push_back(std::log(sigma - m.sigma_min));
    const double r = nu / (sigma * m.nu_scale);  // logistic(y) = r
    // A real double pole (r = 0) starts slightly split: at logistic(y) → 0 the pair's ν has
    // no gradient, and the optimizer would never move it.
    x.push_back(r <= 0.0 ? -6.0 : std::log(r / (1.0 - r)));
  };
  std::vector<double> x{std::log(pz.gain)};
  const double nu_c = wc * std::sqrt(1.0 - zeta * zeta);
  pair(zeta * wc, nu_c, x);
  pair(zeta * wc, nu_c, x);
  pair(-p, 0.0, x);  // (s − p)²: the real pole doubled
  std::vector<std::pair<double, double>> extra;
  for (int k = 3; k < m.pairs; ++k) {
    const double sigma = (2.0 + k) * m.sigma_min, nu = sigma;
    pair(sigma, nu, x);
    extra.push_back({2.0 * sigma, sigma * sigma + nu * nu});
  }
  x.push_back(-(z + p));  // (s − z)(s − p): the pole-zero's zero, and the doubled pole cancelled
  x.push_back(std::log(std::max(z * p, 1e-300)));
  for (const auto& [c, d] : extra) {
    x.push_back(c);
    x.push_back(std::log(d));
  }
  const unsigned n = static_cast<unsigned>(x.size());
  double start = 0.0;
  if (!error_of(m, x.data(), start)) throw std::runtime_error("higher order: the embedded pole-zero start is not stable");
  m.scale = start;
  std::vector<double> lo(n), hi(n);
  lo[0] = std::log(options.constraints.gain_min), hi[0] = std::log(options.constraints.gain_max);
  for (int k = 0; k < m.pairs; ++k) {
    lo[1 + 2 * k] = -60.0, hi[1 + 2 * k] = std::log(20.0 * sea.omega_p_rad_s);
    lo[2 + 2 * k] = -40.0, hi[2 + 2 * k] = 40.0;
  }
  for (int j = 0; j < m.pairs - 2; ++j) {
    const int i = 1 + 2 * m.pairs + 2 * j;
    lo[i] = -100.0 * sea.omega_p_rad_s, hi[i] = 100.0 * sea.omega_p_rad_s;
    lo[i + 1] = std::log(1e-300), hi[i + 1] = std::log(400.0 * sea.omega_p_rad_s * sea.omega_p_rad_s);
  }
  for (unsigned i = 0; i < n; ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
  // Derivative-free (BOBYQA): 9 to 17 variables, each evaluation some 30 µs.
  nlopt::opt opt(nlopt::LN_BOBYQA, n);
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_min_objective(objective, &m);
  opt.set_ftol_rel(1e-12);
  opt.set_xtol_rel(1e-10);
  opt.set_maxeval(ho.max_evaluations);
  double f = 0.0;
  const std::vector<double> embedded = x;
  for (int round = 0; round < 3; ++round) {  // restarts: BOBYQA's trust region shrinks for good
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {
      // roundoff: x holds the best point NLopt had
    }
  }
  HigherOrderDesign out;
  double E = 0.0;
  if (!error_of(m, x.data(), E) || !(E <= start)) {  // never worse than the pole-zero start
    x = embedded;
    error_of(m, x.data(), E);
  }
  std::vector<double> num, den;
  polynomials(m, x.data(), num, den);
  out.h = TransferFunction(num, den);
  out.spectral_rms_m = std::sqrt(E);
  out.start_rms_m = std::sqrt(start);
  out.evaluations = m.evaluations;
  out.variables = x;
  // From the parameters, not from the roots: a near-double pair's roots are ill-conditioned.
  out.slowest_pole_rad_s = INFINITY;
  out.smallest_damping = INFINITY;
  for (int k = 0; k < m.pairs; ++k) {
    const double sigma = m.sigma_min + std::exp(x[1 + 2 * k]);
    const double nu = sigma * m.nu_scale / (1.0 + std::exp(-x[2 + 2 * k]));
    out.slowest_pole_rad_s = std::min(out.slowest_pole_rad_s, sigma);
    out.smallest_damping = std::min(out.smallest_damping, sigma / std::hypot(sigma, nu));
  }
  return out;
}

}  // namespace heavekit::design
