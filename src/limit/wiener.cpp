#include "limit/wiener.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "heavekit/runtime/toeplitz.h"

namespace heavekit::limit {

const char* to_string(Bias b) {
  switch (b) {
    case Bias::none: return "none";
    case Bias::constant: return "constant";
    case Bias::ramp: return "ramp";
  }
  return "unknown";
}

const char* to_string(CheckStatus s) {
  switch (s) {
    case CheckStatus::passed: return "passed";
    case CheckStatus::failed: return "failed";
    case CheckStatus::skipped: return "skipped";
  }
  return "unknown";
}

double grid_omega_max(double high, double taper) {
  const double unit = 16.0 * M_PI;
  return std::max(unit, std::ceil(2.0 * high * (1.0 + taper) / unit) * unit);
}

Band default_band(double omega_p) { return {std::min(0.2, 0.35 * omega_p), std::max(3.0, 4.8 * omega_p)}; }

Bias bias_from_string(const std::string& name) {
  for (Bias b : {Bias::none, Bias::constant, Bias::ramp})
    if (name == to_string(b)) return b;
  throw std::invalid_argument("unknown bias '" + name + "' (expected none, constant or ramp)");
}

std::string LimitOptions::validate() const {
  std::ostringstream m;
  const double dt = M_PI / omega_max_rad_s;
  if (!heave_density) m << "heave_density must be set";
  else if (!(band_low_rad_s > 0 && band_high_rad_s > band_low_rad_s && std::isfinite(band_high_rad_s)))
    m << "band must satisfy 0 < low < high, got " << band_low_rad_s << "," << band_high_rad_s;
  else if (!(omega_max_rad_s >= 2 * band_high_rad_s && std::isfinite(omega_max_rad_s)))
    m << "omega_max_rad_s must be at least twice the band's top " << band_high_rad_s << ", got " << omega_max_rad_s;
  else if (!(sigma2 > 0 && std::isfinite(sigma2))) m << "sigma2 must be finite and > 0, got " << sigma2;
  else if (!(bias_random_walk_m2_s5 >= 0 && std::isfinite(bias_random_walk_m2_s5)))
    m << "bias_random_walk_m2_s5 must be finite and >= 0, got " << bias_random_walk_m2_s5;
  else if (!(walk_corner > 0 && walk_corner <= 0.5)) m << "walk_corner must be in (0, 0.5], got " << walk_corner;
  else if (!(std::abs(scale_error) < 0.5)) m << "scale_error must be finite and below 0.5 in magnitude, got " << scale_error;
  else if (!(delay_s >= 0 && std::isfinite(delay_s))) m << "delay_s must be finite and >= 0, got " << delay_s;
  else if (!(edge_taper >= 0 && edge_taper <= 0.5)) m << "edge_taper must be in [0, 0.5], got " << edge_taper;
  else if (!(band_high_rad_s * (1 + edge_taper) * 2 <= omega_max_rad_s))
    m << "omega_max_rad_s must be at least twice the tapered band's top " << band_high_rad_s * (1 + edge_taper) << ", got " << omega_max_rad_s;
  else if (log2_points < 12 || log2_points > 24) m << "log2_points must be in [12, 24], got " << log2_points;
  else if (fir_check && (fir_taps < 16 || fir_taps > 20000)) m << "fir_taps must be in [16, 20000], got " << fir_taps;
  else if (fir_check && (fir_taps_max < fir_taps || fir_taps_max > 80000))
    m << "fir_taps_max must be in [fir_taps, 80000], got " << fir_taps_max;
  else if ((fir_check || correlation_lags > 0) &&
           !(fir_rate_hz > 0 && std::abs(std::round(1.0 / (fir_rate_hz * dt)) * fir_rate_hz * dt - 1.0) < 1e-9))
    m << "fir_rate_hz " << fir_rate_hz << " must divide the grid rate " << 1.0 / dt << " Hz";
  else if (correlation_lags > 1000000) m << "correlation_lags must be at most 1000000, got " << correlation_lags;
  else if (fir_check && !(M_PI * fir_rate_hz > band_high_rad_s))
    m << "fir_rate_hz " << fir_rate_hz << " puts the Nyquist frequency below the band's top " << band_high_rad_s;
  return m.str();
}

namespace {

using cvec = std::vector<std::complex<double>>;

// T x = y for the symmetric positive definite Toeplitz T with first column r (Levinson);
// NaN where the recursion fails, so that the check built on it cannot pass.
std::vector<double> levinson(const std::vector<double>& r, const std::vector<double>& y) {
  std::vector<double> f(r.size()), x(r.size());
  if (!runtime::levinson_solve(r.data(), y.data(), f.data(), x.data(), r.size())) x.assign(r.size(), NAN);
  return x;
}

double quadratic_error(const std::vector<double>& r_aa, const std::vector<double>& r_pa, double r_p0,
                       const std::vector<double>& h) {
  const std::size_t n = h.size();
  double quad = 0.0, lin = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double row = 0.0;
    for (std::size_t j = 0; j < n; ++j) row += r_aa[i > j ? i - j : j - i] * h[j];
    quad += h[i] * row;
    lin += h[i] * r_pa[i];
  }
  return r_p0 - 2.0 * lin + quad;
}

// The correlations of the sampled problem, at the FIR's rate: R_aa(mT) (noise included),
// R_pa(mT) (even: Φpa is real and even) and R_p(0).
struct Correlations {
  std::vector<double> aa, pa;
  double p0 = 0.0;
};

// The FIR Wiener filter of `taps` taps estimating p(t − lag·T) from a(t − kT), k < taps, with
// the bias constraints, and its RMS error (and the unconstrained one's).
FirCheck fir_wiener(const Correlations& c, std::size_t lag, std::size_t taps, int constraints, bool keep) {
  std::vector<double> r_aa(c.aa.begin(), c.aa.begin() + static_cast<long>(taps)), r_pa(taps);
  for (std::size_t k = 0; k < taps; ++k) r_pa[k] = c.pa[k > lag ? k - lag : lag - k];
  std::vector<double> h = levinson(r_aa, r_pa);
  FirCheck f;
  f.checked = true;
  f.taps = static_cast<int>(taps);
  f.unconstrained_rms_m = std::sqrt(std::max(quadratic_error(r_aa, r_pa, c.p0, h), 0.0));
  if (constraints > 0) {
    // h = h_r − T⁻¹C (Cᵀ T⁻¹ C)⁻¹ Cᵀ h_r: the nearest filter (in T's metric) with Cᵀh = 0.
    std::vector<std::vector<double>> cons(static_cast<std::size_t>(constraints), std::vector<double>(taps)), tc;
    for (std::size_t m = 0; m < taps; ++m) {
      cons[0][m] = 1.0;
      if (constraints > 1) cons[1][m] = static_cast<double>(m);
    }
    for (const auto& col : cons) tc.push_back(levinson(r_aa, col));
    Eigen::MatrixXd ctc(constraints, constraints);
    Eigen::VectorXd cth(constraints);
    for (int a = 0; a < constraints; ++a) {
      const auto& ca = cons[static_cast<std::size_t>(a)];
      cth(a) = 0.0;
      for (std::size_t m = 0; m < taps; ++m) cth(a) += ca[m] * h[m];
      for (int b = 0; b < constraints; ++b) {
        double s = 0.0;
        for (std::size_t m = 0; m < taps; ++m) s += ca[m] * tc[static_cast<std::size_t>(b)][m];
        ctc(a, b) = s;
      }
    }
    const Eigen::VectorXd lambda = ctc.ldlt().solve(cth);
    for (std::size_t m = 0; m < taps; ++m)
      for (int b = 0; b < constraints; ++b) h[m] -= lambda(b) * tc[static_cast<std::size_t>(b)][m];
  }
  f.rms_m = std::sqrt(std::max(quadratic_error(r_aa, r_pa, c.p0, h), 0.0));
  if (keep) f.h = std::move(h);
  return f;
}

// Lengthen the FIR (doubling from `first` up to `most` taps after the lag) while it lies more
// than 5 % above its limit.
FirCheck converging_fir(const Correlations& c, std::size_t lag, std::size_t first, std::size_t most, int constraints,
                        double limit_rms_m, bool keep = false) {
  for (std::size_t taps = first;; taps = std::min(2 * taps, most)) {
    FirCheck f = fir_wiener(c, lag, lag + taps, constraints, keep);
    f.rel_diff = (f.rms_m - limit_rms_m) / limit_rms_m;
    if (f.rel_diff <= 0.05 || taps >= most) return f;
  }
}

constexpr double kBeatTolerance = 0.005, kAboveTolerance = 0.05;

void judge(LimitResult& r, const LimitOptions& o) {
  std::ostringstream why;
  why.precision(4);
  const double slack = 1e-9;
  if (!(r.parseval_rel_error < 1e-6)) {
    why << "the grid misses energy: Parseval differs by " << r.parseval_rel_error;
  } else if (!(r.delayed_rms_m <= r.causal_rms_m * (1 + slack) && r.noncausal_rms_m <= r.delayed_rms_m * (1 + slack))) {
    why << "the bounds are out of order: causal " << r.causal_rms_m << " m, delayed " << r.delayed_rms_m << " m, non-causal "
        << r.noncausal_rms_m << " m (expected causal >= delayed >= non-causal)";
  } else if (std::abs(o.fir_rate_hz * M_PI / o.omega_max_rad_s - 1.0) < 1e-9) {  // at the grid's rate only
    for (const auto& [fir, name] : {std::pair{&r.fir, "causal"}, std::pair{&r.delayed_fir, "delayed"}})
      if (fir->checked && fir->rel_diff < -kBeatTolerance) {
        why << "a " << name << " FIR of " << fir->taps << " taps is " << -100 * fir->rel_diff << " % below the " << name
            << " limit, which it cannot beat: the limit is wrong";
        break;
      }
  }
  if (!why.str().empty()) {
    r.check = CheckStatus::failed;
    r.check_reason = why.str();
    return;
  }
  if (!o.fir_check) {
    r.check = CheckStatus::passed;
    r.check_reason = "consistency only: Parseval, causal >= delayed >= non-causal (no FIR check)";
    return;
  }
  if (std::abs(o.fir_rate_hz * M_PI / o.omega_max_rad_s - 1.0) >= 1e-9) {
    why << "a FIR at " << o.fir_rate_hz << " Hz, below the grid's " << o.omega_max_rad_s / M_PI
        << " Hz, solves a coarser problem and may beat the limit: it cannot judge it";
    r.check = CheckStatus::skipped;
    r.check_reason = why.str();
    return;
  }
  for (const auto& [fir, name] : {std::pair{&r.fir, "causal"}, std::pair{&r.delayed_fir, "delayed"}})
    if (fir->checked && fir->rel_diff > kAboveTolerance) {
      why << "inconclusive: the " << name << " FIR at its longest (" << fir->taps << " taps) is still " << 100 * fir->rel_diff
          << " % above the limit";
      r.check = CheckStatus::skipped;
      r.check_reason = why.str();
      return;
    }
  why << "the causal FIR (" << r.fir.taps << " taps at " << o.fir_rate_hz << " Hz) is " << 100 * r.fir.rel_diff << " % from the limit";
  if (r.delayed_fir.checked)
    why << ", the delayed FIR (" << r.delayed_fir.taps << " taps) " << 100 * r.delayed_fir.rel_diff << " %";
  why << "; within -0.5 % and +5 %; Parseval and the bounds' order hold";
  r.check = CheckStatus::passed;
  r.check_reason = why.str();
}

}  // namespace

