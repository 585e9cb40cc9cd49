#include "design/higher_order.h"

#include <algorithm>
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
  else if (rounds < 1 || rounds > 10) m << "rounds must be in [1, 10], got " << rounds;
  else if (panels < 8 || panels > 1000) m << "panels must be in [8, 1000], got " << panels;
  else if (!(error_gain_max >= 1.0)) m << "error_gain_max must be >= 1, got " << error_gain_max;
  return m.str();
}

TransferFunction HigherOrderFilter::transfer_function() const {
  std::vector<double> num{gain}, den{1.0};
  for (std::size_t k = 0; k < pole_omega_rad_s.size(); ++k) {
    const double w = pole_omega_rad_s[k];
    den = poly_multiply(den, std::vector<double>{1.0, 2.0 * pole_zeta[k] * w, w * w});
  }
  for (std::size_t j = 0; j < zero_c_rad_s.size(); ++j)
    num = poly_multiply(num, std::vector<double>{1.0, zero_c_rad_s[j], zero_d_rad2_s2[j]});
  num.push_back(0.0);
  num.push_back(0.0);
  return TransferFunction(num, den);
}

HigherOrderFilter HigherOrderFilter::scaled(double lambda) const {
  HigherOrderFilter f = *this;
  for (double& w : f.pole_omega_rad_s) w *= lambda;
  for (double& c : f.zero_c_rad_s) c *= lambda;
  for (double& d : f.zero_d_rad2_s2) d *= lambda * lambda;
  return f;
}

