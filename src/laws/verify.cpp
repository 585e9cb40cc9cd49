#include "laws/verify.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace heavekit::laws {

const char* to_string(CheckKind k) {
  switch (k) {
    case CheckKind::exact: return "exact";
    case CheckKind::asymptote: return "asymptote";
    case CheckKind::claim: return "claim";
  }
  return "unknown";
}

std::string VerifyOptions::validate() const {
  std::ostringstream m;
  auto positive = [&](const char* name, double v) {
    if (!(std::isfinite(v) && v > 0.0)) m << name << " must be finite and > 0, got " << v;
  };
  positive("tolerance", tolerance);
  if (m.str().empty()) positive("ratio_min", ratio_min);
  if (m.str().empty() && !(ratio_max > ratio_min && ratio_max < 1.0))
    m << "ratio_max must be in (ratio_min, 1), got " << ratio_max;
  if (m.str().empty()) positive("omega_p_min_rad_s", omega_p_min_rad_s);
  if (m.str().empty() && !(omega_p_max_rad_s >= omega_p_min_rad_s))
    m << "omega_p_max_rad_s must be >= omega_p_min_rad_s, got " << omega_p_max_rad_s;
  if (m.str().empty() && (ratio_count < 2 || ratio_count > 10000)) m << "ratio_count must be in [2, 10000], got " << ratio_count;
  if (m.str().empty() && (omega_p_count < 1 || omega_p_count > 1000)) m << "omega_p_count must be in [1, 1000], got " << omega_p_count;
  for (double a : amplitudes_m)
    if (m.str().empty()) positive("amplitudes_m[]", a);
  for (double s : sigma2)
    if (m.str().empty()) positive("sigma2[]", s);
  for (double q : drift)
    if (m.str().empty() && !(std::isfinite(q) && q > 0.0 && q <= 1.0)) m << "drift[] must be in (0, 1], got " << q;
  if (m.str().empty() && error_scale_factor && !(std::isfinite(*error_scale_factor) && *error_scale_factor > 0.0))
    m << "error_scale_factor must be finite and > 0, got " << *error_scale_factor;
  if (m.str().empty() && (amplitudes_m.empty() || sigma2.empty())) m << "amplitudes_m and sigma2 must not be empty";
  if (m.str().empty() && !(jonswap_gamma >= 1.0 && jonswap_gamma <= 10.0))
    m << "jonswap_gamma must be in [1, 10], got " << jonswap_gamma;
  return m.str();
}

VerifyReport verify_laws(const VerifyOptions& options) {
  VerifyReport report;
  report.tolerance = options.tolerance;
  detail::verify_standard(options, report);
  detail::verify_lead_lag(options, report);
  detail::verify_zero_displacement(options, report);
  detail::verify_drift(options, report);
  return report;
}

namespace detail {

namespace {
std::vector<double> logspace(double lo, double hi, int n) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(n == 1 ? lo : lo * std::pow(hi / lo, double(i) / (n - 1)));
  return out;
}
}  // namespace

std::vector<RatioPoint> ratio_grid(const VerifyOptions& o) {
  std::vector<RatioPoint> out;
  for (double wp : logspace(o.omega_p_min_rad_s, o.omega_p_max_rad_s, o.omega_p_count))
    for (double r : logspace(o.ratio_min, o.ratio_max, o.ratio_count)) out.push_back({r, wp, r * wp});
  return out;
}

std::vector<SeaPoint> sea_grid(const VerifyOptions& o) {
  std::vector<SeaPoint> out;
  for (double wp : logspace(o.omega_p_min_rad_s, o.omega_p_max_rad_s, o.omega_p_count))
    for (double a : o.amplitudes_m)
      for (double s : o.sigma2) out.push_back({wp, a, s});
  return out;
}

double rel_error(double value, double reference) {
  if (value == reference) return 0.0;
  const double scale = std::max(std::abs(reference), 1e-300);
  const double e = std::abs(value - reference) / scale;
  return std::isfinite(e) ? e : INFINITY;
}

std::map<std::string, double> where_ratio(const RatioPoint& p) {
  return {{"omega_c_over_omega_p", p.ratio}, {"omega_p_rad_s", p.omega_p}};
}
std::map<std::string, double> where_sea(const SeaPoint& p, double ratio) {
  return {{"omega_p_rad_s", p.omega_p}, {"amplitude_m", p.amplitude}, {"sigma2", p.sigma2},
          {"omega_c_over_omega_p", ratio}};
}

CheckBuilder::CheckBuilder(std::string equation, std::string quantity, std::string compared_with, CheckKind kind) {
  check_.equation = std::move(equation);
  check_.quantity = std::move(quantity);
  check_.compared_with = std::move(compared_with);
  check_.kind = kind;
}

void CheckBuilder::add(double rel_error, double ratio, std::map<std::string, double> where) {
  if (!std::isfinite(rel_error)) rel_error = INFINITY;
  if (ratio_and_error_.empty() || rel_error > check_.max_rel_error) {
    check_.max_rel_error = rel_error;
    check_.where = std::move(where);
  }
  ratio_and_error_.emplace_back(ratio, rel_error);
}

Check CheckBuilder::finish(double tolerance, const std::string& reason_if_disagree, const std::string& note) const {
  Check c = check_;
  c.tolerance = tolerance;
  auto points = ratio_and_error_;
  std::sort(points.begin(), points.end());
  double holds = 0.0;
  for (const auto& [r, e] : points) {
    if (e > tolerance) break;
    holds = r;
  }
  if (c.kind != CheckKind::exact && holds > 0.0) c.holds_below_ratio = holds;
  c.deviations = points;
  if (c.kind != CheckKind::asymptote) {
    c.agree = c.max_rel_error <= tolerance;
  } else {
    // An asymptote is judged where it claims to hold: its deviation must vanish as
    // ωc/ωp → 0, at least linearly (fitted over the smallest decade of ratios tested),
    // or already be within tolerance at the smallest ratio.
    const double r0 = points.front().first;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (const auto& [r, e] : points) {
      if (r > 10.0 * r0 || !(e > 0.0) || !std::isfinite(e)) continue;
      const double x = std::log(r), y = std::log(e);
      sx += x; sy += y; sxx += x * x; sxy += x * y; ++n;
    }
    if (n >= 2 && sxx * n - sx * sx > 1e-12) c.convergence_order = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    c.agree = points.front().second <= tolerance || (c.convergence_order && *c.convergence_order >= 0.9);
  }
  c.reason = c.agree ? note : reason_if_disagree;
  return c;
}

}  // namespace detail
}  // namespace heavekit::laws
