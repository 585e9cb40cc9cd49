#pragma once
// The discretized heave filter: coefficients (const, shareable) apart from state (owned).
//
// Every family is one cascade in continuous time,
//     u ─► [s²/D₁, ω₁ s/D₁] ─► e = hp + (a/ω₁)·bp ─► Π N_j/D_j ─► K (s − z)/(s − p) ─► 1/D_m ─► p̂
// which is s²/D² (standard, a = 0, K = 1, z = p), s(s + a)/D² (zero displacement), and
// s²/D² · K(s − z)/(s − p) (pole-zero; lead-lag with K = v, z = −w, p = −vw), D = s² + 2ζωc s + ωc²,
// D₁ = D_m = D and no middle sections. The higher-order family (design/higher_order.h),
// K s² Π_{j}(s² + c_j s + d_j) / Π_{k=1..m}(s² + 2ζ_k ω_k s + ω_k²), puts its pairs in D₁,
// D_m and m − 2 middle sections N_j/D_j, with no first-order section (z = p).
// The sections, in state-space form with physically meaningful states:
//   state-variable section:  l' = ω b,  b' = ω (u − l − 2ζ b);   hp = u − l − 2ζ b,  bp = b
//   middle section:          the same states;   N/D · u = hp + (c/ω) b + (d/ω²) l
//   first order:             q' = p q + e;                          f = K e + K (p − z) q
//   position section:        x' = v,  v' = f − ω² x − 2ζω v;        p̂ = x, heave rate = v
#include <cmath>
#include <complex>

