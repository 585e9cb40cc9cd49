#include "laws/numeric.h"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/minima.hpp>
#include <cmath>

#include "filters/families.h"
#include "laws/drift.h"
#include "sea/spectra.h"
#include "variance/variance.h"

namespace heavekit::laws {

double minimize_on_log_interval(const std::function<double(double)>& f, double lo, double hi) {
  const int n = 80;
  const double span = std::log(hi / lo);
  int best = 0;
  double best_value = INFINITY;
  for (int i = 0; i <= n; ++i) {
    const double value = f(lo * std::exp(span * i / n));
    if (value < best_value) {
      best_value = value;
      best = i;
    }
  }
  const double a = std::log(lo) + span * std::max(best - 1, 0) / n;
  const double b = std::log(lo) + span * std::min(best + 1, n) / n;
  const auto result = boost::math::tools::brent_find_minima([&](double log_x) { return f(std::exp(log_x)); }, a, b,
                                                            std::numeric_limits<double>::digits / 2 + 4);
  return std::exp(result.first);
}

LeadLagParameters lead_lag_parameters_numeric(double wc, double wp) {
  // Unknowns (v, q = v w): the residual's numerator D²(s + q) − v s⁴ (s + w)·... is linear
  // in them, which keeps Newton well behaved far from the start. Backtracking on |F|.
  auto residual = [&](const Eigen::Vector2d& x) {
    const auto h = transfer_function(LeadLagFilter{wc, x(0), x(1) / x(0)});
    const std::complex<double> s(0.0, wp);
    const std::complex<double> r = 1.0 - s * s * h(s);
    return Eigen::Vector2d(r.real(), r.imag());
  };
  Eigen::Vector2d x(-1.0, wp * wp / (std::sqrt(2.0) * wc));
  Eigen::Vector2d f = residual(x);
  for (int iteration = 0; iteration < 100 && f.norm() > 1e-15; ++iteration) {
    Eigen::Matrix2d J;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d step = Eigen::Vector2d::Zero();
      step(k) = 1e-7 * std::max(std::abs(x(k)), 1e-3);
      J.col(k) = (residual(x + step) - residual(x - step)) / (2 * step(k));
    }
    const Eigen::Vector2d delta = J.fullPivLu().solve(f);
    double t = 1.0;
    Eigen::Vector2d next = x - delta, f_next = residual(next);
    while (!(f_next.norm() < f.norm()) && t > 1e-6) {
      t /= 2;
      next = x - t * delta;
      f_next = residual(next);
    }
    if (!(f_next.norm() < f.norm())) break;
    x = next;
    f = f_next;
  }
  return {x(0), x(1) / x(0)};
}

double zd_optimal_a_numeric(double wc, double wp) {
  // e(a)² is a quadratic in a: Brent on a bracket wide enough for any ωc/ωp < 1.
  auto e = [&](double a) { return relative_error(transfer_function(ZeroDisplacementFilter{wc, a}), wp); };
  return boost::math::tools::brent_find_minima(e, -20.0 * wc, 20.0 * wc, std::numeric_limits<double>::digits / 2 + 4)
      .first;
}

namespace {
double analytic(const TransferFunction& h, double sigma2) {
  return noise_variance(h, sigma2, VarianceMethod::analytic).value;
}
}  // namespace

double standard_noise_variance_numeric(double wc, double sigma2) {
  return analytic(transfer_function(StandardFilter{wc}), sigma2);
}
double lead_lag_noise_variance_numeric(double wc, double v, double w, double sigma2) {
  return analytic(transfer_function(LeadLagFilter{wc, v, w}), sigma2);
}
double zd_noise_variance_numeric(double wc, double a, double sigma2) {
  return analytic(transfer_function(ZeroDisplacementFilter{wc, a}), sigma2);
}

double lead_lag_error_ratio(double wc, double wp, double gamma) {
  const LeadLagParameters p = lead_lag_parameters_as_printed(wc, wp);
  const auto h = transfer_function(StandardFilter{wc});
  const auto hll = transfer_function(LeadLagFilter{wc, p.v, p.w_rad_s});
  auto weighted = [&](const TransferFunction& f) {
    auto integrand = [&](double w) {
      const double e = relative_error(f, w);
      return sea::jonswap(w, 1.0, wp, gamma) * e * e;
    };
    // The JONSWAP spectrum is negligible below 0.4 ωp (exp(−1.25/0.4⁴) ≈ 1e-21) and its
    // ω⁻⁵ tail beyond 8 ωp holds < 1e-4 of m0; split at the peak for the quadrature.
    double sum = 0.0;
    for (auto [a, b] : {std::pair{0.4 * wp, wp}, {wp, 2 * wp}, {2 * wp, 8 * wp}, {8 * wp, 64 * wp}})
      sum += boost::math::quadrature::gauss_kronrod<double, 61>::integrate(integrand, a, b, 12, 1e-12);
    return sum;
  };
  return std::sqrt(weighted(hll) / weighted(h));
}

ErrorScaleFactor lead_lag_error_scale_factor(double wp, double amplitude, double sigma2, double gamma, double q) {
  ErrorScaleFactor out;
  auto cutoff = [&](double R) {
    return q > 0.0 ? extended_lead_lag_cutoff(wp, amplitude, sigma2, q, R) : lead_lag_optimal_cutoff(wp, amplitude, sigma2, R);
  };
  for (out.iterations = 1; out.iterations <= 100; ++out.iterations) {
    out.omega_c_rad_s = std::min(cutoff(out.R), 0.9 * wp);
    const double next = lead_lag_error_ratio(out.omega_c_rad_s, wp, gamma);
    const bool done = std::abs(next - out.R) <= 1e-10 * out.R;
    out.R = next;
    if (done) {
      out.converged = true;
      break;
    }
  }
  out.omega_c_rad_s = std::min(cutoff(out.R), 0.9 * wp);
  return out;
}

}  // namespace heavekit::laws
