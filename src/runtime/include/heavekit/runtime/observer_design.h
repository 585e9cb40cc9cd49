#pragma once
// The Kalman observer of a fitted sea (sea_model_fit.h), designed on the controller: the
// state space of F(s), a bias state, their discretization at the sample rate, and the
// steady-state gain from the discrete Riccati equation. In double whatever the filter's
// type (on a single-precision controller that is software double: docs/observer.md).
//
// F as a cascade, w → L → s/D₁ → … → s/D₄ → Z/D₅ → p, each section with the states
// ξ = (ωk q, q̇) of  q̈ + 2ζk ωk q̇ + ωk² q = u  (the low-pass L's: ωL, ζ = 1/√2):
//     ξ̇ = [0 ωk; −ωk −2ζk ωk] ξ + [0 1]ᵀ u,
// fed by the section before it (its q̇; L's ωL² q) and L by K w. The system matrix is lower
// block triangular, so its eigenvalues are the sections' own, whatever rounding does to the
// couplings: it stays stable in float. Heave p = Cp x, rate Cv = Cp A, and with relative
// degree 6 the acceleration p̈ = Cp A² x carries no w. The accelerometer, gravity removed:
//     a_k = Cp A² x(t_k) + b_k + n_k,   n_k white of variance σn² fs,   ḃ = √qb ν
// (σn² two-sided, core/units.h: Snn(ω) = σn²). Sampled exactly (Φ = e^{AT}, Qd the integral
// of e^{Aτ} Q e^{Aᵀτ}, by scaling and squaring), the prior covariance of the steady state
// solves the discrete Riccati equation
//     P = Φ P Φᵀ − Φ P Hᵀ (H P Hᵀ + R)⁻¹ H P Φᵀ + Qd,
// found by the structure-preserving doubling algorithm (Chu, Fan, Lin 2005): quadratic
// convergence, some 20 iterations of a few 9×9 products, where the plain recursion would
// need as many steps as the slowest time constant has samples.
#include <cmath>
#include <cstddef>

#include "heavekit/runtime/sea_model_fit.h"
#include "heavekit/runtime/small_matrix.h"

