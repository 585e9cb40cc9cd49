#include "core/step_response.h"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "core/state_space.h"

namespace heavekit {

std::vector<double> step_response(const TransferFunction& h, const std::vector<double>& times) {
  namespace odeint = boost::numeric::odeint;
  using State = std::vector<double>;
  const StateSpace ss = realize(h);
  const int n = ss.order();
  std::vector<double> out;
  out.reserve(times.size());
  if (n == 0) {
    out.assign(times.size(), ss.D);
    return out;
  }
  auto rhs = [&](const State& x, State& dxdt, double) {
    for (int i = 0; i < n; ++i) {
      double acc = ss.B(i);
      for (int j = 0; j < n; ++j) acc += ss.A(i, j) * x[static_cast<std::size_t>(j)];
      dxdt[static_cast<std::size_t>(i)] = acc;
    }
  };
  auto observe = [&](const State& x, double) {
    double y = ss.D;
    for (int i = 0; i < n; ++i) y += ss.C(i) * x[static_cast<std::size_t>(i)];
    out.push_back(y);
  };
  State x(static_cast<std::size_t>(n), 0.0);
  double fastest = 0.0;
  for (const auto& p : h.poles()) fastest = std::max(fastest, std::abs(p));
  const double dt = fastest > 0.0 ? 0.01 / fastest : 1e-3;
  odeint::integrate_times(odeint::make_dense_output(1e-12, 1e-12, odeint::runge_kutta_dopri5<State>()), rhs, x,
                          times.begin(), times.end(), dt, observe);
  return out;
}

double settling_time_s(const TransferFunction& h, double fraction) {
  if (h.stability() != Stability::stable) return INFINITY;
  double slowest = INFINITY;
  for (const auto& p : h.poles()) slowest = std::min(slowest, -p.real());
  const double t_end = 40.0 / slowest;
  const int samples = 40000;
  std::vector<double> t(samples);
  for (int i = 0; i < samples; ++i) t[static_cast<std::size_t>(i)] = t_end * i / (samples - 1);
  const std::vector<double> y = step_response(h, t);
  const double final_value = h.at_frequency(0.0).real();
  double peak = 0.0;
  for (double v : y) peak = std::max(peak, std::abs(v - final_value));
  for (int i = samples - 1; i >= 0; --i)
    if (std::abs(y[static_cast<std::size_t>(i)] - final_value) > fraction * peak) return t[static_cast<std::size_t>(i)];
  return 0.0;
}

}  // namespace heavekit
