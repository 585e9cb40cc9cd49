// Lead-lag filter: (15)-(22) against the transfer function.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "filters/families.h"
#include "laws/lead_lag.h"
#include "laws/numeric.h"
#include "laws/standard.h"
#include "laws/verify.h"

namespace heavekit::laws::detail {

void verify_lead_lag(const VerifyOptions& o, VerifyReport& report) {
  const double tol = o.tolerance;
  CheckBuilder e16("16", "relative error ell(ωp) with α, β of (17), (18)", "|1 - s²Hll(s)| from the transfer function",
                   CheckKind::exact);
  CheckBuilder v19("19", "v", "Newton solve of 1 - s²Hll(iωp) = 0 on the transfer function", CheckKind::exact);
  CheckBuilder w20("20", "w", "Newton solve of 1 - s²Hll(iωp) = 0 on the transfer function", CheckKind::exact);
  CheckBuilder zero19("19", "ell(ωp) = 0 with v, w from (19), (20)", "|1 - s²Hll(iωp)| (absolute)", CheckKind::claim);
  CheckBuilder mag15("15", "magnitude nearly unchanged: |Hll/H| over 0.5 ωp .. 2 ωp", "within ±10 % of 1",
                     CheckKind::claim);
  bool stable = true, minimum_phase = true;
  double v_min = INFINITY, v_max = -INFINITY, noise_ratio_max = 0.0;
  for (const RatioPoint& p : ratio_grid(o)) {
    for (auto [v, w] : {std::pair{-1.2, -2.0}, {0.5, 0.3}, {2.0, 0.3}}) {
      const auto h = transfer_function(LeadLagFilter{p.omega_c, v, w});
      e16.add(rel_error(lead_lag_error(p.omega_c, p.omega_p, v, w), relative_error(h, p.omega_p)), p.ratio,
              where_ratio(p));
    }
    const LeadLagParameters law = lead_lag_parameters_as_printed(p.omega_c, p.omega_p);
    const LeadLagParameters numeric = lead_lag_parameters_numeric(p.omega_c, p.omega_p);
    v19.add(rel_error(law.v, numeric.v), p.ratio, where_ratio(p));
    w20.add(rel_error(law.w_rad_s, numeric.w_rad_s), p.ratio, where_ratio(p));
    const auto hll = transfer_function(LeadLagFilter{p.omega_c, law.v, law.w_rad_s});
    const auto h = transfer_function(StandardFilter{p.omega_c});
    zero19.add(relative_error(hll, p.omega_p), p.ratio, where_ratio(p));
    double worst = 0.0;
    for (int i = 0; i <= 20; ++i) {
      const double w = p.omega_p * std::pow(4.0, i / 20.0) / 2.0;
      worst = std::max(worst, std::abs(hll.magnitude(w) / h.magnitude(w) - 1.0));
    }
    mag15.add(worst <= 0.1 ? 0.0 : worst, p.ratio, where_ratio(p));
    stable = stable && hll.stability() == Stability::stable;
    minimum_phase = minimum_phase && -law.w_rad_s < 0.0;
    v_min = std::min(v_min, law.v);
    v_max = std::max(v_max, law.v);
    noise_ratio_max = std::max(noise_ratio_max, lead_lag_noise_variance_numeric(p.omega_c, law.v, law.w_rad_s, 1.0) /
                                                    standard_noise_variance(p.omega_c, 1.0));
  }
  report.checks.push_back(e16.finish(tol, "(16)-(18) differ from the transfer function"));
  report.checks.push_back(v19.finish(tol, "(19) differs from the numeric solution"));
  report.checks.push_back(w20.finish(tol, "(20) differs from the numeric solution"));
  report.checks.push_back(zero19.finish(tol, "(19), (20) do not cancel the error at ωp"));
  report.checks.push_back(mag15.finish(
      0.1, "the magnitude stays within 10 % of the standard filter's over 0.5-2 ωp only for small ωc/ωp (see holds_below_ratio, which includes the paper's Fig. 5 example 0.08/0.63 = 0.127); near ωc/ωp = 0.9 it changes by up to the max_rel_error shown"));

  std::ostringstream note;
  note.precision(4);
  note << "v from (19) is negative over the whole range (" << v_min << " .. " << v_max
       << ") and w < 0: the element v(s + w)/(s + vw) has its zero at −w > 0, so it is a near all-pass with a "
          "right-half-plane zero and a high-frequency gain v ≈ −1; e_ll → |1 − v| ≈ 2 far above ωp. Noise "
          "variance of Hll is at most "
       << noise_ratio_max << "× that of (10)";
  report.properties.push_back({"lead_lag", "v, w from (19), (20)", stable, minimum_phase, note.str()});

  // (22) and the error scale factor R.
  CheckBuilder c22("22", "optimal cutoff ωc,opt,ll", "Brent minimizer of Jll as printed in (21), same R",
                   CheckKind::exact);
  CheckBuilder c22x("22", "optimal cutoff ωc,opt,ll",
                    "Brent minimizer of R² Ap² e(ωp)² + σ²(Hll) with exact e and the Åström variance of Hll",
                    CheckKind::asymptote);
  double r_min = INFINITY, r_max = 0.0;
  bool all_converged = true;
  for (const SeaPoint& p : sea_grid(o)) {
    ErrorScaleFactor R;
    if (o.error_scale_factor) {
      R.R = *o.error_scale_factor;
      R.converged = true;
    } else {
      R = lead_lag_error_scale_factor(p.omega_p, p.amplitude, p.sigma2, o.jonswap_gamma);
    }
    all_converged = all_converged && R.converged;
    r_min = std::min(r_min, R.R);
    r_max = std::max(r_max, R.R);
    const double law = lead_lag_optimal_cutoff(p.omega_p, p.amplitude, p.sigma2, R.R);
    const double lo = 1e-4 * p.omega_p, hi = 0.99 * p.omega_p;
    const double numeric = minimize_on_log_interval(
        [&](double wc) { return lead_lag_cost(wc, p.omega_p, p.amplitude, p.sigma2, R.R); }, lo, 10 * hi);
    c22.add(rel_error(law, numeric), law / p.omega_p, where_sea(p, law / p.omega_p));
    const double exact = minimize_on_log_interval(
        [&](double wc) {
          const double e = relative_error(transfer_function(StandardFilter{wc}), p.omega_p);
          const LeadLagParameters vw = lead_lag_parameters_as_printed(wc, p.omega_p);
          return R.R * R.R * p.amplitude * p.amplitude * e * e +
                 lead_lag_noise_variance_numeric(wc, vw.v, vw.w_rad_s, p.sigma2);
        },
        lo, 0.9 * p.omega_p);
    c22x.add(rel_error(law, exact), exact / p.omega_p, where_sea(p, exact / p.omega_p));
  }
  report.checks.push_back(c22.finish(tol, "(22) is not the minimizer of (21)"));
  std::ostringstream rnote;
  rnote.precision(4);
  if (o.error_scale_factor) rnote << "R = " << *o.error_scale_factor << " as given by the user";
  else rnote << "R (heavekit's definition: JONSWAP-weighted error ratio, γ = " << o.jonswap_gamma
        << ", fixed point with (22)) ranges " << r_min << " .. " << r_max << " over the grid"
        << (all_converged ? "" : "; the fixed point did not converge everywhere");
  report.checks.push_back(c22x.finish(tol, "the law does not approach the optimum of the exact cost", rnote.str()));
}

}  // namespace heavekit::laws::detail
