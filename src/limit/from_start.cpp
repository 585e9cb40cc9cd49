#include "limit/from_start.h"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/polynomial.h"
#include "core/state_space.h"
#include "limit/wiener.h"
#include "variance/lyapunov.h"

namespace heavekit::limit {

std::string FromStartOptions::validate() const {
  std::ostringstream m;
  if (const std::string e = sea.validate(); !e.empty()) m << e;
  else if (!(bias_prior_m_s2 >= 0.0 && bias_prior_m_s2 <= 5.0)) m << "bias_prior_m_s2 must be in [0, 5], got " << bias_prior_m_s2;
  else if (!(bias_walk_m2_s5 >= 0.0 && std::isfinite(bias_walk_m2_s5))) m << "bias_walk_m2_s5 must be >= 0, got " << bias_walk_m2_s5;
  else if (!(sample_rate_hz >= 1.0 && sample_rate_hz <= 1000.0)) m << "sample_rate_hz must be in [1, 1000], got " << sample_rate_hz;
  else if (!(duration_s >= 10.0 && duration_s <= 7200.0)) m << "duration_s must be in [10, 7200], got " << duration_s;
  return m.str();
}

namespace {

// exp(M) by scaling and squaring of an 18-term Taylor series: for ‖M/2^s‖₁ ≤ 1/2 the series'
// remainder is below 1e-22, and the few squarings of a Van Loan block of a stable sea lose
// little. (Eigen's MatrixFunctions costs a sanitized build some 40 s to compile.)
Eigen::MatrixXd exponential(const Eigen::MatrixXd& M) {
  const double norm = M.cwiseAbs().colwise().sum().maxCoeff();
  const int squarings = norm > 0.5 ? static_cast<int>(std::ceil(std::log2(norm / 0.5))) : 0;
  const Eigen::MatrixXd X = M / std::ldexp(1.0, squarings);
  Eigen::MatrixXd term = Eigen::MatrixXd::Identity(M.rows(), M.cols()), sum = term;
  for (int k = 1; k <= 18; ++k) {
    term = term * X / static_cast<double>(k);
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

}  // namespace

FromStartResult error_from_start(const FromStartOptions& o) {
  if (const std::string m = o.validate(); !m.empty()) throw std::invalid_argument(m);
  FromStartResult r;
  r.shaping = design::fit_shaping_filter(o.sea);
  // The fit's heave tail falls as ω^-6, so its acceleration only as ω^-2, on past any band: sampled,
  // that tail aliases into the band as noise the real sea (and an accelerometer's anti-alias
  // filter) does not have (16× the limit at 4 Hz). A 4th-order Butterworth at twice the band's
  // top ends it; in the band it takes under 0.4 % of the spectrum.
  const double wl = 2.0 * o.sea.band_high_rad_s;
  const TransferFunction butterworth({wl * wl * wl * wl},
                                     (Polynomial({1.0, 0.7653668647 * wl, wl * wl}) * Polynomial({1.0, 1.8477590650 * wl, wl * wl})).coefficients());
  const TransferFunction F = r.shaping.F * butterworth;
  const StateSpace sea = realize(F);
  const int n = sea.order(), N = n + 1;  // the sea's states, then the bias
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, N), Q = Eigen::MatrixXd::Zero(N, N);
  A.topLeftCorner(n, n) = sea.A;
  Q.topLeftCorner(n, n) = sea.B * sea.B.transpose();
  Q(n, n) = o.bias_walk_m2_s5;
  // Van Loan: exp([[−A, Q], [0, Aᵀ]] T) gives Φ = exp(AT) and Qd = Φ · (upper right block).
  const double T = 1.0 / o.sample_rate_hz;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * N, 2 * N);
  M.topLeftCorner(N, N) = -A * T;
  M.topRightCorner(N, N) = Q * T;
  M.bottomRightCorner(N, N) = A.transpose() * T;
  const Eigen::MatrixXd E = exponential(M);
  const Eigen::MatrixXd Phi = E.bottomRightCorner(N, N).transpose();
  Eigen::MatrixXd Qd = Phi * E.topRightCorner(N, N);
  Qd = 0.5 * (Qd + Qd.transpose());
  Eigen::RowVectorXd H = Eigen::RowVectorXd::Zero(N), Cp = Eigen::RowVectorXd::Zero(N);
  H.head(n) = sea.C * sea.A * sea.A;
  H(n) = 1.0;
  Cp.head(n) = sea.C;
  const double R = o.sea.sigma2 * o.sample_rate_hz;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(N, N);
  P.topLeftCorner(n, n) = solve_continuous_lyapunov(sea.A, sea.B * sea.B.transpose());
  P(n, n) = o.bias_prior_m_s2 * o.bias_prior_m_s2;
  const auto steps = static_cast<long>(std::llround(o.duration_s * o.sample_rate_hz));
  const long every = std::max(1L, static_cast<long>(std::llround(o.sample_rate_hz)));
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(N, N);
  for (long k = 0; k <= steps; ++k) {
    if (k > 0) P = Phi * P * Phi.transpose() + Qd;
    // The update with a_k, in Joseph's form: symmetric and positive through 10^4 steps.
    const Eigen::VectorXd PH = P * H.transpose();
    const double S = H.dot(PH) + R;
    const Eigen::VectorXd K = PH / S;
    const Eigen::MatrixXd IKH = I - K * H;
    P = IKH * P * IKH.transpose() + R * K * K.transpose();
    P = 0.5 * (P + P.transpose());
    if (k % every == 0) {
      r.t_s.push_back(static_cast<double>(k) * T);
      r.heave_rms_m.push_back(std::sqrt(std::max(Cp.dot(P * Cp.transpose()), 0.0)));
      r.bias_rms_m_s2.push_back(std::sqrt(std::max(P(n, n), 0.0)));
    }
  }
  r.settled_rms_m = r.heave_rms_m.back();
  r.time_to_within_10pct_s = 0.0;
  for (std::size_t i = r.t_s.size(); i-- > 0;)
    if (r.heave_rms_m[i] > 1.1 * r.settled_rms_m) {
      r.time_to_within_10pct_s = i + 1 < r.t_s.size() ? r.t_s[i + 1] : NAN;
      break;
    }
  // The check: the causal limit of the fitted spectrum itself, at the same rate.
  LimitOptions lim;
  lim.heave_density = [F](double w) { return std::norm(F(std::complex<double>(0.0, w))) / M_PI; };
  lim.band_low_rad_s = 0.02 * o.sea.omega_p_rad_s;
  lim.band_high_rad_s = 0.45 * M_PI * o.sample_rate_hz;
  lim.edge_taper = 0.0;  // |F|² is smooth and negligible at both ends
  lim.omega_max_rad_s = M_PI * o.sample_rate_hz;
  lim.sigma2 = o.sea.sigma2;
  lim.fir_check = false;
  r.limit_of_fit_rms_m = causal_limit(lim).causal_rms_m;
  return r;
}

ExactFromStart exact_error_from_start(LimitOptions o, double bias_prior_m_s2, double duration_s) {
  if (!(bias_prior_m_s2 >= 0.0 && bias_prior_m_s2 <= 5.0))
    throw std::invalid_argument("bias_prior_m_s2 must be in [0, 5], got " + std::to_string(bias_prior_m_s2));
  if (!(duration_s >= 10.0 && duration_s <= 7200.0)) throw std::invalid_argument("duration_s must be in [10, 7200], got " + std::to_string(duration_s));
  const double rate = o.fir_rate_hz;
  const auto n = static_cast<std::size_t>(std::llround(duration_s * rate)) + 1;
  o.fir_check = false;
  o.correlation_lags = n;
  o.delay_s = 0.0;
  const double scale_error = o.scale_error;
  o.scale_error = 0.0;  // its floor is added at the end, as the limit adds it
  // 2^18 points, 4e-4 rad/s apart at 16 Hz (the realized limit's grid, sim/realized_limit.h),
  // or more where the span needs them.
  o.log2_points = log2_points_for_lags(o, n, 18);
  const LimitResult lim = causal_limit(o);
  std::vector<double> r = lim.correlations.aa;
  const std::vector<double>& y = lim.correlations.pa;
  const double p0 = lim.correlations.p0;
  for (double& v : r) v += bias_prior_m_s2 * bias_prior_m_s2;  // b ~ N(0, σb²), the same in every sample
  // Levinson over the orders k = 1 … n: f solves R_k f = e_1 (so reverse(f) solves R_k b = e_k),
  // x solves R_k x = y_k; the estimate from the k samples up to now has mean-square error
  // p0 − x·y_k.
  std::vector<double> f{1.0 / r[0]}, x{y[0] / r[0]}, next;
  std::vector<double> mse(n);
  double xy = x[0] * y[0];
  mse[0] = p0 - xy;
  for (std::size_t k = 1; k < n; ++k) {
    double ef = 0.0, ex = 0.0;
    for (std::size_t i = 0; i < k; ++i) ef += r[k - i] * f[i], ex += r[k - i] * x[i];
    const double scale = 1.0 / (1.0 - ef * ef);
    next.assign(k + 1, 0.0);
    for (std::size_t i = 0; i < k; ++i) next[i] += scale * f[i], next[i + 1] -= scale * ef * f[k - 1 - i];
    f.swap(next);
    const double g = y[k] - ex;  // x ← [x; 0] + g · reverse(f)
    x.push_back(0.0);
    xy = 0.0;
    for (std::size_t i = 0; i <= k; ++i) x[i] += g * f[k - i], xy += x[i] * y[i];
    mse[k] = p0 - xy;
    if (!std::isfinite(mse[k])) throw std::runtime_error("exact_error_from_start: the Levinson recursion failed at order " + std::to_string(k));
  }
  ExactFromStart e;
  const double floor = std::abs(scale_error) * lim.signal_rms_m, floor2 = floor * floor;
  const auto every = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(rate)));
  for (std::size_t k = 0; k < n; k += every) {
    e.t_s.push_back(static_cast<double>(k) / rate);
    e.heave_rms_m.push_back(std::sqrt(std::max(mse[k], 0.0) + floor2));
  }
  e.settled_rms_m = e.heave_rms_m.back();
  for (std::size_t i = e.t_s.size(); i-- > 0;)
    if (e.heave_rms_m[i] > 1.1 * e.settled_rms_m) {
      e.time_to_within_10pct_s = i + 1 < e.t_s.size() ? e.t_s[i + 1] : NAN;
      break;
    }
  e.limit_rms_m = std::sqrt(lim.causal_rms_m * lim.causal_rms_m + floor2);
  return e;
}

}  // namespace heavekit::limit