namespace heavekit::runtime {

enum class FilterFamily : unsigned char { standard, lead_lag, zero_displacement, pole_zero, higher_order };

inline constexpr int max_pole_pairs = 5;  // the higher-order family's order ≤ 10
inline constexpr int filter_state_count = 5 + 2 * (max_pole_pairs - 2);  // l, b, three middle sections' two, q, x, v

template <class T>
struct FilterDesign {
  FilterFamily family = FilterFamily::standard;
  T omega_c_rad_s = T(0.1);
  T zeta = T(0.70710678118654752);
  T a_rad_s = T(0);                            // zero displacement
  T v = T(1), w_rad_s = T(0);                  // lead-lag
  T gain = T(1), zero_rad_s = T(-1), pole_rad_s = T(-1);  // pole-zero; gain is also the higher order's K
  // Higher order: m pole pairs (ω_k, ζ_k) and m − 2 zero pairs (c_j, d_j). omega_c_rad_s is
  // then its pole-zero start's cutoff, the scale of the settling time and the drift monitor.
  int pole_pairs = 0;
  T pole_omega_rad_s[max_pole_pairs] = {}, pole_zeta[max_pole_pairs] = {};
  T zero_c_rad_s[max_pole_pairs - 2] = {}, zero_d_rad2_s2[max_pole_pairs - 2] = {};
};

template <class T>
struct Section2 {  // increment form of a 2-state section
  T m11, m12, m21, m22, n1, n2;
};

template <class T>
struct MiddleSection {  // N/D = hp + (c/ω) b + (d/ω²) l
  Section2<T> states;
  T zeta, c_over_omega, d_over_omega2;
};

template <class T>
struct FilterCoefficients {
  Section2<T> svf, position;
  MiddleSection<T> middle[max_pole_pairs - 2] = {};
  int middle_count = 0;
  T q_m = T(0), q_n = T(0);        // first order: q += q_m q + q_n (e[k] + e[k+1])
  T fo_gain = T(1), fo_q = T(0);   // f = fo_gain e + fo_q q
  T zeta = T(0.70710678118654752), displaced = T(0);  // a/ωc
  bool valid = false;
};

namespace detail {
// M = (I − A h/2)⁻¹ A h and N = (I − A h/2)⁻¹ B h/2 for a 2×2 A and B = (0, b2)ᵀ.
template <class T>
Section2<T> trapezoidal(T a11, T a12, T a21, T a22, T b2, T h) noexcept {
  const T p11 = T(1) - a11 * h / 2, p12 = -a12 * h / 2, p21 = -a21 * h / 2, p22 = T(1) - a22 * h / 2;
  const T det = p11 * p22 - p12 * p21;
  const T i11 = p22 / det, i12 = -p12 / det, i21 = -p21 / det, i22 = p11 / det;
  Section2<T> s;
  s.m11 = (i11 * a11 + i12 * a21) * h;
  s.m12 = (i11 * a12 + i12 * a22) * h;
  s.m21 = (i21 * a11 + i22 * a21) * h;
  s.m22 = (i21 * a12 + i22 * a22) * h;
  s.n1 = i12 * b2 * h / 2;
  s.n2 = i22 * b2 * h / 2;
  return s;
}
}  // namespace detail

namespace detail {
// The cascade's parameters (see the top of this file) for any family.
template <class T>
struct Cascade {
  T w1, zeta1, a, gain, zero, pole, wm, zetam;
  int middle = 0;
  T mw[max_pole_pairs - 2], mzeta[max_pole_pairs - 2], mc[max_pole_pairs - 2], md[max_pole_pairs - 2];
};

template <class T>
Cascade<T> cascade_of(const FilterDesign<T>& d) noexcept {
  Cascade<T> c{d.omega_c_rad_s, d.zeta, T(0), T(1), T(-1), T(-1), d.omega_c_rad_s, d.zeta, 0, {}, {}, {}, {}};
  if (d.family == FilterFamily::pole_zero) {
    c.gain = d.gain;
    c.zero = d.zero_rad_s;
    c.pole = d.pole_rad_s;
  } else if (d.family == FilterFamily::lead_lag) {
    c.gain = d.v;
    c.zero = -d.w_rad_s;
    c.pole = -d.v * d.w_rad_s;
  } else if (d.family == FilterFamily::zero_displacement) {
    c.a = d.a_rad_s;
  } else if (d.family == FilterFamily::higher_order) {
    const int m = d.pole_pairs;
    if (m < 3 || m > max_pole_pairs) {
      c.w1 = T(NAN);  // refused by make_coefficients
      return c;
    }
    c.gain = d.gain;
    c.w1 = d.pole_omega_rad_s[0], c.zeta1 = d.pole_zeta[0];
    c.wm = d.pole_omega_rad_s[m - 1], c.zetam = d.pole_zeta[m - 1];
    c.middle = m - 2;
    for (int j = 0; j < m - 2; ++j) {
      c.mw[j] = d.pole_omega_rad_s[j + 1], c.mzeta[j] = d.pole_zeta[j + 1];
      c.mc[j] = d.zero_c_rad_s[j], c.md[j] = d.zero_d_rad2_s2[j];
    }
  }
  return c;
}
}  // namespace detail

// Coefficients for sample period Ts, prewarped at ωp (pass ωp = 0 for no prewarping).
// Returns coefficients with valid = false (and leaves nothing half-set) for a design that
// is not finite, has ωc ≤ 0, ζ ≤ 0, or an unstable added pole, or a higher order outside 6..10.
template <class T>
FilterCoefficients<T> make_coefficients(const FilterDesign<T>& d, T sample_period_s, T prewarp_omega_rad_s) noexcept {
  FilterCoefficients<T> c;
  const detail::Cascade<T> k = detail::cascade_of(d);
  const T gain = k.gain, zero = k.zero, pole = k.pole, h0 = sample_period_s;
  bool finite = std::isfinite(k.w1) && std::isfinite(k.zeta1) && std::isfinite(k.wm) && std::isfinite(k.zetam) &&
                std::isfinite(gain) && std::isfinite(zero) && std::isfinite(pole) && std::isfinite(k.a) && std::isfinite(h0);
  bool positive = k.w1 > T(0) && k.zeta1 > T(0) && k.wm > T(0) && k.zetam > T(0);
  for (int j = 0; j < k.middle; ++j) {
    finite = finite && std::isfinite(k.mw[j]) && std::isfinite(k.mzeta[j]) && std::isfinite(k.mc[j]) && std::isfinite(k.md[j]);
    positive = positive && k.mw[j] > T(0) && k.mzeta[j] > T(0);
  }
  if (!finite || !positive || !(pole < T(0)) || !(h0 > T(0))) return c;
  // Prewarping: Tustin with step h_w maps ω_p exactly, h_w = (2/ωp) tan(ωp h/2).
  T h = h0;
  const T x = prewarp_omega_rad_s * h0 / 2;
  if (prewarp_omega_rad_s > T(0) && x < T(1.5)) h = T(2) * std::tan(x) / prewarp_omega_rad_s;
  c.svf = detail::trapezoidal(T(0), k.w1, -k.w1, -T(2) * k.zeta1 * k.w1, k.w1, h);
  c.position = detail::trapezoidal(T(0), T(1), -k.wm * k.wm, -T(2) * k.zetam * k.wm, T(1), h);
  for (int j = 0; j < k.middle; ++j) {
    const T w = k.mw[j];
    c.middle[j] = {detail::trapezoidal(T(0), w, -w, -T(2) * k.mzeta[j] * w, w, h), k.mzeta[j], k.mc[j] / w, k.md[j] / (w * w)};
  }
  c.middle_count = k.middle;
  if (d.family != FilterFamily::higher_order) {
    const T den = T(1) - pole * h / 2;
    c.q_m = pole * h / den;
    c.q_n = h / (T(2) * den);
  }
  c.fo_gain = gain;
  c.fo_q = gain * (pole - zero);  // 0 for the higher order (z = p)
  c.zeta = k.zeta1;
  c.displaced = k.a / k.w1;
  c.valid = true;
  return c;
}

// The steady-state response of each state to a unit input phasor e^{iωt}, from the
// continuous cascade at s = iω (the prewarped trapezoidal states share it at ωp):
//   l = ω₁²/D₁,  b = ω₁ s/D₁,  e = s(s + a)/D₁,  middle j: l_j, b_j of its input e_j,
//   q = e_m/(s − p),  x = K e_m (s − z)/((s − p) D_m),  v = s x.
template <class T>
struct StateResponse {
  std::complex<T> l, b, q, x;
  std::complex<T> ml[max_pole_pairs - 2], mb[max_pole_pairs - 2];
};

template <class T>
StateResponse<T> state_response(const FilterDesign<T>& d, T omega_rad_s) noexcept {
  const detail::Cascade<T> k = detail::cascade_of(d);
  const std::complex<T> s(T(0), omega_rad_s);
  // 1/z by its conjugate: std::complex's division calls a library routine (__divsc3) that
  // guards against overflow these denominators never approach; a re-design takes this 50 times (retune_map.h).
  auto inverse = [](std::complex<T> z) { return std::conj(z) / (z.real() * z.real() + z.imag() * z.imag()); };
  StateResponse<T> r;
  const std::complex<T> inverse_d1 = inverse(s * s + T(2) * k.zeta1 * k.w1 * s + k.w1 * k.w1);
  r.l = k.w1 * k.w1 * inverse_d1;
  r.b = k.w1 * s * inverse_d1;
  std::complex<T> e = s * (s + k.a) * inverse_d1;
  for (int j = 0; j < k.middle; ++j) {
    const std::complex<T> inverse_d = inverse(s * s + T(2) * k.mzeta[j] * k.mw[j] * s + k.mw[j] * k.mw[j]);
    r.ml[j] = k.mw[j] * k.mw[j] * inverse_d * e;
    r.mb[j] = k.mw[j] * s * inverse_d * e;
    e *= (s * s + k.mc[j] * s + k.md[j]) * inverse_d;
  }
  const std::complex<T> Dm = s * s + T(2) * k.zetam * k.wm * s + k.wm * k.wm, inverse_pole = inverse(s - k.pole);
  r.q = d.family == FilterFamily::higher_order ? std::complex<T>(T(0)) : e * inverse_pole;
  r.x = k.gain * e * (s - k.zero) * inverse_pole * inverse(Dm);
  return r;
}

// A state accumulated with Kahan's compensated summation: the increments are O(ωc·Ts)
// of the state, and plain float addition would drop their low bits every sample.
template <class T>
struct CompensatedState {
  T value = T(0), carry = T(0);
  void add(T increment) noexcept {
    const T y = increment - carry;
    const T t = value + y;
    carry = (t - value) - y;
    value = t;
  }
};

template <class T>
struct HeaveOutput {
  T heave_m = T(0);
  T heave_rate_m_s = T(0);
};

// The filter's state. step() is noexcept, allocation-free and branch-light; it assumes a
// finite input (the adaptive filter rejects bad samples before they get here).
template <class T>
class DiscreteHeaveFilter {
 public:
  void reset() noexcept { *this = DiscreteHeaveFilter{}; }