namespace heavekit::runtime {

struct ObserverDesign {
  static constexpr std::size_t sections = SeaModel::pairs + 1;  // the low-pass first, then the pairs
  static constexpr std::size_t sea_states = 2 * sections, states = sea_states + 1;  // the bias last
  using Square = Matrix<states, states>;
  using Row = Matrix<1, states>;
  Square A, Phi, Qd;
  Square P_prior;           // steady-state prior covariance (the Riccati solution)
  Row H, Cp, Cv;            // acceleration (with the bias), heave, heave rate
  Matrix<states, 1> K;      // steady-state gain: x += K (a − H x⁻)
  Matrix<sea_states, sea_states> sea_covariance;  // the sea states' stationary covariance
  double R = 0.0;           // σn² fs
  double heave_sd_m = 0.0;  // √(Cp P⁺ Cpᵀ) in the steady state: the observer's own error estimate
  double heave_rms_m = 0.0; // √(Cp Σ Cpᵀ): the model's heave
  int riccati_iterations = 0;
  bool valid = false;
};

// What scales a model of heave RMS heave_rms_m to a sea of amplitude Ap, as the sea-state
// estimate defines it (Ap = √2 · RMS): the factor on the model's variance, Ap² / (2 RMS²), so
// on its gain K the factor's root. Both the observer's default sea and the power-on estimate's
// are scaled so.
inline double amplitude_variance_scale(double amplitude_m, double heave_rms_m) noexcept {
  return amplitude_m * amplitude_m / (2.0 * heave_rms_m * heave_rms_m);
}

struct ObserverDesignOptions {
  double sample_rate_hz = 100.0;
  double sigma2 = 1e-4;            // σn² [(m/s²)²·s]
  double bias_walk_m2_s5 = 1e-10;  // qb in the model (0 would freeze the bias estimate once steady)
  int max_riccati_iterations = 60;
};

namespace observer_detail {

// m = x y, or m = x yᵀ with transpose_y: operator*'s loops and sums, into storage the
// caller holds (a few matrices in place of an expression's temporaries: the discretization's
// stack on a controller, 47 kB with temporaries on an M7, measured).
template <bool transpose_y = false, std::size_t R, std::size_t K, std::size_t C, std::size_t YR, std::size_t YC>
void multiply_into(Matrix<R, C>& m, const Matrix<R, K>& x, const Matrix<YR, YC>& y) noexcept {
  static_assert(transpose_y ? (YR == C && YC == K) : (YR == K && YC == C), "multiply_into: shapes");
  m = Matrix<R, C>::zero();
  for (std::size_t i = 0; i < R; ++i)
    for (std::size_t k = 0; k < K; ++k) {
      const double v = x.a[i][k];
      if (v == 0.0) continue;
      for (std::size_t j = 0; j < C; ++j) m.a[i][j] += v * (transpose_y ? y.a[j][k] : y.a[k][j]);
    }
}

template <std::size_t N>
void exponential_and_noise(const Matrix<N, N>& A, const Matrix<N, N>& Q, double T, Matrix<N, N>& Phi, Matrix<N, N>& Qd) noexcept {
  double norm = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    double row = 0.0;
    for (std::size_t j = 0; j < N; ++j) row += std::fabs(A(i, j));
    norm = std::fmax(norm, row);
  }
  int squarings = 0;
  while (norm * T / std::ldexp(1.0, squarings) > 0.25 && squarings < 40) ++squarings;
  const double h = T / std::ldexp(1.0, squarings);
  // Φ_h = Σ (Ah)^k/k!;  Qd_h = Σ_{k≥1} h^k/k! L^{k−1}(Q), L(X) = AX + XAᵀ (Qd' = AQd + QdAᵀ + Q).
  Phi = Matrix<N, N>::identity();
  Matrix<N, N> term = Matrix<N, N>::identity(), L = Q, product, other;
  Qd = Matrix<N, N>::zero();
  double factor = 1.0;
  for (int k = 1; k <= 12; ++k) {
    multiply_into(product, A, term);
    const double step = h / double(k);
    factor *= step;
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t j = 0; j < N; ++j) {
        term.a[i][j] = step * product.a[i][j];
        Phi.a[i][j] += term.a[i][j];
        Qd.a[i][j] += factor * L.a[i][j];
      }
    multiply_into(product, A, L);
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t j = 0; j < N; ++j) L.a[i][j] = product.a[i][j] + product.a[j][i];
  }
  for (int i = 0; i < squarings; ++i) {
    multiply_into(product, Phi, Qd);
    multiply_into<true>(other, product, Phi);
    Qd = Qd + other;
    multiply_into(product, Phi, Phi);
    Phi = product;
  }
  symmetrize(Qd);
}

}  // namespace observer_detail

// The sea states whitened, x = L x̃ with Σ = L Lᵀ (Cholesky, L lower triangular): x̃'s
// stationary covariance is I, so heave Cp x̃ and acceleration H x̃ are no longer small
// differences of large terms. In the cascade's coordinates they were: H entries of ±1000 on
// unit-variance states for an acceleration of 1 m/s², and float rounded them to 5 mm RMS of
// heave against double on a Hs 4 m sea with one model (measured). L⁻¹ Φ L keeps Φ's pattern
// (column j only up to (i | 1)), since L is lower triangular, so its eigenvalues are still
// its 2 × 2 diagonal blocks' own: float cannot move them far.
inline bool whiten(ObserverDesign& d) noexcept {
  using D = ObserverDesign;
  constexpr std::size_t n = D::states, ns = D::sea_states;
  D::Square L = D::Square::identity();
  for (std::size_t j = 0; j < ns; ++j) {  // Cholesky of the sea covariance
    double diag = d.sea_covariance(j, j);
    for (std::size_t k = 0; k < j; ++k) diag -= L(j, k) * L(j, k);
    if (!(diag > 0.0)) return false;
    L(j, j) = std::sqrt(diag);
    for (std::size_t i = j + 1; i < ns; ++i) {
      double v = d.sea_covariance(i, j);
      for (std::size_t k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v / L(j, j);
    }
  }
  D::Square Linv = D::Square::identity();
  if (!solve(L, Linv)) return false;
  d.A = Linv * d.A * L;
  d.Phi = Linv * d.Phi * L;
  d.Qd = Linv * d.Qd * transpose(Linv);
  d.P_prior = Linv * d.P_prior * transpose(Linv);
  d.K = Linv * d.K;
  d.H = d.H * L;
  d.Cp = d.Cp * L;
  d.Cv = d.Cv * L;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = (i | 1u) + 1; j < n; ++j) {  // exactly the pattern, whatever rounding left
      if (i + 1 < n) d.A(i, j) = d.Phi(i, j) = 0.0;
    }
  for (std::size_t j = 0; j + 1 < n; ++j) d.A(n - 1, j) = d.Phi(n - 1, j) = 0.0;
  symmetrize(d.Qd);
  symmetrize(d.P_prior);
  d.sea_covariance = Matrix<ns, ns>::identity();
  return all_finite(d.Phi) && all_finite(d.K);
}

