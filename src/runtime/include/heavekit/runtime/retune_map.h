#pragma once
// The state map of a re-design, for a sea rather than a sine.
//
// A re-design changes the coefficients; the running states hold the old filter's response to
// the past input, and the new filter, had it run on that past, would hold others. What the
// states are not is a transient of the new design's slowest modes: minutes at low cutoffs.
// DiscreteHeaveFilter::retune maps them for a sine at ωp, exactly. A sea is no sine: on a
// 20-s swell (Hs 4 m, seed 3), pole-zero's start-up re-design at 128 s (Ap estimate 0.31 →
// 0.65 m) left a slow excursion to 0.83 m that lasted 150 s, where the new design run from
// power-on on the same record stays within 0.1 m (measured).
//
// Here the new states are the least-squares estimate from the old, for an input that is the
// estimated sea plus a rest the map keeps as it is (the bias, the start's transients):
//     s_new = M s_old,   M = (C_no + R)(C_oo + R)⁻¹,
//     C_no = ∫ Re(S_new(ω) S_old(ω)ᴴ) Φ_aa(ω) dω,   C_oo the same with S_old twice,
// S(ω) the states' responses to a unit acceleration phasor (state_response), Φ_aa the
// acceleration spectrum of a JONSWAP heave spectrum (γ 3.3) at the sea's ωp with variance
// Ap²/2, and R = rest_fraction · diag(C_oo) + σ_b² e_l e_lᵀ: a constant bias is l in both
// designs (l = ω₁²/D₁ · u is 1 at DC), so it passes unchanged. From a design to itself the
// map is the identity.
// M is linear, so the transient correction's basis copies take the same map as the filter
// and the correction's superposition still holds (transient_correction.h).
//
// The quadrature is a log grid over 0.4–8 ωp, 24 points 13 % apart, in T. The map barely sees
// the spectrum's detail: γ 1 for 3.3 moved no power-on time to spec of the 40 cells in
// docs/transients.md by more than 5 s, and 16 or 48 points for 24 none by more than 1 s nor a
// fixed window by 0.05 % (measured). Then one Cholesky factorization over the states in use (5
// for the four families, up to 10 for the higher order). Allocation-free, noexcept, no state.
#include <cmath>
#include <complex>

#include "heavekit/runtime/discrete_filter.h"
#include "heavekit/runtime/jonswap_density.h"
#include "heavekit/runtime/small_matrix.h"