  HeaveOutput<T> step(const FilterCoefficients<T>& c, T u) noexcept {
    if (!started_) {
      u_prev_ = u;  // start from rest with the first sample as the previous input
      e_prev_ = T(0);
      for (T& in : m_in_prev_) in = T(0);
      started_ = true;
    }
    // State-variable section; hp and bp at k+1 from the new state and input.
    const T su = u_prev_ + u;
    const T l = l_.value, b = b_.value;
    l_.add(c.svf.m11 * l + c.svf.m12 * b + c.svf.n1 * su);
    b_.add(c.svf.m21 * l + c.svf.m22 * b + c.svf.n2 * su);
    const T hp = u - l_.value - T(2) * c.zeta * b_.value;
    T e = hp + c.displaced * b_.value;
    for (int j = 0; j < c.middle_count; ++j) {  // middle sections (higher order)
      const MiddleSection<T>& m = c.middle[j];
      const T sm = m_in_prev_[j] + e, ml = ml_[j].value, mb = mb_[j].value;
      ml_[j].add(m.states.m11 * ml + m.states.m12 * mb + m.states.n1 * sm);
      mb_[j].add(m.states.m21 * ml + m.states.m22 * mb + m.states.n2 * sm);
      m_in_prev_[j] = e;
      e = e - ml_[j].value - T(2) * m.zeta * mb_[j].value + m.c_over_omega * mb_[j].value + m.d_over_omega2 * ml_[j].value;
    }
    // First order.
    q_.add(c.q_m * q_.value + c.q_n * (e_prev_ + e));
    const T f = c.fo_gain * e + c.fo_q * q_.value;
    // Position section.
    const T sf = f_prev_ + f;
    const T x = x_.value, v = v_.value;
    x_.add(c.position.m11 * x + c.position.m12 * v + c.position.n1 * sf);
    v_.add(c.position.m21 * x + c.position.m22 * v + c.position.n2 * sf);
    u_prev_ = u;
    e_prev_ = e;
    f_prev_ = f;
    return output();
  }

