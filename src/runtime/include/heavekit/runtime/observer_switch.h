#pragma once
// The observer's bumpless switch to a new design: its state mapped from the old filter's.
//
// The new sea state is E[x | m] under the new model's stationary covariance Σ, m the old
// filter's heave, rate and sea acceleration read as a measurement of the new model's three
// rows C with m's own error covariance E (from the old filter's P): a Kalman update from the
// prior, x = G m, G = Σ Cᵀ (C Σ Cᵀ + E)⁻¹, covariance Σ − G C Σ. That covariance starts the
// time-varying gain, which then learns fast what the mapping could not carry over (a steady
// gain on the mapped state left 0.1–0.25 m for minutes at each switch, measured). The bias
// carries over as it is.
//
// Before, m was taken as exact in the mean (G = Σ Cᵀ (C Σ Cᵀ)⁻¹) and E only added to the
// covariance, Σ − G C Σ + G E Gᵀ: the same to first order in E, but unbounded as E grows (an
// old estimate as uncertain as the new sea itself gave a covariance 10⁶ × Σ, and heave errors of
// 160 m on an 18-s swell, measured with E scaled up to find the form's limit). The update's
// covariance never exceeds Σ, and its mean shrinks toward the prior as E grows.
#include <cstddef>

#include "heavekit/runtime/observer_design.h"
#include "heavekit/runtime/small_matrix.h"

namespace heavekit::runtime {

// old_rows: the old filter's heave, rate and acceleration rows; old_x its state, old_P its
// posterior covariance. Into `x` the mapped state, into `conditional` its sea covariance.
// False when C Σ Cᵀ + E is singular: then the sea states are 0 and `conditional` is Σ.
template <class T>
bool map_observer_state(const Matrix<3, ObserverDesign::states>& old_rows, const T (&old_x)[ObserverDesign::states],
                        const ObserverDesign::Square& old_P, const ObserverDesign& d, T (&x)[ObserverDesign::states],
                        Matrix<ObserverDesign::sea_states, ObserverDesign::sea_states>& conditional) noexcept {
  constexpr std::size_t n = ObserverDesign::states, ns = ObserverDesign::sea_states;
  double values[3] = {0.0, 0.0, 0.0};
  for (int r = 0; r < 3; ++r)
    for (std::size_t i = 0; i < n; ++i) values[r] += old_rows(std::size_t(r), i) * double(old_x[i]);
  const Matrix<3, 3> E = old_rows * old_P * transpose(old_rows);
  Matrix<3, ns> C;
  for (std::size_t j = 0; j < ns; ++j) C(0, j) = d.Cp(0, j), C(1, j) = d.Cv(0, j), C(2, j) = d.H(0, j);
  const Matrix<ns, 3> SC = d.sea_covariance * transpose(C);
  Matrix<3, ns> Gt = transpose(SC);  // Gᵀ = (C Σ Cᵀ + E)⁻¹ C Σ
  const bool mapped = solve(C * SC + E, Gt);
  for (std::size_t i = 0; i < ns; ++i) {
    double s = 0.0;
    if (mapped)
      for (int k = 0; k < 3; ++k) s += Gt(std::size_t(k), i) * values[k];
    x[i] = T(s);
  }
  x[n - 1] = old_x[n - 1];
  conditional = d.sea_covariance;
  if (!mapped) return false;
  const Matrix<ns, 3> G = transpose(Gt);
  conditional = d.sea_covariance + (-1.0) * (G * transpose(SC));
  return true;
}

}  // namespace heavekit::runtime
