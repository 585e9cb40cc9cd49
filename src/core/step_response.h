#pragma once
// Time responses of a transfer function by ODE integration (Boost.Odeint, RKF 7(8)).
#include <vector>

#include "core/transfer_function.h"

namespace heavekit {

// Response to a unit step at t = 0, sampled at the given (ascending, ≥ 0) times.
std::vector<double> step_response(const TransferFunction& h, const std::vector<double>& times_s);

// Settling time of the step response towards its final value H(0): the last time at which
// |y(t) − H(0)| exceeds `fraction` of max_t |y(t) − H(0)|. Requires a stable h; returns
// +inf for an unstable or marginal one.
double settling_time_s(const TransferFunction& h, double fraction = 0.02);

}  // namespace heavekit
