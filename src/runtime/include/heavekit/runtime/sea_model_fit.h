#pragma once
// A rational model of a measured heave spectrum, fitted on the controller: the same form
// as the design side's shaping filter (design/shaping_filter.h), so that the Kalman
// observer of heave_observer.h is the optimal estimator for the spectrum it was given,
//     p = F(s) w,  w unit white,   Φp(ω) = π S_η(ω) ≈ |F(iω)|²,
//     F(s) = K s³ (s² + 2ζz ωz s + ωz²) / Π_{k=1..4} (s² + 2ζk ωk s + ωk²).
// Four resonant pairs: a JONSWAP peak of any γ, or two systems (swell and wind sea); the s³
// makes |F|² ∝ ω⁶ below the peak (no heave where only bias and drift live), the pairs
// ω⁻⁶ above it, and the relative degree 3 leaves the acceleration s²F strictly proper.
//
// The fit: Levenberg–Marquardt in log parameters (positive by construction; frequencies and
// dampings clamped to a box: stable, no pair sharper than ζ = zeta_min) on a χ²-like error
//     J = Σ_i Δω_i (|F(iω_i)|² − Φ_i)² / (Φ_i + floor),   floor = floor_fraction · max Φ,
// over log-spaced nodes, with the analytic Jacobian of log|F|². A fixed budget of
// evaluations: no heap, no exceptions, a bounded cost (bench). The caller starts it from
// the previous fit or from start_around_peak (the design side's start, scaled to ωp).
#include <cmath>
#include <cstddef>

#include "heavekit/runtime/small_matrix.h"

namespace heavekit::runtime {

struct SeaModel {
  static constexpr int pairs = 5;
  double log_gain = 0.0;  // log K
  double log_omega[pairs] = {}, log_zeta[pairs] = {};
  double log_omega_zero = 0.0, log_zeta_zero = 0.0;
  static constexpr int parameters = 3 + 2 * pairs;

  double omega(int k) const noexcept { return std::exp(log_omega[k]); }
  double zeta(int k) const noexcept { return std::exp(log_zeta[k]); }
  double& parameter(int i) noexcept {
    if (i == 0) return log_gain;
    if (i <= pairs) return log_omega[i - 1];
    if (i <= 2 * pairs) return log_zeta[i - 1 - pairs];
    return i == 2 * pairs + 1 ? log_omega_zero : log_zeta_zero;
  }
  double parameter(int i) const noexcept { return const_cast<SeaModel*>(this)->parameter(i); }

