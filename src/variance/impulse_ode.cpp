// ODE method (Parseval): σ² = ∫_0^∞ h(t)² dt, h the impulse response. The state starts at
// x(0) = B, the integral rides along as an extra state, and a Runge-Kutta-Fehlberg 7(8)
// stepper with error control (Boost.Odeint) integrates until the tail, bounded through the
// slowest pole's decay rate, is below 1e-15 of the integral.
#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "core/state_space.h"
#include "variance/variance.h"

namespace heavekit::detail {

VarianceResult variance_ode(const TransferFunction& h) {
  namespace odeint = boost::numeric::odeint;
  using State = std::vector<double>;
  const StateSpace ss = realize(h);
  const int n = ss.order();

  double slowest_decay = INFINITY, fastest = 0.0;
  for (const auto& p : h.poles()) {
    slowest_decay = std::min(slowest_decay, -p.real());
    fastest = std::max(fastest, std::abs(p));
  }

  auto rhs = [&](const State& x, State& dxdt, double /*t*/) {
    double y = 0.0;
    for (int i = 0; i < n; ++i) {
      double acc = 0.0;
      for (int j = 0; j < n; ++j) acc += ss.A(i, j) * x[static_cast<std::size_t>(j)];
      dxdt[static_cast<std::size_t>(i)] = acc;
      y += ss.C(i) * x[static_cast<std::size_t>(i)];
    }
    dxdt[static_cast<std::size_t>(n)] = y * y;
  };

  State x(static_cast<std::size_t>(n + 1), 0.0);
  for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = ss.B(i);
  const double state_scale = ss.B.norm();
  auto stepper = odeint::make_controlled(1e-12 * state_scale, 1e-12, odeint::runge_kutta_fehlberg78<State>());

  const double c_norm2 = ss.C.squaredNorm();
  const double chunk = 1.0 / slowest_decay;
  double t = 0.0, dt = 0.01 / fastest;
  VarianceResult r;
  for (int i = 0; i < 100000; ++i) {
    odeint::integrate_adaptive(stepper, rhs, x, t, t + chunk, dt);
    t += chunk;
    double x_norm2 = 0.0;
    for (int k = 0; k < n; ++k) x_norm2 += x[static_cast<std::size_t>(k)] * x[static_cast<std::size_t>(k)];
    const double tail_bound = c_norm2 * x_norm2 / (2.0 * slowest_decay);
    const double integral = x[static_cast<std::size_t>(n)];
    if (t > 5.0 * chunk && tail_bound <= 1e-15 * integral) {
      r.status = VarianceStatus::ok;
      r.value = integral;
      r.error_estimate = tail_bound + 1e-12 * integral;
      return r;
    }
  }
  r.status = VarianceStatus::failed;
  r.message = "ode: the impulse response did not decay within the time limit";
  return r;
}

}  // namespace heavekit::detail
