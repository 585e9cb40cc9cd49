#pragma once
// The design cost (31), shared by every family so their J compare directly:
//   J = Ap² Σ_i Q_i e(ω_i)^k + (Q1 + Q2 + Q3) (σ²(H) + σb²(H)),
//   ω_1 = ωp, ω_2 = r2 ωp, ω_3 = r3 ωp, e(ω) = |1 − (iω)² H(iω)|, σ² the noise variance (9),
//   σb² = q (1/2π)∫|H/s|² dω the drift term (laws/drift.h; zero for the paper's q = 0).
// k = 2 (squared relative errors) is heavekit's default, consistent with (11), (21), (28),
// where the deterministic term is Ap² e²: a variance-like quantity that adds to σ². The
// printed (31) has k = 1, which mixes an amplitude-like error with a variance; it stays
// available (error_power = 1).
#include <array>
#include <string>
#include <vector>

#include "core/transfer_function.h"
#include "filters/families.h"
#include "variance/phillips.h"

namespace heavekit::design {

struct SeaState {
  double omega_p_rad_s = 0.63;
  double amplitude_m = 1.0;
  double sigma2 = 1e-4;  // σn², (m/s²)²·s, see core/units.h
  double drift_m2_s5 = 0.0;  // q = qb + Δb²/T, (m/s²)²/s, see core/units.h; 0: the paper's cost
  std::string validate() const;
};

struct CostOptions {
  std::array<double, 3> weights{1.0, 1.0, 1.0};       // Q1 (at ωp), Q2, Q3
  std::array<double, 2> frequency_ratios{0.75, 1.5};  // ω_2/ωp < 1 < ω_3/ωp
  int error_power = 2;
  std::string validate() const;  // empty when valid
};

// J of (31) for any transfer function; +inf if its noise variance is not finite.
double cost(const TransferFunction& h, const SeaState& sea, const CostOptions& options);
// The relative errors at ω_1, ω_2, ω_3.
std::array<double, 3> errors_at_cost_frequencies(const TransferFunction& h, const SeaState& sea,
                                                 const CostOptions& options);

// The pole-zero cost in the optimizer's scaled variables u = (ln(ωc/ωp), K, z/ωc, p/ωc),
// templated for automatic differentiation. Returns false when Hpz is not Hurwitz.
template <class T>
bool pole_zero_cost(const T* u, const SeaState& sea, const CostOptions& options, double zeta, T& out) {
  using std::exp;
  using std::sqrt;
  const T omega_c = T(exp(u[0]) * sea.omega_p_rad_s);
  const T zero = T(u[2] * omega_c), pole = T(u[3] * omega_c);
  std::vector<T> num, den;
  pole_zero_coefficients(omega_c, u[1], zero, pole, T(zeta), num, den);
  T noise;
  if (phillips_integral(den, num, noise) != PhillipsStatus::ok) return false;
  T drift(0.0);
  if (sea.drift_m2_s5 > 0.0) {
    const std::vector<T> integrated(num.begin(), num.end() - 1);  // K s (s − z) = H(s)/s
    if (phillips_integral(den, integrated, drift) != PhillipsStatus::ok) return false;
  }
  const double freq[3] = {1.0, options.frequency_ratios[0], options.frequency_ratios[1]};
  T deterministic(0.0);
  double weight_sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const T w(freq[i] * sea.omega_p_rad_s);
    T nr, ni, dr, di;
    poly_eval_imag_axis(num, w, nr, ni);
    poly_eval_imag_axis(den, w, dr, di);
    // 1 − (iω)² H = 1 + ω² N/D = (D + ω² N)/D
    const T er = T(dr + w * w * nr), ei = T(di + w * w * ni);
    const T e2 = T((er * er + ei * ei) / (dr * dr + di * di));
    deterministic += options.weights[i] * (options.error_power == 2 ? e2 : sqrt(e2));
    weight_sum += options.weights[i];
  }
  out = sea.amplitude_m * sea.amplitude_m * deterministic + weight_sum * (sea.sigma2 * noise + sea.drift_m2_s5 * drift);
  return true;
}

// The in-band gain constraint band_gain_min − K z/p ≤ 0 in the scaled variables, and its
// gradient.
inline double band_gain_constraint(const double* u, double band_gain_min, double* grad) {
  if (grad) {
    grad[0] = 0.0;
    grad[1] = -u[2] / u[3];
    grad[2] = -u[1] / u[3];
    grad[3] = u[1] * u[2] / (u[3] * u[3]);
  }
  return band_gain_min - u[1] * u[2] / u[3];
}

}  // namespace heavekit::design