  // Bumpless re-design. The old states hold the old filter's response to the recent input;
  // the new filter would have had other internal states, and the difference would decay as
  // a transient lasting ~1/ωc (hundreds of seconds at low cutoffs). So: read the input's
  // phasor at ωp off the position and rate, c = (x − i v/ωp) / X_old(iωp), and move each
  // internal state from its old steady-state part Re(S_old c) to the new one Re(S_new c),
  // keeping the rest (bias part and transients). The output moves to Re(X_new c), the new
  // filter's own estimate: a step of |X_new − X_old|·|c|, millimetres for usual changes.
  // Exact for a sine at ωp only; the adaptive filter maps its states for the estimated sea
  // instead (retune_map.h), which this leaves 0.8 m off for minutes on a 20-s swell.
  void retune(const FilterDesign<T>& from, const FilterDesign<T>& to, const FilterCoefficients<T>& c,
              T omega_p_rad_s) noexcept {
    if (!started_ || !(omega_p_rad_s > T(0))) return;
    const StateResponse<T> a = state_response(from, omega_p_rad_s), n = state_response(to, omega_p_rad_s);
    const std::complex<T> phasor = std::complex<T>(x_.value, -v_.value / omega_p_rad_s) / a.x;
    if (!std::isfinite(phasor.real()) || !std::isfinite(phasor.imag())) return;
    const std::complex<T> rate(T(0), omega_p_rad_s);
    const T l = l_.value + ((n.l - a.l) * phasor).real(), b = b_.value + ((n.b - a.b) * phasor).real();
    const T q = q_.value + ((n.q - a.q) * phasor).real();
    const T x = (n.x * phasor).real(), v = (rate * n.x * phasor).real();
    T ml[max_pole_pairs - 2], mb[max_pole_pairs - 2];
    bool finite = std::isfinite(l) && std::isfinite(b) && std::isfinite(q) && std::isfinite(x) && std::isfinite(v);
    for (int j = 0; j < c.middle_count; ++j) {
      ml[j] = ml_[j].value + ((n.ml[j] - a.ml[j]) * phasor).real();
      mb[j] = mb_[j].value + ((n.mb[j] - a.mb[j]) * phasor).real();
      finite = finite && std::isfinite(ml[j]) && std::isfinite(mb[j]);
    }
    if (!finite) return;
    l_ = {l, T(0)};
    b_ = {b, T(0)};
    q_ = {q, T(0)};
    x_ = {x, T(0)};
    v_ = {v, T(0)};
    for (int j = 0; j < c.middle_count; ++j) ml_[j] = {ml[j], T(0)}, mb_[j] = {mb[j], T(0)};
    reseat_memories(c);
  }

