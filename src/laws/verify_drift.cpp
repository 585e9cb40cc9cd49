// The extended laws of laws/drift.h (heavekit's, not the paper's): drift integrals against
// the Phillips integral and the Lyapunov method, and (12'), (22'), (29') against Brent
// minimizers of their own costs and of the exact costs built from the transfer functions.
#include <cmath>

#include "filters/families.h"
#include "laws/drift.h"
#include "laws/numeric.h"
#include "laws/standard.h"
#include "laws/verify.h"
#include "laws/zero_displacement.h"
#include "variance/variance.h"

namespace heavekit::laws::detail {
namespace {

double drift_of(const TransferFunction& h, double q, VarianceMethod method) { return drift_variance(h, q, method).value; }

}  // namespace

void verify_drift(const VerifyOptions& o, VerifyReport& report) {
  const double tol = o.tolerance;
  CheckBuilder d11("11'", "drift variance q/(2^{7/2} ωc⁵) of H", "Åström's algorithm and the Lyapunov method on H(s)/s",
                   CheckKind::exact);
  CheckBuilder d28("28'", "drift variance 25q/(2^{7/2} ωc⁵) of Hzd, a = 2√2 ωc", "Åström and Lyapunov on Hzd(s)/s",
                   CheckKind::exact);
  for (const RatioPoint& p : ratio_grid(o)) {
    const auto h = transfer_function(StandardFilter{p.omega_c});
    const auto hzd = transfer_function(ZeroDisplacementFilter{p.omega_c, 2 * std::sqrt(2.0) * p.omega_c});
    const double q = 1e-9;
    d11.add(std::max(rel_error(standard_drift_variance(p.omega_c, q), drift_of(h, q, VarianceMethod::analytic)),
                     rel_error(standard_drift_variance(p.omega_c, q), drift_of(h, q, VarianceMethod::lyapunov))),
            p.ratio, where_ratio(p));
    d28.add(std::max(rel_error(zd_drift_variance(p.omega_c, q), drift_of(hzd, q, VarianceMethod::analytic)),
                     rel_error(zd_drift_variance(p.omega_c, q), drift_of(hzd, q, VarianceMethod::lyapunov))),
            p.ratio, where_ratio(p));
  }
  report.checks.push_back(d11.finish(tol, "the drift integral of H differs from the computed one"));
  report.checks.push_back(d28.finish(tol, "the drift integral of Hzd differs from the computed one"));

  CheckBuilder c12("12'", "optimal cutoff with drift", "Brent minimizer of (11')", CheckKind::exact);
  CheckBuilder c12x("12'", "optimal cutoff with drift",
                    "Brent minimizer of Ap² e(ωp)² + σ² + σb² with exact e, Åström variances", CheckKind::asymptote);
  CheckBuilder c12r("12'", "reduces to (12) at q = 0", "(12)", CheckKind::exact);
  CheckBuilder c22("22'", "lead-lag optimal cutoff with drift", "Brent minimizer of (21'), R by its fixed point",
                   CheckKind::exact);
  CheckBuilder c29("29'", "zero-displacement optimal cutoff with drift", "Brent minimizer of (28')", CheckKind::exact);
  CheckBuilder c29x("29'", "zero-displacement optimal cutoff with drift",
                    "Brent minimizer of Ap² ezd(ωp)² + σ² + σb² with a by (25), exact e, Åström variances",
                    CheckKind::asymptote);
  CheckBuilder c29r("29'", "reduces to (29) at q = 0", "(29)", CheckKind::exact);
  for (const SeaPoint& p : sea_grid(o)) {
    const double wp = p.omega_p, A = p.amplitude, s2 = p.sigma2, lo = 1e-4 * wp, hi = 0.99 * wp;
    c12r.add(rel_error(extended_standard_cutoff(wp, A, s2, 0.0), standard_optimal_cutoff(wp, A, s2)), 0.0, where_sea(p, 0.0));
    c29r.add(rel_error(extended_zd_cutoff(wp, A, s2, 0.0), zd_optimal_cutoff(wp, A, s2)), 0.0, where_sea(p, 0.0));
    for (double q : o.drift) {
      auto where = [&](double ratio) {
        auto w = where_sea(p, ratio);
        w["drift_m2_s5"] = q;
        return w;
      };
      const double law = extended_standard_cutoff(wp, A, s2, q);
      c12.add(rel_error(law, minimize_on_log_interval([&](double wc) { return extended_standard_cost(wc, wp, A, s2, q); }, lo,
                                                      10 * hi)),
              law / wp, where(law / wp));
      const double exact = minimize_on_log_interval(
          [&](double wc) {
            const auto h = transfer_function(StandardFilter{wc});
            const double e = relative_error(h, wp);
            return A * A * e * e + noise_variance(h, s2, VarianceMethod::analytic).value + drift_of(h, q, VarianceMethod::analytic);
          },
          lo, hi);
      c12x.add(rel_error(law, exact), exact / wp, where(exact / wp));
      const ErrorScaleFactor R = o.error_scale_factor ? ErrorScaleFactor{*o.error_scale_factor, 0.0, 0, true}
                                                      : lead_lag_error_scale_factor(wp, A, s2, o.jonswap_gamma, q);
      const double law_ll = extended_lead_lag_cutoff(wp, A, s2, q, R.R);
      c22.add(rel_error(law_ll, minimize_on_log_interval(
                                    [&](double wc) { return extended_standard_cost(wc, wp, R.R * A, s2, q); }, lo, 10 * hi)),
              law_ll / wp, where(law_ll / wp));
      const double law_zd = extended_zd_cutoff(wp, A, s2, q);
      c29.add(rel_error(law_zd, minimize_on_log_interval([&](double wc) { return extended_zd_cost(wc, wp, A, s2, q); }, lo,
                                                         10 * hi)),
              law_zd / wp, where(law_zd / wp));
      const double exact_zd = minimize_on_log_interval(
          [&](double wc) {
            const auto h = transfer_function(ZeroDisplacementFilter{wc, zd_optimal_a(wc, wp)});
            const double e = relative_error(h, wp);
            return A * A * e * e + noise_variance(h, s2, VarianceMethod::analytic).value + drift_of(h, q, VarianceMethod::analytic);
          },
          lo, hi);
      c29x.add(rel_error(law_zd, exact_zd), exact_zd / wp, where(exact_zd / wp));
    }
  }
  report.checks.push_back(c12.finish(tol, "(12') is not the minimizer of (11')"));
  report.checks.push_back(c12x.finish(tol, "(12') does not approach the optimum of the exact cost",
                                      "(12') minimizes the asymptotic cost; it approaches the exact optimum as ωc/ωp → 0"));
  report.checks.push_back(c12r.finish(tol, "(12') at q = 0 is not (12)"));
  report.checks.push_back(c22.finish(tol, "(22') is not the minimizer of (21')"));
  report.checks.push_back(c29.finish(tol, "(29') is not the minimizer of (28')"));
  report.checks.push_back(c29x.finish(tol, "(29') does not approach the optimum of the exact cost",
                                      "(29') minimizes the asymptotic cost; it approaches the exact optimum as ωc/ωp → 0"));
  report.checks.push_back(c29r.finish(tol, "(29') at q = 0 is not (29)"));
}

}  // namespace heavekit::laws::detail