// The model's sampled state space into d, in the cascade's coordinates (not whitened): A,
// Φ, Qd, H, Cp, Cv, R, the sea's stationary covariance and heave_rms_m; no Riccati solve, no
// gain. Enough for a time-varying filter in double (power_on_estimate.h).
inline void discretize_sea_model(const SeaModel& m, const ObserverDesignOptions& o, ObserverDesign& d) noexcept {
  using D = ObserverDesign;
  constexpr std::size_t ns = D::sea_states;
  d.A = D::Square::zero();
  // Section 0, the low-pass: ξ = (ωL q, q̇), q̈ + √2 ωL q̇ + ωL² q = K w, output ωL² q = ωL ξ₁.
  const double wl = m.omega_lowpass;
  d.A(0, 1) = wl;
  d.A(1, 0) = -wl;
  d.A(1, 1) = -std::sqrt(2.0) * wl;
  for (int k = 0; k < SeaModel::pairs; ++k) {
    const std::size_t i = std::size_t(2 * (k + 1));
    const double w = m.omega(k), z = m.zeta(k);
    d.A(i, i + 1) = w;
    d.A(i + 1, i) = -w;
    d.A(i + 1, i + 1) = -2.0 * z * w;
    if (k == 0) d.A(i + 1, 0) = wl;      // fed by the low-pass's output
    else d.A(i + 1, i - 1) = 1.0;        // fed by the previous section's q̇
  }
  constexpr std::size_t last = 2 * SeaModel::pairs;  // the last section's first state
  const double gain = std::exp(m.log_gain), w4 = m.omega(SeaModel::pairs - 1), z4 = m.zeta(SeaModel::pairs - 1);
  const double wz = std::exp(m.log_omega_zero), zz = std::exp(m.log_zeta_zero);
  d.Cp = D::Row::zero();
  d.Cp(0, last - 1) = 1.0;  // the last section's direct term: its input, the section before's q̇
  d.Cp(0, last) = (wz * wz - w4 * w4) / w4;
  d.Cp(0, last + 1) = 2.0 * zz * wz - 2.0 * z4 * w4;
  d.Cv = d.Cp * d.A;
  d.H = d.Cv * d.A;
  d.H(0, ns) = 1.0;
  D::Square Q = D::Square::zero();
  Q(1, 1) = gain * gain;
  Q(ns, ns) = o.bias_walk_m2_s5;
  const double T = 1.0 / o.sample_rate_hz;
  observer_detail::exponential_and_noise(d.A, Q, T, d.Phi, d.Qd);
  d.R = o.sigma2 * o.sample_rate_hz;

  // The sea's stationary covariance: Σ = Σ_k Φ^k Qd Φ^kᵀ by doubling (Smith).
  Matrix<ns, ns>& S = d.sea_covariance;
  Matrix<ns, ns> F, FS, next;
  for (std::size_t i = 0; i < ns; ++i)
    for (std::size_t j = 0; j < ns; ++j) S(i, j) = d.Qd(i, j), F(i, j) = d.Phi(i, j);
  for (int it = 0; it < 64; ++it) {
    observer_detail::multiply_into(FS, F, S);
    observer_detail::multiply_into<true>(next, FS, F);
    double change = 0.0, size = 0.0;
    for (std::size_t i = 0; i < ns; ++i)
      for (std::size_t j = 0; j < ns; ++j) {
        next.a[i][j] = S.a[i][j] + next.a[i][j];
        change = std::fmax(change, std::fabs(next.a[i][j] + (-1.0) * S.a[i][j]));
        size = std::fmax(size, std::fabs(next.a[i][j]));
      }
    observer_detail::multiply_into(FS, F, F);
    F = FS;
    S = next;
    if (!(change > 1e-13 * size)) break;
  }
  symmetrize(S);
  d.heave_rms_m = 0.0;
  for (std::size_t i = 0; i < ns; ++i)
    for (std::size_t j = 0; j < ns; ++j) d.heave_rms_m += d.Cp(0, i) * S(i, j) * d.Cp(0, j);
  d.heave_rms_m = std::sqrt(std::fmax(d.heave_rms_m, 0.0));
}