  // The states as one vector, l, b, (ml_j, mb_j) for j = 0..2, q, x, v: what a linear map of
  // them reads and writes (retune_map.h). write_states() sets the input memories the next
  // step reads from them, for the coefficients c it will run with.
  void read_states(T (&s)[filter_state_count]) const noexcept {
    s[0] = l_.value, s[1] = b_.value;
    for (int j = 0; j < max_pole_pairs - 2; ++j) s[2 + 2 * j] = ml_[j].value, s[3 + 2 * j] = mb_[j].value;
    s[filter_state_count - 3] = q_.value, s[filter_state_count - 2] = x_.value, s[filter_state_count - 1] = v_.value;
  }
  void write_states(const T (&s)[filter_state_count], const FilterCoefficients<T>& c) noexcept {
    if (!started_) return;
    l_ = {s[0], T(0)}, b_ = {s[1], T(0)};
    for (int j = 0; j < max_pole_pairs - 2; ++j) ml_[j] = {s[2 + 2 * j], T(0)}, mb_[j] = {s[3 + 2 * j], T(0)};
    q_ = {s[filter_state_count - 3], T(0)}, x_ = {s[filter_state_count - 2], T(0)}, v_ = {s[filter_state_count - 1], T(0)};
    reseat_memories(c);
  }

  // this += k · other, state by state (the input memories too): superposition, for the
  // transient correction (transient_correction.h) that runs copies of this filter on known
  // inputs and subtracts their share.
  void add_scaled(const DiscreteHeaveFilter& other, T k) noexcept {
    l_.add(k * other.l_.value), b_.add(k * other.b_.value), q_.add(k * other.q_.value);
    x_.add(k * other.x_.value), v_.add(k * other.v_.value);
    for (int j = 0; j < max_pole_pairs - 2; ++j) {
      ml_[j].add(k * other.ml_[j].value), mb_[j].add(k * other.mb_[j].value);
      m_in_prev_[j] += k * other.m_in_prev_[j];
    }
    u_prev_ += k * other.u_prev_, e_prev_ += k * other.e_prev_, f_prev_ += k * other.f_prev_;
  }

  bool started() const noexcept { return started_; }

  HeaveOutput<T> output() const noexcept { return {x_.value, v_.value}; }
  // The low-pass part of the input, ωc²/D · u: the filter's running estimate of bias plus
  // residual gravity. Feeding it back as the input makes the filter coast.
  T input_lowpass() const noexcept { return l_.value; }
  bool finite() const noexcept {
    bool ok = std::isfinite(l_.value) && std::isfinite(b_.value) && std::isfinite(q_.value) && std::isfinite(x_.value) &&
              std::isfinite(v_.value);
    for (int j = 0; j < max_pole_pairs - 2; ++j) ok = ok && std::isfinite(ml_[j].value) && std::isfinite(mb_[j].value);
    return ok;
  }

 private:
  // The sections' previous inputs, from the states and the previous input, for coefficients c.
  void reseat_memories(const FilterCoefficients<T>& c) noexcept {
    T e = u_prev_ - l_.value - T(2) * c.zeta * b_.value + c.displaced * b_.value;
    for (int j = 0; j < c.middle_count; ++j) {
      const MiddleSection<T>& m = c.middle[j];
      m_in_prev_[j] = e;
      e = e - ml_[j].value - T(2) * m.zeta * mb_[j].value + m.c_over_omega * mb_[j].value + m.d_over_omega2 * ml_[j].value;
    }
    e_prev_ = e;
    f_prev_ = c.fo_gain * e_prev_ + c.fo_q * q_.value;
  }

  CompensatedState<T> l_, b_, q_, x_, v_;
  CompensatedState<T> ml_[max_pole_pairs - 2], mb_[max_pole_pairs - 2];  // middle sections
  T u_prev_ = T(0), e_prev_ = T(0), f_prev_ = T(0);  // e_prev_: the first-order section's input
  T m_in_prev_[max_pole_pairs - 2] = {};
  bool started_ = false;
};

}  // namespace heavekit::runtime