namespace heavekit::runtime {

struct RetuneMapOptions {
  double rest_fraction = 1e-2;  // each state's rest (what is not the sea), of its sea variance
  double gamma = 3.3;           // the sea's JONSWAP peak enhancement
};

struct RetuneMap {
  double m[filter_state_count][filter_state_count] = {};
  bool valid = false;  // false: the map is the identity (a factorization failed; nothing changes)
  // R = C_nn − M C_on (C_nn the new states' covariance, with their rest and the bias): the new
  // states' error after the map, under the same sea; by state index, 0 for states not in use.
  // What retune_transient_rms starts the new design's free response from.
  double residual[filter_state_count][filter_state_count] = {};
};

namespace detail {
// The states' responses at ω, in DiscreteHeaveFilter::read_states' order (absent ones 0).
template <class T>
void state_response_vector(const FilterDesign<T>& d, T omega, std::complex<T> (&s)[filter_state_count]) noexcept {
  const StateResponse<T> r = state_response(d, omega);
  const int middle = d.family == FilterFamily::higher_order ? d.pole_pairs - 2 : 0;
  s[0] = r.l, s[1] = r.b;
  for (int j = 0; j < max_pole_pairs - 2; ++j) {
    s[2 + 2 * j] = j < middle ? r.ml[j] : std::complex<T>(T(0));
    s[3 + 2 * j] = j < middle ? r.mb[j] : std::complex<T>(T(0));
  }
  s[filter_state_count - 3] = r.q;
  s[filter_state_count - 2] = r.x;
  s[filter_state_count - 1] = std::complex<T>(T(0), omega) * r.x;
}

}  // namespace detail

// In T: on a single-precision controller the map is float work (in software double it was 14.6 M
// instructions on an M4F, one sample's 87 ms, measured). The covariances are normalized by
// their diagonal before the factorization, and the rest keeps that well conditioned (at most
// n (1 + 1/rest_fraction) over n states in use), so float serves.
template <class T>
RetuneMap sea_retune_map(const FilterDesign<T>& from, const FilterDesign<T>& to, T omega_p_rad_s, T amplitude_m, T bias_sd_m_s2,
                         const RetuneMapOptions& o = {}) noexcept {
  constexpr int points = 24;
  const T lo = T(-0.916290731874155), hi = T(2.0794415416798357);  // log 0.4, log 8
  RetuneMap map;
  const T wp = omega_p_rad_s, step = (hi - lo) / T(points), gamma = T(o.gamma);
  if (!(wp > T(0)) || !(amplitude_m > T(0)) || !std::isfinite(wp) || !std::isfinite(amplitude_m)) return map;
  // The states either design has (5 for the four families, up to 10 for the higher order):
  // the others map as themselves.
  int in_use[filter_state_count], n = 0;
  {
    std::complex<T> a[filter_state_count], b[filter_state_count];
    detail::state_response_vector(from, wp, a);
    detail::state_response_vector(to, wp, b);
    for (int i = 0; i < filter_state_count; ++i)
      if (std::abs(a[i]) > T(0) || std::abs(b[i]) > T(0)) in_use[n++] = i;
  }
  T shape[points], total = T(0);
  const T first = std::exp(lo + T(0.5) * step), ratio = std::exp(step);
  T r = first;
  for (int k = 0; k < points; ++k, r *= ratio) {
    shape[k] = jonswap_density(r, gamma);
    total += shape[k] * r * step;
  }
  const T scale = amplitude_m * amplitude_m / T(2) / (total * wp);  // heave variance Ap²/2
  T a[filter_state_count][filter_state_count] = {}, cross[filter_state_count][filter_state_count] = {};  // C_oo (lower), C_no
  T nn[filter_state_count][filter_state_count] = {};  // C_nn
  r = first;
  for (int k = 0; k < points; ++k, r *= ratio) {
    const T w = wp * r;
    const T variance = scale * shape[k] * (w * w) * (w * w) * (w * step);  // of the acceleration, this bin
    std::complex<T> old_states[filter_state_count], new_states[filter_state_count];
    detail::state_response_vector(from, w, old_states);
    detail::state_response_vector(to, w, new_states);
    for (int i = 0; i < n; ++i) {
      const std::complex<T> oi = old_states[in_use[i]], ni = new_states[in_use[i]];
      for (int j = 0; j < n; ++j) {
        const std::complex<T> oj = old_states[in_use[j]], nj = new_states[in_use[j]];
        if (j <= i) a[i][j] += variance * (oi.real() * oj.real() + oi.imag() * oj.imag());
        cross[i][j] += variance * (ni.real() * oj.real() + ni.imag() * oj.imag());
        nn[i][j] += variance * (ni.real() * nj.real() + ni.imag() * nj.imag());
      }
    }
  }
  for (int i = 0; i < n; ++i) {  // the rest, kept as it is; a state only the new design has starts from its own
    const T rest = a[i][i] > T(0) ? T(o.rest_fraction) * a[i][i] : T(1);
    a[i][i] += rest, cross[i][i] += rest, nn[i][i] += rest;
  }
  if (in_use[0] == 0) {  // a constant bias: l in both designs
    const T bias = bias_sd_m_s2 * bias_sd_m_s2;
    a[0][0] += bias, cross[0][0] += bias, nn[0][0] += bias;
  }
  T cross_raw[filter_state_count][filter_state_count];  // C_no as it is
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) cross_raw[i][k] = cross[i][k];
  T d[filter_state_count];  // normalized by the diagonal: a unit diagonal to factorize
  for (int i = 0; i < n; ++i) {
    if (!(a[i][i] > T(0)) || !std::isfinite(a[i][i])) return map;
    d[i] = std::sqrt(a[i][i]);
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (j <= i) a[i][j] /= d[i] * d[j];
      cross[i][j] /= d[j];  // M's columns scale with 1/d, its rows stay in the new states' units
    }
  if (!cholesky_lower_in_place(a, n)) return map;
  for (int i = 0; i < filter_state_count; ++i) map.m[i][i] = 1.0;  // the states not in use
  for (int row = 0; row < n; ++row) {  // M's row: Ĉ_oo mᵀ = (Ĉ_no's row)ᵀ, then back to the old states' units
    T z[filter_state_count], x[filter_state_count];
    for (int k = 0; k < n; ++k) {
      T s = cross[row][k];
      for (int i = 0; i < k; ++i) s -= a[k][i] * z[i];
      z[k] = s / a[k][k];
    }
    for (int k = n - 1; k >= 0; --k) {
      T s = z[k];
      for (int i = k + 1; i < n; ++i) s -= a[i][k] * x[i];
      x[k] = s / a[k][k];
    }
    for (int k = 0; k < n; ++k) {
      const double v = double(x[k]) / double(d[k]);
      if (!std::isfinite(v)) return RetuneMap{};
      map.m[in_use[row]][in_use[k]] = v;
    }
  }
  // R = C_nn − M C_on: what the old states cannot tell of the new design's.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double e = double(nn[i][j]);
      for (int k = 0; k < n; ++k) e -= map.m[in_use[i]][in_use[k]] * double(cross_raw[j][k]);
      map.residual[in_use[i]][in_use[j]] = e;
    }
  map.valid = true;
  return map;
}

