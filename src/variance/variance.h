#pragma once
// Noise variance of a filtered white noise, σ² = (1/2π) ∫ |H(iω)|² Snn dω with
// Snn = σn² (the convention of core/units.h), by four independent methods behind one
// entry point. Failures are typed; a result never carries a silent inf or NaN.
#include <string>

#include "core/transfer_function.h"

namespace heavekit {

enum class VarianceMethod { analytic, quadrature, lyapunov, ode };
const char* to_string(VarianceMethod m);
// Throws std::invalid_argument naming the value for an unknown name.
VarianceMethod variance_method_from_string(const std::string& name);

enum class VarianceStatus {
  ok,
  unstable,             // a pole in the open right half-plane: the variance grows without bound
  marginal,             // a pole on the imaginary axis: infinite
  not_strictly_proper,  // deg num == deg den: white noise passes through, infinite
  improper,             // deg num > deg den
  invalid_input,        // non-finite coefficient or σn² < 0
  failed                // a numeric method did not converge (message says why)
};
const char* to_string(VarianceStatus s);

struct VarianceResult {
  VarianceStatus status = VarianceStatus::failed;
  double value = 0.0;           // σ² in the unit of σn²·[H]², valid only when ok()
  double error_estimate = 0.0;  // absolute, where the method has one (quadrature, ode)
  std::string message;
  bool ok() const { return status == VarianceStatus::ok; }
};

// Classifies h (finite coefficients, properness, stability) before any method runs.
VarianceStatus classify_for_variance(const TransferFunction& h, std::string* message = nullptr);

VarianceResult noise_variance(const TransferFunction& h, double sigma2, VarianceMethod method);

// The variance a bias random walk of intensity q [(m/s²)²/s] leaves in the estimate,
// q · (1/2π) ∫ |H(iω)|²/ω² dω: the noise variance of H(s)/s (laws/drift.h). Finite only if H
// has a zero at the origin; without one the status is `marginal` (the error grows without
// bound). The same integral times Δb² is the energy of the answer to a bias step Δb.
VarianceResult drift_variance(const TransferFunction& h, double q, VarianceMethod method);
// H(s)/s, when H has a zero at the origin (its numerator's constant coefficient is 0).
bool divide_by_s(const TransferFunction& h, TransferFunction& out);

// The individual methods assume an already classified (stable, strictly proper) system
// and return the unit-noise integral (1/2π)∫|H|² dω.
namespace detail {
VarianceResult variance_analytic(const TransferFunction& h);
VarianceResult variance_quadrature(const TransferFunction& h);
VarianceResult variance_lyapunov(const TransferFunction& h);
VarianceResult variance_ode(const TransferFunction& h);
}  // namespace detail

}  // namespace heavekit