int log2_points_for_lags(const LimitOptions& o, std::size_t lags, int at_least) {
  const auto stride = static_cast<std::size_t>(std::max(1LL, std::llround(o.omega_max_rad_s / (M_PI * o.fir_rate_hz))));
  int log2 = at_least;
  while (log2 < 24 && (std::size_t(1) << log2) / 2 <= lags * stride) ++log2;
  return log2;
}

LimitResult causal_limit(const LimitOptions& o) {
  if (const std::string m = o.validate(); !m.empty()) throw std::invalid_argument(m);
  const std::size_t N = std::size_t(1) << o.log2_points;
  const double dw = 2.0 * o.omega_max_rad_s / static_cast<double>(N), dt = M_PI / o.omega_max_rad_s;
  const double to_time = static_cast<double>(N) * dw / (2.0 * M_PI);  // ifft → (1/2π)∫ · e^{iωt} dω
  const double lo = o.band_low_rad_s, hi = o.band_high_rad_s, taper = o.edge_taper;
  auto rolled_off = [&](double w) {  // the band's edges, rolled off outside by a raised cosine
    if (w >= lo && w <= hi) return 1.0;
    if (taper > 0.0 && w > hi && w < hi * (1 + taper)) return 0.5 * (1.0 + std::cos(M_PI * (w - hi) / (taper * hi)));
    if (taper > 0.0 && w < lo && w > lo * (1 - taper)) return 0.5 * (1.0 + std::cos(M_PI * (lo - w) / (taper * lo)));
    return 0.0;
  };
  const double qb = o.bias_random_walk_m2_s5, corner = o.walk_corner * lo;
  std::vector<double> omega(N), phi_p(N), phi_aa(N), noise(N);
  for (std::size_t j = 0; j < N; ++j) {
    omega[j] = (j < N / 2 ? static_cast<double>(j) : static_cast<double>(j) - static_cast<double>(N)) * dw;
    const double w = std::abs(omega[j]), weight = rolled_off(w);
    phi_p[j] = weight > 0.0 ? weight * M_PI * o.heave_density(w) : 0.0;
    noise[j] = o.sigma2 + qb / (w * w + corner * corner);
    phi_aa[j] = std::pow(omega[j], 4) * phi_p[j] + noise[j];
  }
  LimitResult r;
  double total = 0.0, noncausal = 0.0;
  for (std::size_t j = 0; j < N; ++j) {
    total += phi_p[j] * dw / (2.0 * M_PI);
    noncausal += phi_p[j] * noise[j] / phi_aa[j] * dw / (2.0 * M_PI);
  }
  // The minimum-phase factor by the folded cepstrum.
  Eigen::FFT<double> fft;
  cvec half_log(N), cepstrum, log_psi;
  for (std::size_t j = 0; j < N; ++j) half_log[j] = 0.5 * std::log(phi_aa[j]);
  fft.inv(cepstrum, half_log);
  for (std::size_t k = 1; k < N; ++k) cepstrum[k] *= k < N / 2 ? 2.0 : (k == N / 2 ? 1.0 : 0.0);
  fft.fwd(log_psi, cepstrum);
  cvec G(N), g;
  double energy_freq = 0.0;
  for (std::size_t j = 0; j < N; ++j) {
    G[j] = -omega[j] * omega[j] * phi_p[j] / std::conj(std::exp(log_psi[j]));
    energy_freq += std::norm(G[j]) * dw / (2.0 * M_PI);
  }
  fft.inv(g, G);
  double causal = 0.0, delayed = 0.0, energy_time = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    const double t = (k < N / 2 ? static_cast<double>(k) : static_cast<double>(k) - static_cast<double>(N)) * dt;
    const double e = std::norm(g[k] * to_time) * dt;
    energy_time += e;
    if (t >= 0.0) causal += e;
    if (t >= -o.delay_s - 1e-12) delayed += e;
  }
  r.signal_rms_m = std::sqrt(total);
  r.causal_rms_m = std::sqrt(std::max(total - causal, 0.0));
  r.delayed_rms_m = std::sqrt(std::max(total - delayed, 0.0));
  r.noncausal_rms_m = std::sqrt(noncausal);
  r.parseval_rel_error = std::abs(energy_time - energy_freq) / energy_freq;
  if (o.fir_check || o.correlation_lags > 0) {
    // The FIR check: correlations from the same grid, sampled every 1/fir_rate_hz.
    const auto stride = static_cast<std::size_t>(std::llround(1.0 / (o.fir_rate_hz * dt)));
    const auto lag = static_cast<std::size_t>(std::llround(o.delay_s * o.fir_rate_hz));
    const auto longest = std::max(o.fir_check ? lag + static_cast<std::size_t>(o.fir_taps_max) : 0, o.correlation_lags);
    if (longest * stride >= N / 2)
      throw std::invalid_argument(o.fir_check ? "fir_taps_max: the filter is longer than half the grid's time span"
                                              : "correlation_lags: longer than half the grid's time span");
    cvec spectrum(N), corr_p, corr_pa, corr_aa;
    for (std::size_t j = 0; j < N; ++j) spectrum[j] = phi_p[j];
    fft.inv(corr_p, spectrum);
    for (std::size_t j = 0; j < N; ++j) spectrum[j] = -omega[j] * omega[j] * phi_p[j];
    fft.inv(corr_pa, spectrum);
    for (std::size_t j = 0; j < N; ++j) spectrum[j] = std::pow(omega[j], 4) * phi_p[j];
    fft.inv(corr_aa, spectrum);
    Correlations c;
    c.aa.resize(longest);
    c.pa.resize(longest);
    for (std::size_t m = 0; m < longest; ++m) {
      c.aa[m] = corr_aa[m * stride].real() * to_time;
      c.pa[m] = corr_pa[m * stride].real() * to_time;
    }
    c.aa[0] += o.sigma2 * o.fir_rate_hz;  // white noise: per-sample variance σn²·fs
    // The walk's Gauss–Markov correlation (qb/2ε) e^{−ε|τ|}, exactly: its spectrum's grid
    // sum would alias its slow tail.
    if (qb > 0.0)
      for (std::size_t m = 0; m < longest; ++m) c.aa[m] += qb / (2.0 * corner) * std::exp(-corner * static_cast<double>(m) / o.fir_rate_hz);
    c.p0 = corr_p[0].real() * to_time;
    if (o.fir_check) {
      const int constraints = o.bias == Bias::none ? 0 : (o.bias == Bias::constant ? 1 : 2);
      const auto first = static_cast<std::size_t>(o.fir_taps), most = static_cast<std::size_t>(o.fir_taps_max);
      r.fir = converging_fir(c, 0, first, most, constraints, r.causal_rms_m, o.keep_fir_taps);
      if (lag > 0) r.delayed_fir = converging_fir(c, lag, first, most, constraints, r.delayed_rms_m);
    }
    if (o.correlation_lags > 0)
      r.correlations = {o.fir_rate_hz, std::vector<double>(c.aa.begin(), c.aa.begin() + static_cast<long>(o.correlation_lags)),
                        std::vector<double>(c.pa.begin(), c.pa.begin() + static_cast<long>(o.correlation_lags)), c.p0};
  }
  judge(r, o);
  // The scale error's floor, on every bound (after the check, which is of the factorization).
  r.scale_floor_rms_m = std::abs(o.scale_error) * r.signal_rms_m;
  const double floor2 = r.scale_floor_rms_m * r.scale_floor_rms_m;
  for (double* bound : {&r.causal_rms_m, &r.delayed_rms_m, &r.noncausal_rms_m}) *bound = std::sqrt(*bound * *bound + floor2);
  for (FirCheck* fir : {&r.fir, &r.delayed_fir})  // their rel_diff stays the factorization's
    if (fir->checked) fir->rms_m = std::sqrt(fir->rms_m * fir->rms_m + floor2);
  return r;
}

}  // namespace heavekit::limit
