// Quadrature method: σ² = (1/π) ∫_0^∞ |H(iω)|² dω, split at the poles' resonances so
// lightly damped peaks are resolved: adaptive Gauss-Kronrod (61 points) on each finite
// piece, and on the tail after mapping [Ω, ∞) onto (0, 1] (Boost.Math). The error estimate
// is the sum of the pieces' Gauss-Kronrod estimates.
#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>

#include "variance/variance.h"

namespace heavekit::detail {

// Relative tolerance per piece and bisection depth: tighter settings only chase the
// Gauss-Kronrod error estimate (pessimistic at this level) without changing the sum.
constexpr double kTolerance = 1e-11;
constexpr unsigned kMaxDepth = 10;

VarianceResult variance_quadrature(const TransferFunction& h) {
  auto integrand = [&h](double omega) {
    const double m = h.magnitude(omega);
    return m * m;
  };
  std::vector<double> breaks{0.0};
  double largest = 0.0;
  for (const auto& p : h.poles()) {
    const double center = std::abs(p.imag());
    const double width = std::abs(p.real());
    largest = std::max(largest, std::abs(p));
    for (double k : {-8.0, -2.0, -0.5, 0.0, 0.5, 2.0, 8.0}) {
      const double w = center + k * width;
      if (w > 0.0) breaks.push_back(w);
    }
    breaks.push_back(std::abs(p));
  }
  const double tail_start = 20.0 * std::max(largest, 1e-300);
  breaks.push_back(tail_start);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());

  double sum = 0.0, error = 0.0;
  using boost::math::quadrature::gauss_kronrod;
  for (std::size_t i = 0; i + 1 < breaks.size() && breaks[i] < tail_start; ++i) {
    double piece_error = 0.0;
    sum += gauss_kronrod<double, 61>::integrate(integrand, breaks[i], breaks[i + 1], kMaxDepth, kTolerance, &piece_error);
    error += piece_error;
  }
  // Tail: ω = tail_start / t, t in (0, 1]; |H|² decays at least like 1/ω², so the
  // transformed integrand |H(tail_start/t)|² tail_start/t² stays bounded as t → 0.
  double tail_error = 0.0;
  sum += gauss_kronrod<double, 61>::integrate(
      [&](double t) { return integrand(tail_start / t) * tail_start / (t * t); }, 0.0, 1.0, kMaxDepth, kTolerance, &tail_error);
  error += tail_error;

  VarianceResult r;
  r.status = VarianceStatus::ok;
  r.value = sum / M_PI;
  r.error_estimate = error / M_PI;
  return r;
}

}  // namespace heavekit::detail
