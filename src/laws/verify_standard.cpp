// Standard filter: (4), (7), (10), (11), (12) against the transfer function.
#include <cmath>
#include <sstream>

#include "core/step_response.h"
#include "filters/families.h"
#include "laws/numeric.h"
#include "laws/standard.h"
#include "laws/verify.h"
#include "variance/variance.h"

namespace heavekit::laws::detail {

void verify_standard(const VerifyOptions& o, VerifyReport& report) {
  const double tol = o.tolerance;
  CheckBuilder e7("7", "relative error e(ωp), exact form", "|1 - s²H(s)| at s = iωp from the transfer function",
                  CheckKind::exact);
  CheckBuilder e7a("7", "relative error e(ωp), asymptote 2√2 ωc/ωp", "|1 - s²H(s)| from the transfer function",
                   CheckKind::asymptote);
  CheckBuilder v10("10", "noise variance σn²/(2^{7/2} ωc³)", "Åström's algorithm and the Lyapunov method",
                   CheckKind::exact);
  CheckBuilder j11("11", "J bounds the error variance Ap² e²/2 + σ²", "exact e(ωp) and Åström variance",
                   CheckKind::claim);
  for (const RatioPoint& p : ratio_grid(o)) {
    const auto h = transfer_function(StandardFilter{p.omega_c});
    const double e = relative_error(h, p.omega_p);
    e7.add(rel_error(standard_error(p.omega_c, p.omega_p), e), p.ratio, where_ratio(p));
    e7a.add(rel_error(standard_error_asymptote(p.omega_c, p.omega_p), e), p.ratio, where_ratio(p));
    const double sigma2 = 1e-4;
    const double analytic = standard_noise_variance_numeric(p.omega_c, sigma2);
    const double lyapunov = noise_variance(h, sigma2, VarianceMethod::lyapunov).value;
    v10.add(std::max(rel_error(standard_noise_variance(p.omega_c, sigma2), analytic),
                     rel_error(standard_noise_variance(p.omega_c, sigma2), lyapunov)),
            p.ratio, where_ratio(p));
    for (double a : o.amplitudes_m) {
      const double truth = a * a * e * e / 2 + analytic;
      const double bound = standard_cost(p.omega_c, p.omega_p, a, sigma2);
      auto w = where_ratio(p);
      w["amplitude_m"] = a;
      j11.add(std::max(0.0, (truth - bound) / truth), p.ratio, w);
    }
  }
  report.checks.push_back(e7.finish(tol, "the printed exact form differs from the transfer function"));
  report.checks.push_back(e7a.finish(tol, "the asymptote does not converge to the exact error"));
  report.checks.push_back(v10.finish(tol, "the Phillips integral (10) differs from the computed variance"));
  report.checks.push_back(j11.finish(
      tol, "J is not an upper bound of the error variance",
      "the bound holds; it is loose by about 2x in the deterministic part, since a sinusoid of amplitude e·Ap "
      "has mean square e²Ap²/2 while (11) counts e²Ap²"));

  CheckBuilder c12("12", "optimal cutoff ωc,opt", "Brent minimizer of J as printed in (11)", CheckKind::exact);
  CheckBuilder c12x("12", "optimal cutoff ωc,opt", "Brent minimizer of Ap² e(ωp)² + σ² with exact e and Åström variance",
                    CheckKind::asymptote);
  for (const SeaPoint& p : sea_grid(o)) {
    const double law = standard_optimal_cutoff(p.omega_p, p.amplitude, p.sigma2);
    const double lo = 1e-4 * p.omega_p, hi = 0.99 * p.omega_p;
    const double numeric = minimize_on_log_interval(
        [&](double wc) { return standard_cost(wc, p.omega_p, p.amplitude, p.sigma2); }, lo, hi * 10);
    c12.add(rel_error(law, numeric), law / p.omega_p, where_sea(p, law / p.omega_p));
    const double exact = minimize_on_log_interval(
        [&](double wc) {
          const double e = relative_error(transfer_function(StandardFilter{wc}), p.omega_p);
          return p.amplitude * p.amplitude * e * e + standard_noise_variance_numeric(wc, p.sigma2);
        },
        lo, hi);
    c12x.add(rel_error(law, exact), exact / p.omega_p, where_sea(p, exact / p.omega_p));
  }
  report.checks.push_back(c12.finish(tol, "(12) is not the minimizer of (11)"));
  report.checks.push_back(c12x.finish(
      tol, "the law does not approach the optimum of the exact cost",
      "(12) minimizes the asymptotic cost; it approaches the exact optimum as ωc/ωp → 0"));

  // (4) against an ODE simulation of H driven by a unit bias step, and the stated T.
  CheckBuilder s4("4", "bias step response p̂(t)", "RK dopri5 simulation of H(s) driven by a step (Boost.Odeint)",
                  CheckKind::exact);
  CheckBuilder t4("4", "time constant T = 2√2π/ωc", "envelope time constant 1/ωn = √2/ωc of (4)", CheckKind::claim);
  double settling_over_T = 0.0;
  for (double wc : {0.01, 0.05, 0.2, 1.0}) {
    const auto h = transfer_function(StandardFilter{wc});
    const double T = standard_time_constant_as_printed(wc);
    std::vector<double> t;
    for (int i = 0; i <= 2000; ++i) t.push_back(5.0 * T * i / 2000);
    const std::vector<double> y = step_response(h, t);
    double peak = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      peak = std::max(peak, std::abs(y[i]));
      worst = std::max(worst, std::abs(standard_bias_step_response(t[i], wc, 1.0) - y[i]));
    }
    s4.add(worst / peak, 0.0, {{"omega_c_rad_s", wc}});
    t4.add(rel_error(T, std::sqrt(2.0) / wc), 0.0, {{"omega_c_rad_s", wc}});
    settling_over_T = settling_time_s(h) / T;
  }
  report.checks.push_back(s4.finish(1e-6, "(4) differs from the simulated step response",
                                    "compared relative to the response's peak, tolerance 1e-6 (ODE accuracy)"));
  std::ostringstream why;
  why.precision(3);
  why << "T = 2π/ωn is the period of the damped oscillation in (4), 2π times its envelope time constant "
         "1/ωn = √2/ωc; the 2 % settling time of the bias-step response is "
      << settling_over_T << "·T = " << settling_over_T * 2 * std::sqrt(2.0) * M_PI << "/ωc";
  report.checks.push_back(t4.finish(tol, why.str()));

  report.properties.push_back({"standard", "any ωc > 0", true, true,
                               "poles at ωc(−1 ± i)/√2 (double); zeros at the origin"});
}

}  // namespace heavekit::laws::detail
