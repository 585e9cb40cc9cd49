// Zero displacement: (24)-(29) against the transfer function.
#include <cmath>

#include "filters/families.h"
#include "laws/numeric.h"
#include "laws/standard.h"
#include "laws/verify.h"
#include "laws/zero_displacement.h"

namespace heavekit::laws::detail {

void verify_zero_displacement(const VerifyOptions& o, VerifyReport& report) {
  const double tol = o.tolerance;
  const char* tf_error = "|1 - s²Hzd(s)| at s = iωp from the transfer function";
  CheckBuilder e24("24", "relative error ezd(a)", tf_error, CheckKind::exact);
  CheckBuilder a25("25", "a_opt", "Brent minimizer of ezd(a) on the transfer function", CheckKind::exact);
  CheckBuilder a25a("25", "a_opt asymptote 2√2 ωc", "Brent minimizer of ezd(a) on the transfer function",
                    CheckKind::asymptote);
  CheckBuilder m26("26", "minimal error ezd(a_opt) as printed", "minimum of ezd(a) on the transfer function",
                   CheckKind::exact);
  CheckBuilder m26c("26", "minimal error, corrected: ωc²|4ωp² − ωc²|/(ωc⁴ + ωp⁴)",
                    "minimum of ezd(a) on the transfer function", CheckKind::exact);
  CheckBuilder m26a("26", "minimal error asymptote 4(ωc/ωp)²", "minimum of ezd(a) on the transfer function",
                    CheckKind::asymptote);
  CheckBuilder v27("27", "noise variance (9/16)√2 σn²/ωc³ at a = 2√2 ωc", "Åström's algorithm", CheckKind::exact);
  CheckBuilder v27a("27", "noise variance (9/16)√2 σn²/ωc³ at a_opt of (25)", "Åström's algorithm",
                    CheckKind::asymptote);
  CheckBuilder n27("27", "about nine times the standard filter's noise (10)", "Åström variances of Hzd(a_opt) and H",
                   CheckKind::asymptote);
  bool minimum_phase = true, stable = true;
  for (const RatioPoint& p : ratio_grid(o)) {
    const double wc = p.omega_c, wp = p.omega_p;
    for (double a : {-wc, 0.0, wc, 3 * wc}) {
      e24.add(rel_error(zd_error(wc, wp, a), relative_error(transfer_function(ZeroDisplacementFilter{wc, a}), wp)),
              p.ratio, where_ratio(p));
    }
    const double a_numeric = zd_optimal_a_numeric(wc, wp);
    const double a_law = zd_optimal_a(wc, wp);
    // Brent locates a quadratic's minimizer to ~√ε relative: judge a by the error it gives.
    const double e_min = relative_error(transfer_function(ZeroDisplacementFilter{wc, a_numeric}), wp);
    const double e_law = relative_error(transfer_function(ZeroDisplacementFilter{wc, a_law}), wp);
    a25.add(std::max(0.0, (e_law - e_min) / e_min), p.ratio, where_ratio(p));
    a25a.add(rel_error(zd_optimal_a_asymptote(wc), a_numeric), p.ratio, where_ratio(p));
    const double e_best = std::min(e_min, e_law);
    m26.add(rel_error(zd_min_error_as_printed(wc, wp), e_best), p.ratio, where_ratio(p));
    m26c.add(rel_error(zd_min_error_corrected(wc, wp), e_best), p.ratio, where_ratio(p));
    m26a.add(rel_error(zd_min_error_asymptote(wc, wp), e_best), p.ratio, where_ratio(p));
    v27.add(rel_error(zd_noise_variance(wc, 1.0), zd_noise_variance_numeric(wc, zd_optimal_a_asymptote(wc), 1.0)),
            p.ratio, where_ratio(p));
    const double at_opt = zd_noise_variance_numeric(wc, a_law, 1.0);
    v27a.add(rel_error(zd_noise_variance(wc, 1.0), at_opt), p.ratio, where_ratio(p));
    n27.add(rel_error(9.0, at_opt / standard_noise_variance_numeric(wc, 1.0)), p.ratio, where_ratio(p));
    minimum_phase = minimum_phase && a_law > 0.0;
    stable = stable && transfer_function(ZeroDisplacementFilter{wc, a_law}).stability() == Stability::stable;
  }
  report.checks.push_back(e24.finish(tol, "(24) differs from the transfer function"));
  report.checks.push_back(a25.finish(tol, "(25) does not minimize the error"));
  report.checks.push_back(a25a.finish(tol, "the asymptote does not converge"));
  report.checks.push_back(m26.finish(
      tol,
      "printed (26) has √(ωc⁴ + 16ωp⁴) where (24) at (25) gives |4ωp² − ωc²|: substituting (25) into (24) "
      "leaves the radicand (ωc⁴ − 4ωc²ωp²)²; the two agree only as ωc/ωp → 0 (see the corrected form)"));
  report.checks.push_back(m26c.finish(tol, "the corrected form differs from the transfer function"));
  report.checks.push_back(m26a.finish(tol, "the asymptote does not converge"));
  report.checks.push_back(v27.finish(tol, "(27) differs from the computed variance"));
  report.checks.push_back(v27a.finish(tol, "the variance at a_opt does not approach (27)",
                                      "(27) is exact at a = 2√2 ωc, the asymptote of (25); at the exact a_opt it "
                                      "is approached as ωc/ωp → 0"));
  report.checks.push_back(n27.finish(tol, "the ratio does not approach nine",
                                     "(27)/(10) = 9 exactly at a = 2√2 ωc"));
  report.properties.push_back({"zero_displacement", "a from (25)", stable, minimum_phase,
                               "zero at −a < 0 for ωc < ωp: minimum phase, stable (poles of H)"});

  CheckBuilder c29("29", "optimal cutoff ωc,opt,zd", "Brent minimizer of Jzd as printed in (28)", CheckKind::exact);
  CheckBuilder c29x("29", "optimal cutoff ωc,opt,zd",
                    "Brent minimizer of Ap² ezd(a_opt)² + σ²(Hzd) with exact error and Åström variance",
                    CheckKind::asymptote);
  for (const SeaPoint& p : sea_grid(o)) {
    const double law = zd_optimal_cutoff(p.omega_p, p.amplitude, p.sigma2);
    const double lo = 1e-4 * p.omega_p, hi = 0.99 * p.omega_p;
    const double numeric = minimize_on_log_interval(
        [&](double wc) { return zd_cost(wc, p.omega_p, p.amplitude, p.sigma2); }, lo, 10 * hi);
    c29.add(rel_error(law, numeric), law / p.omega_p, where_sea(p, law / p.omega_p));
    const double exact = minimize_on_log_interval(
        [&](double wc) {
          const double a = zd_optimal_a(wc, p.omega_p);
          const double e = relative_error(transfer_function(ZeroDisplacementFilter{wc, a}), p.omega_p);
          return p.amplitude * p.amplitude * e * e + zd_noise_variance_numeric(wc, a, p.sigma2);
        },
        lo, hi);
    c29x.add(rel_error(law, exact), exact / p.omega_p, where_sea(p, exact / p.omega_p));
  }
  report.checks.push_back(c29.finish(tol, "(29) is not the minimizer of (28)"));
  report.checks.push_back(c29x.finish(tol, "the law does not approach the optimum of the exact cost",
                                      "(29) minimizes the asymptotic cost (28)"));
}

}  // namespace heavekit::laws::detail
