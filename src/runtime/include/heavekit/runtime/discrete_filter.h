#pragma once
// The discretized heave filter: coefficients (const, shareable) apart from state (owned).
//
// Every family is one cascade in continuous time,
//     u ─► [s²/D, ωc s/D] ─► e = hp + (a/ωc)·bp ─► K (s − z)/(s − p) ─► 1/D ─► p̂
// which is s²/D² (standard, a = 0, K = 1, z = p), s(s + a)/D² (zero displacement), and
// s²/D² · K(s − z)/(s − p) (pole-zero; lead-lag with K = v, z = −w, p = −vw), D = s² + 2ζωc s + ωc².
// The sections, in state-space form with physically meaningful states:
//   state-variable section:  l' = ωc b,  b' = ωc (u − l − 2ζ b);   hp = u − l − 2ζ b,  bp = b
//   first order:             q' = p q + e;                          f = K e + K (p − z) q
//   position section:        x' = v,  v' = f − ωc² x − 2ζωc v;      p̂ = x, heave rate = v
// Each is discretized by the trapezoidal rule (Tustin), prewarped at ωp so the response
// there is exact, and run in increment form
//     x[k+1] = x[k] + M x[k] + N (u[k] + u[k+1]),   M = (I − A h/2)⁻¹ A h,   N = (I − A h/2)⁻¹ B h/2
// whose coefficients are O(ωc h): no 1 − ε terms, so cutoffs down to ωc·Ts = 1e-5 keep their
// accuracy in float. The estimate p̂ and its rate are states: a change of coefficients
// changes only their derivatives, never their values (bump-free adaptation).
#include <cmath>
#include <complex>

namespace heavekit::runtime {

enum class FilterFamily : unsigned char { standard, lead_lag, zero_displacement, pole_zero };

template <class T>
struct FilterDesign {
  FilterFamily family = FilterFamily::standard;
  T omega_c_rad_s = T(0.1);
  T zeta = T(0.70710678118654752);
  T a_rad_s = T(0);                            // zero displacement
  T v = T(1), w_rad_s = T(0);                  // lead-lag
  T gain = T(1), zero_rad_s = T(-1), pole_rad_s = T(-1);  // pole-zero
};

template <class T>
struct Section2 {  // increment form of a 2-state section
  T m11, m12, m21, m22, n1, n2;
};

template <class T>
struct FilterCoefficients {
  Section2<T> svf, position;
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

// Coefficients for sample period Ts, prewarped at ωp (pass ωp = 0 for no prewarping).
// Returns coefficients with valid = false (and leaves nothing half-set) for a design that
// is not finite, has ωc ≤ 0, ζ ≤ 0, or an unstable added pole.
namespace detail {
// The cascade's parameters (see the top of this file) for any family.
template <class T>
struct Cascade {
  T wc, zeta, a, gain, zero, pole;
};

template <class T>
Cascade<T> cascade_of(const FilterDesign<T>& d) noexcept {
  Cascade<T> c{d.omega_c_rad_s, d.zeta, T(0), T(1), T(-1), T(-1)};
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
  }
  return c;
}
}  // namespace detail

template <class T>
FilterCoefficients<T> make_coefficients(const FilterDesign<T>& d, T sample_period_s, T prewarp_omega_rad_s) noexcept {
  FilterCoefficients<T> c;
  const detail::Cascade<T> k = detail::cascade_of(d);
  const T gain = k.gain, zero = k.zero, pole = k.pole, wc = k.wc, zeta = k.zeta, a = k.a, h0 = sample_period_s;
  const bool finite = std::isfinite(wc) && std::isfinite(zeta) && std::isfinite(gain) && std::isfinite(zero) &&
                      std::isfinite(pole) && std::isfinite(a) && std::isfinite(h0);
  if (!finite || !(wc > T(0)) || !(zeta > T(0)) || !(pole < T(0)) || !(h0 > T(0))) return c;
  // Prewarping: Tustin with step h_w maps ω_p exactly, h_w = (2/ωp) tan(ωp h/2).
  T h = h0;
  const T x = prewarp_omega_rad_s * h0 / 2;
  if (prewarp_omega_rad_s > T(0) && x < T(1.5)) h = T(2) * std::tan(x) / prewarp_omega_rad_s;
  c.svf = detail::trapezoidal(T(0), wc, -wc, -T(2) * zeta * wc, wc, h);
  c.position = detail::trapezoidal(T(0), T(1), -wc * wc, -T(2) * zeta * wc, T(1), h);
  const T den = T(1) - pole * h / 2;
  c.q_m = pole * h / den;
  c.q_n = h / (T(2) * den);
  c.fo_gain = gain;
  c.fo_q = gain * (pole - zero);
  c.zeta = zeta;
  c.displaced = a / wc;
  c.valid = true;
  return c;
}

// The steady-state response of each state to a unit input phasor e^{iωt}, from the
// continuous cascade at s = iω (the prewarped trapezoidal states share it at ωp):
//   l = ωc²/D,  b = ωc s/D,  e = s(s + a)/D,  q = e/(s − p),  x = K e (s − z)/((s − p) D),  v = s x.
template <class T>
struct StateResponse {
  std::complex<T> l, b, q, x;
};

template <class T>
StateResponse<T> state_response(const FilterDesign<T>& d, T omega_rad_s) noexcept {
  const detail::Cascade<T> k = detail::cascade_of(d);
  const std::complex<T> s(T(0), omega_rad_s);
  const std::complex<T> D = s * s + T(2) * k.zeta * k.wc * s + k.wc * k.wc;
  const std::complex<T> e = s * (s + k.a) / D, q = e / (s - k.pole);
  return {k.wc * k.wc / D, k.wc * s / D, q, k.gain * e * (s - k.zero) / ((s - k.pole) * D)};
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
      started_ = true;
    }
    // State-variable section; hp and bp at k+1 from the new state and input.
    const T su = u_prev_ + u;
    const T l = l_.value, b = b_.value;
    l_.add(c.svf.m11 * l + c.svf.m12 * b + c.svf.n1 * su);
    b_.add(c.svf.m21 * l + c.svf.m22 * b + c.svf.n2 * su);
    const T hp = u - l_.value - T(2) * c.zeta * b_.value;
    const T e = hp + c.displaced * b_.value;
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
    if (!(std::isfinite(l) && std::isfinite(b) && std::isfinite(q) && std::isfinite(x) && std::isfinite(v))) return;
    l_ = {l, T(0)};
    b_ = {b, T(0)};
    q_ = {q, T(0)};
    x_ = {x, T(0)};
    v_ = {v, T(0)};
    e_prev_ = u_prev_ - l - T(2) * c.zeta * b + c.displaced * b;
    f_prev_ = c.fo_gain * e_prev_ + c.fo_q * q;
  }

  HeaveOutput<T> output() const noexcept { return {x_.value, v_.value}; }
  // The low-pass part of the input, ωc²/D · u: the filter's running estimate of bias plus
  // residual gravity. Feeding it back as the input makes the filter coast.
  T input_lowpass() const noexcept { return l_.value; }
  bool finite() const noexcept {
    return std::isfinite(l_.value) && std::isfinite(b_.value) && std::isfinite(q_.value) && std::isfinite(x_.value) &&
           std::isfinite(v_.value);
  }

 private:
  CompensatedState<T> l_, b_, q_, x_, v_;
  T u_prev_ = T(0), e_prev_ = T(0), f_prev_ = T(0);
  bool started_ = false;
};

}  // namespace heavekit::runtime