  // |F(iω)|² [m²·s], and d log|F|² / dθ for the 11 log parameters.
  double power(double w, double* dlog = nullptr) const noexcept {
    const double w2 = w * w;
    double value = std::exp(2.0 * log_gain) * w2 * w2 * w2 * w2;  // |s^(pairs−1)|²
    if (dlog) dlog[0] = 2.0;
    for (int k = 0; k < pairs; ++k) {
      const double wk = omega(k), zk = zeta(k), wk2 = wk * wk, re = wk2 - w2, im = 2.0 * zk * wk * w, d = re * re + im * im;
      value /= d;
      if (dlog) {
        dlog[1 + k] = -(4.0 * wk2 * re + 2.0 * im * im) / d;
        dlog[1 + pairs + k] = -2.0 * im * im / d;
      }
    }
    const double wz = std::exp(log_omega_zero), zz = std::exp(log_zeta_zero), wz2 = wz * wz, re = wz2 - w2,
                 im = 2.0 * zz * wz * w, d = re * re + im * im;
    value *= d;
    if (dlog) {
      dlog[1 + 2 * pairs] = (4.0 * wz2 * re + 2.0 * im * im) / d;
      dlog[2 + 2 * pairs] = 2.0 * im * im / d;
    }
    return value;
  }
};

// The design side's starting point (design/shaping_filter.cpp), at peak ωp, its gain set so
// the model meets `peak_value` of Φ there.
inline SeaModel start_around_peak(double omega_p_rad_s, double peak_value) noexcept {
  SeaModel m;
  const double w[5] = {0.8, 0.95, 1.05, 1.3, 2.2}, z[5] = {0.1, 0.06, 0.08, 0.15, 0.4};
  for (int k = 0; k < 5; ++k) m.log_omega[k] = std::log(w[k] * omega_p_rad_s), m.log_zeta[k] = std::log(z[k]);
  m.log_omega_zero = std::log(3.0 * omega_p_rad_s);
  m.log_zeta_zero = std::log(0.5);
  m.log_gain = 0.0;
  m.log_gain = 0.5 * std::log(std::fmax(peak_value, 1e-300) / m.power(omega_p_rad_s));
  return m;
}

// Two systems: a pair of resonators at each peak.
inline SeaModel start_two_peaks(double omega_low_rad_s, double omega_high_rad_s, double peak_value, double at_rad_s) noexcept {
  SeaModel m = start_around_peak(omega_high_rad_s, peak_value);
  const double w[5] = {0.95 * omega_low_rad_s, 1.1 * omega_low_rad_s, 0.95 * omega_high_rad_s, 1.15 * omega_high_rad_s,
                       2.0 * omega_high_rad_s};
  const double z[5] = {0.06, 0.12, 0.06, 0.15, 0.4};
  for (int k = 0; k < 5; ++k) m.log_omega[k] = std::log(w[k]), m.log_zeta[k] = std::log(z[k]);
  m.log_omega_zero = std::log(3.0 * omega_high_rad_s);
  m.log_gain = 0.0;
  m.log_gain = 0.5 * std::log(std::fmax(peak_value, 1e-300) / m.power(at_rad_s));
  return m;
}

struct SeaModelFitOptions {
  int evaluations = 40;         // the budget of error evaluations (each one Jacobian)
  double floor_fraction = 1e-3; // of the highest Φ_i: where the spectrum is noise, its scatter does not steer
  double zeta_min = 0.02, zeta_max = 1.5;
  // The zero pair's damping floor: the fit likes a sharp notch below the peak for a steep low
  // flank, and a Kalman filter's closed loop keeps a mode near a lightly damped zero (at
  // ζz = 0.01, a 28-s ringing of 0.3 m after each model switch, measured).
  double zeta_zero_min = 0.2;
};

// Φ_i = π S_η(ω_i) on log-spaced nodes ω_i with weights Δω_i [rad/s].
template <std::size_t MaxNodes = 64>
struct SpectrumNodes {
  double omega[MaxNodes] = {}, target[MaxNodes] = {}, weight[MaxNodes] = {};
  std::size_t count = 0;
  double low_rad_s = 0.0, high_rad_s = 0.0;
};

struct SeaModelFitResult {
  SeaModel model;
  double misfit = INFINITY;           // J / Σ Δω_i Φ_i
  double spectrum_rel_rms_error = INFINITY;  // √(Σ Δω (|F|² − Φ)² / Σ Δω Φ²)
  double m0_ratio = 0.0;              // Σ Δω |F|² / Σ Δω Φ over the nodes
  int evaluations = 0;
};

template <std::size_t MaxNodes>
class SeaModelFitter {
 public:
  // From `start`, within the box that `nodes` imply. noexcept; the result's misfit is +inf
  // when no finite evaluation was found.
  SeaModelFitResult fit(const SpectrumNodes<MaxNodes>& nodes, const SeaModel& start, const SeaModelFitOptions& o) noexcept {
    SeaModelFitResult best;
    if (nodes.count < SeaModel::parameters + 2) return best;
    double peak = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < nodes.count; ++i) peak = std::fmax(peak, nodes.target[i]), scale += nodes.weight[i];
    if (!(peak > 0.0) || !(scale > 0.0)) return best;
    floor_ = o.floor_fraction * peak;
    scale_ = scale;
    lo_[0] = std::log(peak) - 60.0, hi_[0] = std::log(peak) + 60.0;
    for (int k = 0; k < SeaModel::pairs; ++k) {
      lo_[1 + k] = std::log(0.5 * nodes.low_rad_s), hi_[1 + k] = std::log(1.2 * nodes.high_rad_s);
      lo_[1 + SeaModel::pairs + k] = std::log(o.zeta_min), hi_[1 + SeaModel::pairs + k] = std::log(o.zeta_max);
    }
    lo_[1 + 2 * SeaModel::pairs] = std::log(0.2 * nodes.low_rad_s), hi_[1 + 2 * SeaModel::pairs] = std::log(10.0 * nodes.high_rad_s);
    lo_[2 + 2 * SeaModel::pairs] = std::log(o.zeta_zero_min), hi_[2 + 2 * SeaModel::pairs] = std::log(2.0);
    SeaModel x = start;
    clamp(x);
    double cost = evaluate(nodes, x, true);
    int used = 1;
    double lambda = 1e-3;
    while (used < o.evaluations && std::isfinite(cost)) {
      constexpr int P = SeaModel::parameters;
      Matrix<P, P> A = normal_;
      for (int i = 0; i < P; ++i) A(i, i) += lambda * normal_(i, i) + 1e-12;
      Matrix<P, 1> step;
      for (int i = 0; i < P; ++i) step(i, 0) = -gradient_[i];
      if (!solve(A, step)) break;
      SeaModel trial = x;
      for (int i = 0; i < P; ++i) trial.parameter(i) += step(i, 0);
      clamp(trial);
      const double trial_cost = evaluate(nodes, trial, false);
      ++used;
      if (trial_cost < cost) {
        const bool converged = cost - trial_cost < 1e-10 * cost;
        x = trial;
        cost = evaluate(nodes, x, true);  // the Jacobian at the accepted point
        ++used;
        lambda = std::fmax(lambda / 3.0, 1e-9);
        if (converged) break;
      } else {
        lambda *= 4.0;
        if (lambda > 1e8) break;
      }
    }
    best.model = x;
    best.misfit = cost;
    best.evaluations = used;
    double error = 0.0, target = 0.0, fitted = 0.0, total = 0.0;
    for (std::size_t i = 0; i < nodes.count; ++i) {
      const double m = x.power(nodes.omega[i]), d = m - nodes.target[i];
      error += nodes.weight[i] * d * d, target += nodes.weight[i] * nodes.target[i] * nodes.target[i];
      fitted += nodes.weight[i] * m, total += nodes.weight[i] * nodes.target[i];
    }
    best.spectrum_rel_rms_error = std::sqrt(error / target);
    best.m0_ratio = fitted / total;
    if (!std::isfinite(best.spectrum_rel_rms_error)) best.misfit = INFINITY;
    return best;
  }

