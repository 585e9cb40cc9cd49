#include "variance/variance.h"

#include <cmath>
#include <stdexcept>

#include "variance/phillips.h"

namespace heavekit {

const char* to_string(VarianceMethod m) {
  switch (m) {
    case VarianceMethod::analytic: return "analytic";
    case VarianceMethod::quadrature: return "quadrature";
    case VarianceMethod::lyapunov: return "lyapunov";
    case VarianceMethod::ode: return "ode";
  }
  return "unknown";
}

VarianceMethod variance_method_from_string(const std::string& name) {
  for (auto m : {VarianceMethod::analytic, VarianceMethod::quadrature, VarianceMethod::lyapunov,
                 VarianceMethod::ode})
    if (name == to_string(m)) return m;
  throw std::invalid_argument("unknown variance method '" + name +
                              "' (expected analytic, quadrature, lyapunov or ode)");
}

const char* to_string(VarianceStatus s) {
  switch (s) {
    case VarianceStatus::ok: return "ok";
    case VarianceStatus::unstable: return "unstable";
    case VarianceStatus::marginal: return "marginal";
    case VarianceStatus::not_strictly_proper: return "not_strictly_proper";
    case VarianceStatus::improper: return "improper";
    case VarianceStatus::invalid_input: return "invalid_input";
    case VarianceStatus::failed: return "failed";
  }
  return "unknown";
}

VarianceStatus classify_for_variance(const TransferFunction& h, std::string* message) {
  auto say = [&](VarianceStatus s, const std::string& text) {
    if (message) *message = text;
    return s;
  };
  for (const auto* p : {&h.numerator(), &h.denominator()})
    for (double c : p->coefficients())
      if (!std::isfinite(c)) return say(VarianceStatus::invalid_input, "a coefficient is not finite");
  if (h.denominator().degree() < 1 && !h.numerator().is_zero())
    return say(VarianceStatus::not_strictly_proper, "constant denominator: white noise passes through");
  if (h.numerator().degree() > h.denominator().degree())
    return say(VarianceStatus::improper, "numerator degree exceeds denominator degree");
  if (h.numerator().degree() == h.denominator().degree())
    return say(VarianceStatus::not_strictly_proper, "direct feedthrough: the variance of white noise is infinite");
  switch (h.stability()) {
    case Stability::unstable: return say(VarianceStatus::unstable, "a pole has a positive real part");
    case Stability::marginal: return say(VarianceStatus::marginal, "a pole lies on the imaginary axis");
    case Stability::stable: break;
  }
  return say(VarianceStatus::ok, "");
}

VarianceResult noise_variance(const TransferFunction& h, double sigma2, VarianceMethod method) {
  VarianceResult result;
  if (!std::isfinite(sigma2) || sigma2 < 0.0) {
    result.status = VarianceStatus::invalid_input;
    result.message = "sigma2 must be finite and >= 0, got " + std::to_string(sigma2);
    return result;
  }
  result.status = classify_for_variance(h, &result.message);
  if (!result.ok()) return result;
  if (h.numerator().is_zero()) {
    result.value = 0.0;
    return result;
  }
  switch (method) {
    case VarianceMethod::analytic: result = detail::variance_analytic(h); break;
    case VarianceMethod::quadrature: result = detail::variance_quadrature(h); break;
    case VarianceMethod::lyapunov: result = detail::variance_lyapunov(h); break;
    case VarianceMethod::ode: result = detail::variance_ode(h); break;
  }
  if (result.ok() && !(std::isfinite(result.value) && result.value >= 0.0)) {
    // A variance is finite and non-negative; anything else is rounding overwhelming an
    // ill-conditioned system (coefficients over many decades), not an answer.
    result.status = VarianceStatus::failed;
    result.message = std::string(to_string(method)) + ": result " + std::to_string(result.value) +
                     " is not a finite non-negative variance: the system is too ill-conditioned for this method";
    result.value = 0.0;
  }
  result.value *= sigma2;
  result.error_estimate *= sigma2;
  return result;
}

bool divide_by_s(const TransferFunction& h, TransferFunction& out) {
  std::vector<double> num = h.numerator().coefficients();
  if (num.empty()) {
    out = h;
    return true;
  }
  if (num.back() != 0.0) return false;
  num.pop_back();
  if (num.empty()) num.push_back(0.0);
  out = TransferFunction(Polynomial(num), h.denominator());
  return true;
}

VarianceResult drift_variance(const TransferFunction& h, double q, VarianceMethod method) {
  TransferFunction integrated;
  if (!divide_by_s(h, integrated)) {
    VarianceResult r;
    r.status = VarianceStatus::marginal;
    r.message = "H has no zero at the origin: a bias random walk's position error grows without bound";
    return r;
  }
  VarianceResult r = noise_variance(integrated, q, method);
  if (r.status == VarianceStatus::invalid_input && !(std::isfinite(q) && q >= 0.0))
    r.message = "bias random walk intensity q must be finite and >= 0, got " + std::to_string(q);
  return r;
}

namespace detail {

VarianceResult variance_analytic(const TransferFunction& h) {
  VarianceResult r;
  double value = 0.0;
  const auto status = phillips_integral(h.denominator().coefficients(), h.numerator().coefficients(), value);
  if (status == PhillipsStatus::ok) {
    r.status = VarianceStatus::ok;
    r.value = value;
  } else {
    // Classification ran before; a failed Routh pivot here means the pole test and the
    // Routh test disagree (a pole within rounding of the axis).
    r.status = status == PhillipsStatus::not_hurwitz ? VarianceStatus::marginal : VarianceStatus::not_strictly_proper;
    r.message = "Routh pivot not positive: a pole is within rounding of the imaginary axis";
  }
  return r;
}

}  // namespace detail
}  // namespace heavekit