// The transient a map starts, as the map's own covariances predict it: the new design's free
// response from the states' error after the map (RetuneMap::residual, R), its mean square
// over a window ∑ W_ij R_ij, W the Gramian of the heave's response to unit states over that
// window. Computed at a coarse step, ωp·step = ½ (a twelfth of the sea's period; the transient
// lives in the slow modes, below ωp), the designs' states run in lockstep from unit states
// with no input: up to 11 filters and one 11 × 11 Gramian, no storage of responses. On an M4F
// a block is 11 × 120 filter steps at ωp = 1 rad/s (at 0.25 s for every sea it was 0.58 M
// instructions at the worst sample, measured).
// Into rms_m[b] the RMS over the b-th block_s window from the map, up to the first at or below
// stop_below_m (the later ones then hold that value); false when the map or the coarse
// coefficients are not valid.
//
// Why: a re-design into some of the higher order's tables at high σn² (three critically damped
// pole pairs at 0.03 rad/s and a notch beside them) starts a transient the map cannot avoid,
// its slow states being what the old design never held: on a 22-s swell at σn² 1e-4 the start's
// re-design at 128 s left 5.9 m in the output. Predicted here: 2.1 m RMS over the first minute,
// 1.0 m over 300 s, where five such maps 100 s apart left 0.56 m; pole-zero's there, and either
// family's on a 20-s swell at σn² 1e-6, predicted 0.016-0.046 m over 300 s and left 0.013-0.046 m
// (measured, tests/retune_map_test.cpp).
template <class T, int Blocks>
bool retune_transient_rms(const RetuneMap& map, const FilterDesign<T>& to, T omega_p_rad_s, T block_s, double stop_below_m,
                          double (&rms_m)[Blocks]) noexcept {
  constexpr int ns = filter_state_count;
  for (double& v : rms_m) v = HUGE_VAL;
  if (!map.valid || !(omega_p_rad_s > T(0)) || !(block_s > T(0))) return false;
  const T step_s = std::fmin(T(2), T(0.5) / omega_p_rad_s);
  const FilterCoefficients<T> c = make_coefficients(to, step_s, omega_p_rad_s);
  if (!c.valid) return false;
  int used[ns], count = 0;  // the states the residual reaches
  for (int i = 0; i < ns; ++i) {
    bool any = false;
    for (int j = 0; j < ns; ++j) any = any || map.residual[i][j] != 0.0;
    if (any) used[count++] = i;
  }
  DiscreteHeaveFilter<T> f[ns];
  for (int q = 0; q < count; ++q) {
    f[q].step(c, T(0));
    T s0[ns] = {};
    s0[used[q]] = T(1);
    f[q].write_states(s0, c);
  }
  const int per_block = int(block_s / step_s) > 0 ? int(block_s / step_s) : 1;
  for (int b = 0; b < Blocks; ++b) {
    T w[ns][ns] = {};  // in T: on a single-precision controller, no software double per step
    for (int k = 0; k < per_block; ++k) {
      T h[ns];
      for (int q = 0; q < count; ++q) h[q] = f[q].step(c, T(0)).heave_m;
      for (int q = 0; q < count; ++q)
        for (int r = 0; r <= q; ++r) w[q][r] += h[q] * h[r];
    }
    double ms = 0.0;
    for (int q = 0; q < count; ++q)
      for (int r = 0; r < count; ++r) ms += double(q >= r ? w[q][r] : w[r][q]) * map.residual[used[q]][used[r]];
    rms_m[b] = std::sqrt(std::fmax(ms / double(per_block), 0.0));
    if (!std::isfinite(rms_m[b])) return false;
    if (rms_m[b] <= stop_below_m) {
      for (int later = b + 1; later < Blocks; ++later) rms_m[later] = rms_m[b];
      break;
    }
  }
  return true;
}

// s ← M s, then the input memories for c: the filter runs on as if it had had the new design.
template <class T>
void apply_retune_map(const RetuneMap& map, DiscreteHeaveFilter<T>& filter, const FilterCoefficients<T>& c) noexcept {
  if (!map.valid || !filter.started()) return;
  T s[filter_state_count], t[filter_state_count];
  filter.read_states(s);
  for (int i = 0; i < filter_state_count; ++i) {
    double sum = 0.0;
    for (int k = 0; k < filter_state_count; ++k) sum += map.m[i][k] * double(s[k]);
    if (!std::isfinite(sum)) return;
    t[i] = T(sum);
  }
  filter.write_states(t, c);
}

}  // namespace heavekit::runtime
