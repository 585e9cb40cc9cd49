#pragma once
// What the observer's tests share: the design side's limit (limit/wiener.h) for one of the
// runtime's sea models, an independent reference for the filter and smoother built on it.
#include <cmath>

#include "heavekit/runtime/sea_model_fit.h"
#include "limit/wiener.h"

namespace heavekit::test {

// The limits of |F|² with white noise σn² and a bias walk qb (0: constant), over 0.05-12 rad/s
// (the model's whole band and its low-pass), no FIR check.
inline limit::LimitOptions model_limit_options(const runtime::SeaModel& m, double sigma2, double bias_walk_m2_s5 = 0.0) {
  limit::LimitOptions lim;
  lim.heave_density = [m](double w) { return m.power(w) / M_PI; };
  lim.band_low_rad_s = 0.05, lim.band_high_rad_s = 12.0, lim.edge_taper = 0.0;
  lim.sigma2 = sigma2;
  lim.bias_random_walk_m2_s5 = bias_walk_m2_s5;
  lim.fir_check = false;
  return lim;
}

}  // namespace heavekit::test
