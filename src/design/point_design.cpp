#include "design/point_design.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <unsupported/Eigen/AutoDiff>

#include "core/halton.h"
#include "core/step_response.h"
#include "laws/drift.h"
#include "laws/lead_lag.h"
#include "laws/numeric.h"
#include "laws/standard.h"
#include "laws/zero_displacement.h"
#include "variance/variance.h"

namespace heavekit::design {

TransferFunction Design::transfer_function(double zeta) const {
  switch (family) {
    case Family::standard: return heavekit::transfer_function(StandardFilter{omega_c_rad_s, zeta});
    case Family::lead_lag: return heavekit::transfer_function(LeadLagFilter{omega_c_rad_s, v, w_rad_s, zeta});
    case Family::zero_displacement: return heavekit::transfer_function(ZeroDisplacementFilter{omega_c_rad_s, a_rad_s, zeta});
    case Family::pole_zero:
      return heavekit::transfer_function(PoleZeroFilter{omega_c_rad_s, gain, zero_rad_s, pole_rad_s, zeta});
  }
  return {};
}

namespace {

double clamp_cutoff(double omega_c, const SeaState& sea, const Constraints& c, std::string& note) {
  const double lo = c.omega_c_ratio_min * sea.omega_p_rad_s, hi = c.omega_c_ratio_max * sea.omega_p_rad_s;
  if (omega_c > hi || omega_c < lo) note = "law cutoff clamped to the omega_c_ratio bounds";
  return std::clamp(omega_c, lo, hi);
}

}  // namespace

void evaluate_design(Design& d, const SeaState& sea, const DesignOptions& options, bool full) {
  const TransferFunction h = d.transfer_function(options.zeta);
  d.stable = h.stability() == Stability::stable;
  d.J = cost(h, sea, options.cost);
  d.errors = errors_at_cost_frequencies(h, sea, options.cost);
  const VarianceResult analytic = noise_variance(h, sea.sigma2, VarianceMethod::analytic);
  d.noise_std_m = analytic.ok() ? std::sqrt(analytic.value) : INFINITY;
  const VarianceResult drift = drift_variance(h, sea.drift_m2_s5, VarianceMethod::analytic);
  d.drift_std_m = drift.ok() ? std::sqrt(drift.value) : INFINITY;
  d.variance_check_rel_diff = NAN;
  d.settling_time_s = NAN;
  if (!full) return;
  const VarianceResult lyapunov = noise_variance(h, sea.sigma2, VarianceMethod::lyapunov);
  d.variance_check_rel_diff =
      analytic.ok() && lyapunov.ok() ? std::abs(analytic.value - lyapunov.value) / analytic.value : INFINITY;
  d.settling_time_s = settling_time_s(h);
}

double standard_reference_cost(const SeaState& sea, const DesignOptions& options) {
  std::string note;
  const double wc = clamp_cutoff(laws::extended_standard_cutoff(sea.omega_p_rad_s, sea.amplitude_m, sea.sigma2, sea.drift_m2_s5), sea,
                                 options.constraints, note);
  return cost(heavekit::transfer_function(StandardFilter{wc, options.zeta}), sea, options.cost);
}

Design standard_design(const SeaState& sea, const DesignOptions& options) {
  Design d;
  d.family = Family::standard;
  d.omega_c_rad_s = clamp_cutoff(laws::extended_standard_cutoff(sea.omega_p_rad_s, sea.amplitude_m, sea.sigma2, sea.drift_m2_s5), sea,
                                 options.constraints, d.note);  // (12), or (12') with drift
  d.gain = 1.0;
  d.zero_rad_s = d.pole_rad_s = -d.omega_c_rad_s;  // H as the case K = 1, z = p of Hpz
  evaluate_design(d, sea, options);
  return d;
}

Design lead_lag_design(const SeaState& sea, const DesignOptions& options, double* R_used) {
  Design d;
  d.family = Family::lead_lag;
  double R = 0.0;
  if (options.lead_lag.error_scale_factor) {
    R = *options.lead_lag.error_scale_factor;
    d.omega_c_rad_s = laws::extended_lead_lag_cutoff(sea.omega_p_rad_s, sea.amplitude_m, sea.sigma2, sea.drift_m2_s5, R);  // (22')
  } else {
    const auto fixed_point =
        laws::lead_lag_error_scale_factor(sea.omega_p_rad_s, sea.amplitude_m, sea.sigma2, options.lead_lag.jonswap_gamma,
                                          sea.drift_m2_s5);
    R = fixed_point.R;
    d.omega_c_rad_s = fixed_point.omega_c_rad_s;
  }
  if (R_used) *R_used = R;
  d.omega_c_rad_s = clamp_cutoff(d.omega_c_rad_s, sea, options.constraints, d.note);
  const auto vw = laws::lead_lag_parameters_as_printed(d.omega_c_rad_s, sea.omega_p_rad_s);  // (19), (20)
  d.v = vw.v;
  d.w_rad_s = vw.w_rad_s;
  // As a pole-zero filter: K = v, z = −w, p = −v w.
  d.gain = d.v;
  d.zero_rad_s = -d.w_rad_s;
  d.pole_rad_s = -d.v * d.w_rad_s;
  const Constraints& c = options.constraints;
  const double z_ratio = d.zero_rad_s / d.omega_c_rad_s, p_ratio = -d.pole_rad_s / d.omega_c_rad_s;
  d.admissible = d.gain >= c.gain_min && d.gain <= c.gain_max && z_ratio >= c.zero_ratio_min &&
                 z_ratio <= c.zero_ratio_max && p_ratio >= c.pole_ratio_min && p_ratio <= c.pole_ratio_max;
  evaluate_design(d, sea, options);
  if (!d.admissible) {
    if (!d.note.empty()) d.note += "; ";
    d.note += "outside the pole-zero constraints (gain v < 0 or pole/zero beyond their ratio bounds)";
  }
  if (c.settling_max_s && d.settling_time_s > *c.settling_max_s) d.admissible = false;
  return d;
}

Design zero_displacement_design(const SeaState& sea, const DesignOptions& options) {
  Design d;
  d.family = Family::zero_displacement;
  d.omega_c_rad_s = clamp_cutoff(laws::extended_zd_cutoff(sea.omega_p_rad_s, sea.amplitude_m, sea.sigma2, sea.drift_m2_s5),
                                 sea, options.constraints, d.note);              // (29), or (29') with drift
  d.a_rad_s = laws::zd_optimal_a(d.omega_c_rad_s, sea.omega_p_rad_s);            // (25)
  evaluate_design(d, sea, options);
  return d;
}

// ---- pole-zero optimization ----------------------------------------------------------

namespace {

struct Problem {
  const std::function<bool(const PoleZeroAD*, PoleZeroAD&)>* cost;
  double scale;
  double band_gain_min;
  int evaluations = 0;
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* p = static_cast<Problem*>(data);
  ++p->evaluations;
  PoleZeroAD u[4];
  for (unsigned i = 0; i < n; ++i) u[i] = PoleZeroAD(x[i], 4, static_cast<int>(i));
  PoleZeroAD J;
  if (!(*p->cost)(u, J)) {
    if (grad) std::fill(grad, grad + n, 0.0);
    return 1e30;
  }
  if (grad)
    for (unsigned i = 0; i < n; ++i) grad[i] = J.derivatives()(static_cast<int>(i)) / p->scale;
  return J.value() / p->scale;
}

double band_gain(unsigned, const double* x, double* grad, void* data) {
  return band_gain_constraint(x, static_cast<Problem*>(data)->band_gain_min, grad);
}

}  // namespace

LocalSolve solve_pole_zero_local(const std::function<bool(const PoleZeroAD*, PoleZeroAD&)>& cost, double scale,
                                 const DesignOptions& options, PoleZeroVariables& u) {
  PoleZeroVariables lo, hi;
  variable_bounds(options.constraints, lo, hi);
  for (int i = 0; i < 4; ++i) u[i] = std::clamp(u[i], lo[i], hi[i]);
  Problem problem{&cost, scale, options.constraints.band_gain_min};
  nlopt::opt opt(options.solver.local_algorithm == "mma" ? nlopt::LD_MMA : nlopt::LD_SLSQP, 4);
  opt.set_lower_bounds(std::vector<double>(lo.begin(), lo.end()));
  opt.set_upper_bounds(std::vector<double>(hi.begin(), hi.end()));
  opt.set_min_objective(objective, &problem);
  opt.add_inequality_constraint(band_gain, &problem, 1e-12);
  opt.set_ftol_rel(options.solver.relative_tolerance);
  opt.set_xtol_rel(1e-10);
  opt.set_maxeval(options.solver.max_evaluations);
  std::vector<double> x(u.begin(), u.end());
  LocalSolve out;
  double f = 0.0;
  try {
    const nlopt::result r = opt.optimize(x, f);
    if (r == nlopt::MAXEVAL_REACHED) out.status = "max_evaluations";
  } catch (const nlopt::roundoff_limited&) {
    f = objective(4, x.data(), nullptr, &problem);  // converged as far as rounding allows
  } catch (const std::exception&) {
    out.status = "failed";
    f = objective(4, x.data(), nullptr, &problem);
  }
  out.evaluations = problem.evaluations;
  for (int i = 0; i < 4; ++i) u[i] = x[static_cast<std::size_t>(i)];
  out.value = f * scale;
  return out;
}

void variable_bounds(const Constraints& c, PoleZeroVariables& lo, PoleZeroVariables& hi) {
  lo = {std::log(c.omega_c_ratio_min), c.gain_min, c.zero_ratio_min, -c.pole_ratio_max};
  hi = {std::log(c.omega_c_ratio_max), c.gain_max, c.zero_ratio_max, -c.pole_ratio_min};
}

std::vector<PoleZeroVariables> global_starts(const SeaState& sea, const DesignOptions& options,
                                             const PoleZeroVariables* warm_start) {
  PoleZeroVariables lo, hi;
  variable_bounds(options.constraints, lo, hi);
  std::vector<PoleZeroVariables> starts;
  if (warm_start) starts.push_back(*warm_start);
  const double r_std =
      laws::extended_standard_cutoff(sea.omega_p_rad_s, sea.amplitude_m, sea.sigma2, sea.drift_m2_s5) / sea.omega_p_rad_s;
  starts.push_back({std::log(r_std), 1.0, -1.0, -1.0});
  const int bases[4] = {2, 3, 5, 7};
  for (int k = 1; k <= options.solver.starts; ++k) {
    PoleZeroVariables s;
    for (int i = 0; i < 4; ++i) s[i] = lo[i] + (hi[i] - lo[i]) * halton(k, bases[i]);
    starts.push_back(s);
  }
  return starts;
}

double solve_pole_zero_from(const SeaState& sea, const DesignOptions& options, PoleZeroVariables& u, int& evaluations,
                            std::string& status) {
  const std::function<bool(const PoleZeroAD*, PoleZeroAD&)> cost = [&](const PoleZeroAD* v, PoleZeroAD& J) {
    return pole_zero_cost(v, sea, options.cost, options.zeta, J);
  };
  // Scaled by the standard design's J, so the optimizer sees O(1) values.
  const LocalSolve r = solve_pole_zero_local(cost, std::max(standard_reference_cost(sea, options), 1e-300), options, u);
  evaluations += r.evaluations;
  status = r.status;
  return r.value;
}

Design pole_zero_from_variables(const SeaState& sea, const DesignOptions& options, const PoleZeroVariables& u) {
  Design d;
  d.family = Family::pole_zero;
  d.omega_c_rad_s = std::exp(u[0]) * sea.omega_p_rad_s;
  d.gain = u[1];
  d.zero_rad_s = u[2] * d.omega_c_rad_s;
  d.pole_rad_s = u[3] * d.omega_c_rad_s;
  evaluate_design(d, sea, options);
  return d;
}

Design pole_zero_design(const SeaState& sea, const DesignOptions& options, const PoleZeroVariables* warm_start,
                        SolveReport& report) {
  PoleZeroVariables lo, hi;
  variable_bounds(options.constraints, lo, hi);
  const std::vector<PoleZeroVariables> starts = global_starts(sea, options, warm_start);
  double best = INFINITY;
  report = SolveReport{};
  for (PoleZeroVariables u : starts) {
    std::string status;
    const double J = solve_pole_zero_from(sea, options, u, report.evaluations, status);
    ++report.local_solves;
    if (J < best) {
      best = J;
      report.variables = u;
      report.status = status;
    }
  }
  // A cancelling pair (z = p) leaves p on a flat direction of J: its value is arbitrary and
  // would make neighbouring table entries unrelated. Move it to the slow bound, where the
  // neighbours' poles sit, and polish again from there.
  if (std::abs(report.variables[2] - report.variables[3]) < 1e-3 * std::abs(report.variables[3])) {
    PoleZeroVariables u = report.variables;
    u[2] = u[3] = -options.constraints.pole_ratio_min;
    std::string status;
    const double J = solve_pole_zero_from(sea, options, u, report.evaluations, status);
    ++report.local_solves;
    if (J <= best * (1 + 1e-9)) {
      best = std::min(best, J);
      report.variables = u;
      report.status = status;
    }
  }
  // Optional settling bound: the settling time falls with the cutoff, so raise the lower
  // bound on ωc by bisection until the optimum satisfies it.
  Design d = pole_zero_from_variables(sea, options, report.variables);
  const Constraints& c = options.constraints;
  if (c.settling_max_s && d.settling_time_s > *c.settling_max_s) {
    double feasible_lo = std::log(c.omega_c_ratio_max), infeasible_lo = report.variables[0];
    DesignOptions raised = options;
    PoleZeroVariables best_feasible{};
    bool found = false;
    for (int i = 0; i < 25; ++i) {
      const double mid = (i == 0) ? feasible_lo : 0.5 * (feasible_lo + infeasible_lo);
      raised.constraints.omega_c_ratio_min = std::exp(mid) * (1 - 1e-12);
      PoleZeroVariables u = report.variables;
      u[0] = std::max(u[0], mid);
      std::string status;
      solve_pole_zero_from(sea, raised, u, report.evaluations, status);
      ++report.local_solves;
      const Design trial = pole_zero_from_variables(sea, options, u);
      if (trial.settling_time_s <= *c.settling_max_s) {
        feasible_lo = mid;
        best_feasible = u;
        found = true;
      } else {
        if (i == 0) break;
        infeasible_lo = mid;
      }
      if (i > 0 && feasible_lo - infeasible_lo < 1e-4) break;
    }
    if (found) {
      report.variables = best_feasible;
      d = pole_zero_from_variables(sea, options, best_feasible);
    } else {
      report.status = "failed";
      d.note = "no design within the bounds meets settling_max_s";
    }
  }
  // Constraint margins, each relative to its bound's scale.
  const PoleZeroVariables& u = report.variables;
  double margin = INFINITY;
  for (int i = 0; i < 4; ++i) margin = std::min({margin, (u[i] - lo[i]) / (hi[i] - lo[i]), (hi[i] - u[i]) / (hi[i] - lo[i])});
  margin = std::min(margin, -band_gain_constraint(u.data(), c.band_gain_min, nullptr) / c.band_gain_min);
  if (c.settling_max_s) margin = std::min(margin, (*c.settling_max_s - d.settling_time_s) / *c.settling_max_s);
  report.min_constraint_margin = margin;
  d.admissible = d.stable && margin >= -1e-9;
  return d;
}

PointDesign design_point(const SeaState& sea, const DesignOptions& options, const PoleZeroVariables* warm_start) {
  PointDesign p;
  p.sea = sea;
  p.standard = standard_design(sea, options);
  p.lead_lag = lead_lag_design(sea, options, &p.lead_lag_R);
  p.zero_displacement = zero_displacement_design(sea, options);
  p.pole_zero = pole_zero_design(sea, options, warm_start, p.solve);
  return p;
}

}  // namespace heavekit::design