// noexcept; `valid` false when the model or the Riccati iteration gave nothing finite.
inline ObserverDesign design_observer(const SeaModel& m, const ObserverDesignOptions& o) noexcept {
  using D = ObserverDesign;
  constexpr std::size_t n = D::states;
  D d;
  discretize_sea_model(m, o, d);

  // SDA on the dual (control) form with A₀ = Φᵀ, G₀ = Hᵀ R⁻¹ H, H₀ = Qd:
  //   W = I + G H;  A ← A W⁻¹ A;  G ← G + A W⁻¹ G Aᵀ;  H ← H + Aᵀ H W⁻¹ A;  H → P.
  D::Square Ak = transpose(d.Phi), Gk = (1.0 / d.R) * (transpose(d.H) * d.H), Hk = d.Qd;
  bool converged = false;
  for (d.riccati_iterations = 1; d.riccati_iterations <= o.max_riccati_iterations; ++d.riccati_iterations) {
    const D::Square W = D::Square::identity() + Gk * Hk;
    D::Square WA = Ak, WG = Gk;  // W⁻¹ A, W⁻¹ G
    if (!solve(W, WA) || !solve(W, WG)) return d;
    const D::Square nextH = Hk + transpose(Ak) * (Hk * WA);
    Gk = Gk + Ak * WG * transpose(Ak);
    Ak = Ak * WA;
    symmetrize(Gk);
    const double change = max_abs(nextH + (-1.0) * Hk), size = max_abs(nextH);
    Hk = nextH;
    symmetrize(Hk);
    if (!all_finite(Hk)) return d;
    if (change <= 1e-12 * size) {
      converged = true;
      break;
    }
  }
  if (!converged) return d;
  // SDA's W = I + G H is ill-conditioned when R is small (G ∝ 1/R): its P is 0.2–1.5 % off the
  // plain recursion's (measured, tests/observer_test.cpp). Two Newton (Hewer) steps from it
  // fix that: for the gain of P, the closed loop's Stein equation
  //   P = (Φ − L H) P (Φ − L H)ᵀ + L R Lᵀ + Qd,   L = Φ P Hᵀ / (H P Hᵀ + R),
  // solved by doubling (well conditioned: Φ − L H is stable), converges quadratically.
  for (int newton = 0; newton < 2; ++newton) {
    const Matrix<n, 1> PH = Hk * transpose(d.H);
    const double s = (d.H * PH)(0, 0) + d.R;
    const Matrix<n, 1> L = (1.0 / s) * (d.Phi * PH);
    D::Square F = d.Phi + (-1.0) * (L * d.H), S = d.Qd + d.R * (L * transpose(L));
    for (int it = 0; it < 48; ++it) {  // 2^48 samples: any closed loop has decayed
      const D::Square next = S + F * S * transpose(F);
      F = F * F;
      const double change = max_abs(next + (-1.0) * S), size = max_abs(next);
      S = next;
      if (!(change > 1e-14 * size)) break;
    }
    symmetrize(S);
    if (!all_finite(S)) return d;
    Hk = S;
  }
  d.P_prior = Hk;
  const Matrix<n, 1> PH = d.P_prior * transpose(d.H);
  const double innovation = (d.H * PH)(0, 0) + d.R;
  if (!(innovation > 0.0)) return d;
  d.K = (1.0 / innovation) * PH;
  double heave_var = 0.0;  // Cp P⁺ Cpᵀ = Cp P Cpᵀ − (Cp P Hᵀ)²/(H P Hᵀ + R)
  const Matrix<n, 1> PC = d.P_prior * transpose(d.Cp);
  const double cph = (d.Cp * PH)(0, 0);
  heave_var = (d.Cp * PC)(0, 0) - cph * cph / innovation;
  d.heave_sd_m = std::sqrt(std::fmax(heave_var, 0.0));
  d.valid = all_finite(d.K) && all_finite(d.Phi) && std::isfinite(d.heave_sd_m);
  if (d.valid) d.valid = whiten(d);
  return d;
}

}  // namespace heavekit::runtime