namespace {

struct Model {
  int pairs;
  double sigma_min, nu_scale;  // ν = σ · nu_scale · logistic(y)
  const SpectralSea* sea;
  const SpectralGrid* grid;
  double scale;
  int evaluations = 0;
  std::vector<double> gain_omega;  // where the error gain is capped
  double gain_cap = INFINITY;
};

// The largest error gain |1 − (iω)² H(iω)| over m.gain_omega, and the penalty for
// exceeding the cap: Σ (|g|/cap − 1)₊².
void error_gain(const Model& m, const std::vector<double>& num, const std::vector<double>& den, double& peak, double& excess) {
  peak = 0.0, excess = 0.0;
  for (double w : m.gain_omega) {
    double nr, ni, dr, di;
    poly_eval_imag_axis(num, w, nr, ni);
    poly_eval_imag_axis(den, w, dr, di);
    const double g = std::hypot(dr + w * w * nr, di + w * w * ni) / std::hypot(dr, di);
    peak = std::max(peak, g);
    if (g > m.gain_cap) excess += (g / m.gain_cap - 1.0) * (g / m.gain_cap - 1.0);
  }
}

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
bool error_of_polynomials(const Model& m, const std::vector<T>& num, const std::vector<T>& den, T& out) {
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

template <class T>
bool error_of(const Model& m, const T* x, T& out) {
  std::vector<T> num, den;
  polynomials(m, x, num, den);
  return error_of_polynomials(m, num, den, out);
}

double higher_order_objective(unsigned, const double* x, double*, void* data) {
  auto* m = static_cast<Model*>(data);
  ++m->evaluations;
  std::vector<double> num, den;
  polynomials(*m, x, num, den);
  double E = 0.0;
  if (!error_of_polynomials(*m, num, den, E)) return 1e30;
  double peak = 0.0, excess = 0.0;
  error_gain(*m, num, den, peak, excess);
  return E / m->scale + 1e3 * excess;  // a penalty stiff enough to hold the cap within 0.1 %
}

}  // namespace

HigherOrderDesign higher_order_design(const SpectralSea& sea, const DesignOptions& options, const HigherOrderOptions& ho,
                                      const HigherOrderFilter* warm_start) {
  if (const std::string e = ho.validate(); !e.empty()) throw std::invalid_argument("higher order: " + e);
  if (warm_start && warm_start->order() != ho.order) throw std::invalid_argument("higher order: the warm start has another order");
  SolveReport pz_report;
  const Design pz = spectral_pole_zero_design(sea, options, pz_report);
  const double wc = pz.omega_c_rad_s, p = pz.pole_rad_s, z = pz.zero_rad_s, zeta = options.zeta;
  Model m{ho.order / 2, ho.slowest_pole_rad_s > 0.0 ? ho.slowest_pole_rad_s : options.constraints.pole_ratio_min * wc,
          std::sqrt(1.0 / (ho.damping_min * ho.damping_min) - 1.0), &sea, nullptr, 1.0, 0, {}, INFINITY};
  m.sigma_min = std::min(m.sigma_min, std::min(-p, zeta * wc)) * (1.0 - 1e-9);  // the start must be admissible
  const SpectralGrid grid = spectral_grid(sea, ho.panels);
  m.grid = &grid;
  for (int i = 0; i < 96; ++i) m.gain_omega.push_back(sea.omega_p_rad_s * 0.02 * std::pow(2500.0, i / 95.0));
  auto pair = [&](double sigma, double nu, std::vector<double>& x) {
    x.push_back(std::log(std::max(sigma - m.sigma_min, 1e-12 * m.sigma_min)));
    const double r = std::min(nu / (sigma * m.nu_scale), 1.0 - 1e-12);  // logistic(y) = r
    // A real double pole (r = 0) starts slightly split: at logistic(y) → 0 the pair's ν has
    // no gradient, and the optimizer would never move it.
    x.push_back(r <= 0.0 ? -6.0 : std::max(std::log(r / (1.0 - r)), -6.0));
  };
  // The exact embedding of the pole-zero start (see the header).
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
  HigherOrderDesign out;
  double start = 0.0;
  if (!error_of(m, x.data(), start)) throw std::runtime_error("higher order: the embedded pole-zero start is not stable");
  const double embedded_E = start;
  m.scale = start;
  {  // the cap, or the start's own peak if that is higher: the start stays admissible
    std::vector<double> num, den;
    polynomials(m, x.data(), num, den);
    double peak = 0.0, excess = 0.0;
    error_gain(m, num, den, peak, excess);
    m.gain_cap = std::max(ho.error_gain_max, peak * (1.0 + 1e-9));
    out.error_gain_cap = m.gain_cap;
  }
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
  const std::vector<double> embedded = x;
  if (warm_start) {  // the neighbour's optimum, moved inside this point's bounds
    std::vector<double> w{std::log(warm_start->gain)};
    for (int k = 0; k < m.pairs; ++k) {
      const double om = warm_start->pole_omega_rad_s[k], zk = warm_start->pole_zeta[k];
      const double sigma = std::max(zk * om, m.sigma_min * (1.0 + 1e-6));
      pair(sigma, om * std::sqrt(std::max(0.0, 1.0 - zk * zk)) * sigma / (zk * om), w);
    }
    for (int j = 0; j < m.pairs - 2; ++j) {
      w.push_back(warm_start->zero_c_rad_s[j]);
      w.push_back(std::log(warm_start->zero_d_rad2_s2[j]));
    }
    for (unsigned i = 0; i < n; ++i) w[i] = std::clamp(w[i], lo[i], hi[i]);
    if (higher_order_objective(n, w.data(), nullptr, &m) < higher_order_objective(n, x.data(), nullptr, &m)) {
      x = w;
      out.warm_start_used = true;
    }
  }
  // Derivative-free (BOBYQA): 9 to 17 variables, each evaluation some 30 µs.
  nlopt::opt opt(nlopt::LN_BOBYQA, n);
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_min_objective(higher_order_objective, &m);
  opt.set_ftol_rel(1e-12);
  opt.set_xtol_rel(1e-10);
  opt.set_maxeval(ho.max_evaluations);
  double f = 0.0;
  for (int round = 0; round < ho.rounds; ++round) {
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {
      // roundoff: x holds the best point NLopt had
    }
  }
  double E = 0.0;
  if (!error_of(m, x.data(), E) || !(higher_order_objective(n, x.data(), nullptr, &m) <= higher_order_objective(n, embedded.data(), nullptr, &m))) {
    x = embedded;  // never worse than the pole-zero start
    error_of(m, x.data(), E);
  }
  {
    std::vector<double> num, den;
    polynomials(m, x.data(), num, den);
    double excess = 0.0;
    error_gain(m, num, den, out.peak_error_gain, excess);
  }
  HigherOrderFilter& h = out.filter;
  h.gain = std::exp(x[0]);
  std::vector<std::pair<double, double>> poles;  // (ω, ζ)
  out.slowest_pole_rad_s = INFINITY;
  out.smallest_damping = INFINITY;
  for (int k = 0; k < m.pairs; ++k) {
    // From the parameters, not from the roots: a near-double pair's roots are ill-conditioned.
    const double sigma = m.sigma_min + std::exp(x[1 + 2 * k]);
    const double nu = sigma * m.nu_scale / (1.0 + std::exp(-x[2 + 2 * k]));
    poles.push_back({std::hypot(sigma, nu), sigma / std::hypot(sigma, nu)});
    out.slowest_pole_rad_s = std::min(out.slowest_pole_rad_s, sigma);
    out.smallest_damping = std::min(out.smallest_damping, sigma / std::hypot(sigma, nu));
  }
  std::sort(poles.begin(), poles.end());
  std::vector<std::pair<double, double>> zeros;  // (d, c)
  for (int j = 0; j < m.pairs - 2; ++j) zeros.push_back({std::exp(x[2 + 2 * m.pairs + 2 * j]), x[1 + 2 * m.pairs + 2 * j]});
  std::sort(zeros.begin(), zeros.end());
  for (const auto& [w, zk] : poles) h.pole_omega_rad_s.push_back(w), h.pole_zeta.push_back(zk);
  for (const auto& [d, c] : zeros) h.zero_c_rad_s.push_back(c), h.zero_d_rad2_s2.push_back(d);
  std::vector<double> num, den;
  polynomials(m, x.data(), num, den);
  out.h = TransferFunction(num, den);
  out.spectral_rms_m = std::sqrt(E);
  out.start_rms_m = std::sqrt(embedded_E);
  out.pole_zero_omega_c_rad_s = wc;
  out.evaluations = m.evaluations;
  return out;
}

}  // namespace heavekit::design
