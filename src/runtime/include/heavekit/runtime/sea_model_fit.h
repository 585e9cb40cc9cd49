#pragma once
// A rational model of a measured heave spectrum, fitted on the controller: the same form
// as the design side's shaping filter (design/shaping_filter.h), so that the Kalman
// observer of heave_observer.h is the optimal estimator for the spectrum it was given,
//     p = F(s) w,  w unit white,   Φp(ω) = π S_η(ω) ≈ |F(iω)|²,
//     F(s) = K s⁴ (s² + 2ζz ωz s + ωz²) / Π_{k=1..5} (s² + 2ζk ωk s + ωk²) · L(s),
//     L(s) = ωL² / (s² + √2 ωL s + ωL²)   (fixed: ωL = lowpass_ratio × the band's top).
// Five resonant pairs: a JONSWAP peak of any γ, or two systems (swell and wind sea); the s⁴
// makes |F|² ∝ ω⁸ below the peak (no heave where only bias and drift live). L ends the
// acceleration's tail past the measured band: left to the pairs it stayed within 40× of the
// peak at 20 ωp, and a sampled filter takes that tail's alias for noise (the steady error 18 %
// above the continuous filter's at 100 Hz, 9× at 16 Hz; with L, the same at every rate:
// measured). The relative degree 6 leaves the acceleration s²F strictly proper.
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
  double omega_lowpass = 1e6;  // ωL [rad/s], not fitted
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

  // The model's exponentials, once per evaluation rather than per node (the fit's cost).
  struct Values {
    double gain2, w2[pairs], c[pairs], wz2, cz, lowpass2;  // K², ωk², (2ζk ωk)², ωz², (2ζz ωz)², ωL²
  };
  Values values() const noexcept {
    Values v;
    v.gain2 = std::exp(2.0 * log_gain);
    for (int k = 0; k < pairs; ++k) {
      const double wk = omega(k), zk = zeta(k);
      v.w2[k] = wk * wk, v.c[k] = 4.0 * zk * zk * wk * wk;
    }
    const double wz = std::exp(log_omega_zero), zz = std::exp(log_zeta_zero);
    v.wz2 = wz * wz, v.cz = 4.0 * zz * zz * wz * wz;
    v.lowpass2 = omega_lowpass * omega_lowpass;
    return v;
  }

  // |F(iω)|² [m²·s], and d log|F|² / dθ for the log parameters.
  double power(double w, double* dlog = nullptr) const noexcept { return power(values(), w, dlog); }
  static double power(const Values& v, double w, double* dlog) noexcept {
    const double w2 = w * w;
    double value = v.gain2 * w2 * w2 * w2 * w2;  // |s^(pairs−1)|²
    if (dlog) dlog[0] = 2.0;
    for (int k = 0; k < pairs; ++k) {
      const double re = v.w2[k] - w2, im2 = v.c[k] * w2, d = re * re + im2;
      value /= d;
      if (dlog) {
        dlog[1 + k] = -(4.0 * v.w2[k] * re + 2.0 * im2) / d;
        dlog[1 + pairs + k] = -2.0 * im2 / d;
      }
    }
    const double re = v.wz2 - w2, im2 = v.cz * w2, d = re * re + im2;
    value *= d;
    const double r = w2 / v.lowpass2;
    value /= 1.0 + r * r;  // |L|² of the Butterworth pair
    if (dlog) {
      dlog[1 + 2 * pairs] = (4.0 * v.wz2 * re + 2.0 * im2) / d;
      dlog[2 + 2 * pairs] = 2.0 * im2 / d;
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

struct SeaModelFitOptions {
  int evaluations = 40;         // the budget of error evaluations (each one Jacobian)
  double tolerance = 1e-6;      // stop when an accepted step gains less than this, relatively
  // Of the highest Φ_i: below it the spectrum reads as the floor. Low enough that the fit sees
  // the low flank fall into the noise (1e-3: constant-bias 0.031 m, 1e-6: 0.027 m, measured).
  double floor_fraction = 1e-6;
  double zeta_min = 0.02, zeta_max = 1.5;
  double lowpass_ratio = 2.0;   // ωL over the nodes' top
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
  double misfit = HUGE_VAL;            // J / Σ Δω_i Φ_i
  double spectrum_rel_rms_error = HUGE_VAL;   // √(Σ Δω (|F|² − Φ)² / Σ Δω Φ²)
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
    if (!prepare(nodes, o)) return best;
    SeaModel x = start;
    x.omega_lowpass = o.lowpass_ratio * nodes.high_rad_s;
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
        const bool converged = cost - trial_cost < o.tolerance * cost;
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
    best = assess(nodes, x, o);
    best.evaluations = used;
    return best;
  }

  // A model against the nodes, unfitted: the fit's error measure and the plain ones.
  SeaModelFitResult assess(const SpectrumNodes<MaxNodes>& nodes, const SeaModel& x, const SeaModelFitOptions& o) noexcept {
    SeaModelFitResult r;
    if (!prepare(nodes, o)) return r;
    r.model = x;
    r.misfit = evaluate(nodes, x, false);
    double error = 0.0, target = 0.0, fitted = 0.0, total = 0.0;
    for (std::size_t i = 0; i < nodes.count; ++i) {
      const double m = x.power(nodes.omega[i]), d = m - nodes.target[i];
      error += nodes.weight[i] * d * d, target += nodes.weight[i] * nodes.target[i] * nodes.target[i];
      fitted += nodes.weight[i] * m, total += nodes.weight[i] * nodes.target[i];
    }
    r.spectrum_rel_rms_error = std::sqrt(error / target);
    r.m0_ratio = fitted / total;
    if (!std::isfinite(r.spectrum_rel_rms_error)) r.misfit = HUGE_VAL;
    return r;
  }

 private:
  bool prepare(const SpectrumNodes<MaxNodes>& nodes, const SeaModelFitOptions& o) noexcept {
    if (nodes.count < SeaModel::parameters + 2) return false;
    double peak = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < nodes.count; ++i) peak = std::fmax(peak, nodes.target[i]), scale += nodes.weight[i];
    if (!(peak > 0.0) || !(scale > 0.0)) return false;
    floor_ = o.floor_fraction * peak;
    scale_ = scale;
    lo_[0] = std::log(peak) - 60.0, hi_[0] = std::log(peak) + 60.0;
    for (int k = 0; k < SeaModel::pairs; ++k) {
      lo_[1 + k] = std::log(0.5 * nodes.low_rad_s), hi_[1 + k] = std::log(1.2 * nodes.high_rad_s);
      lo_[1 + SeaModel::pairs + k] = std::log(o.zeta_min), hi_[1 + SeaModel::pairs + k] = std::log(o.zeta_max);
    }
    lo_[1 + 2 * SeaModel::pairs] = std::log(0.2 * nodes.low_rad_s), hi_[1 + 2 * SeaModel::pairs] = std::log(10.0 * nodes.high_rad_s);
    lo_[2 + 2 * SeaModel::pairs] = std::log(o.zeta_zero_min), hi_[2 + 2 * SeaModel::pairs] = std::log(2.0);
    return true;
  }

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
    const SeaModel::Values v = x.values();
    for (std::size_t i = 0; i < nodes.count; ++i) {
      const double m = SeaModel::power(v, nodes.omega[i], jacobian ? dlog : nullptr);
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
    return std::isfinite(cost) ? cost : HUGE_VAL;
  }

  double floor_ = 0.0, scale_ = 1.0;
  double lo_[SeaModel::parameters] = {}, hi_[SeaModel::parameters] = {};
  Matrix<SeaModel::parameters, SeaModel::parameters> normal_ = Matrix<SeaModel::parameters, SeaModel::parameters>::zero();
  double gradient_[SeaModel::parameters] = {};
};

}  // namespace heavekit::runtime