 private:
  void clamp(SeaModel& x) const noexcept {
    for (int i = 0; i < SeaModel::parameters; ++i) x.parameter(i) = std::fmin(hi_[i], std::fmax(lo_[i], x.parameter(i)));
  }

  // J/scale; with `jacobian`, JᵀJ and Jᵀr of the weighted residuals too.
  double evaluate(const SpectrumNodes<MaxNodes>& nodes, const SeaModel& x, bool jacobian) noexcept {
    constexpr int P = SeaModel::parameters;
    if (jacobian) {
      normal_ = Matrix<P, P>::zero();
      for (double& g : gradient_) g = 0.0;
    }
    double cost = 0.0, dlog[P];
    for (std::size_t i = 0; i < nodes.count; ++i) {
      const double m = x.power(nodes.omega[i], jacobian ? dlog : nullptr);
      // In log: the flanks and the tail as much as the peak (a KF on the model errs where the
      // model does, in proportion; a tail 40× too low at 3 ωp doubled the error, measured).
      const double s = std::sqrt(nodes.weight[i] / scale_), r = s * (std::log(m + floor_) - std::log(nodes.target[i] + floor_));
      cost += r * r;
      if (!jacobian) continue;
      double row[P];
      for (int j = 0; j < P; ++j) row[j] = s * m / (m + floor_) * dlog[j];
      for (int j = 0; j < P; ++j) {
        gradient_[j] += row[j] * r;
        for (int k = 0; k <= j; ++k) normal_(j, k) += row[j] * row[k];
      }
    }
    if (jacobian)
      for (int j = 0; j < P; ++j)
        for (int k = 0; k < j; ++k) normal_(k, j) = normal_(j, k);
    return std::isfinite(cost) ? cost : INFINITY;
  }

  double floor_ = 0.0, scale_ = 1.0;
  double lo_[SeaModel::parameters] = {}, hi_[SeaModel::parameters] = {};
  Matrix<SeaModel::parameters, SeaModel::parameters> normal_ = Matrix<SeaModel::parameters, SeaModel::parameters>::zero();
  double gradient_[SeaModel::parameters] = {};
};

}  // namespace heavekit::runtime
