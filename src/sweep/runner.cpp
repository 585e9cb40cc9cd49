#include "sweep/runner.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "core/halton.h"
#include "design/ipopt_solver.h"
#include "design/spectral_cost.h"
#include "sweep/parallel.h"
#include "heavekit/runtime/table_interpolation.h"

namespace heavekit::sweep {

std::size_t point_index(const SweepConfig& c, int i, int j, int k) {
  return (static_cast<std::size_t>(i) * c.amplitude.count + j) * c.sigma2.count + k;
}

design::PointDesign rebuild_point(const SweepConfig& config, const design::SeaState& sea,
                                  const design::SolveReport& solve, const design::Design* evaluated_pole_zero,
                                  const design::SolveReport* spectral_solve) {
  design::PointDesign p;
  p.sea = sea;
  p.standard = design::standard_design(sea, config.design);
  p.lead_lag = design::lead_lag_design(sea, config.design, &p.lead_lag_R);
  p.zero_displacement = design::zero_displacement_design(sea, config.design);
  p.pole_zero = evaluated_pole_zero ? *evaluated_pole_zero
                                    : design::pole_zero_from_variables(sea, config.design, solve.variables);
  if (solve.status == "failed" && config.design.constraints.settling_max_s)
    p.pole_zero.note = "no design within the bounds meets settling_max_s";
  p.pole_zero.admissible = p.pole_zero.stable && solve.min_constraint_margin >= -1e-9;
  p.solve = solve;
  if (spectral_solve) {
    const design::SpectralDesigns s = design::spectral_designs_from(
        design::table_point_sea(sea, config.design.lead_lag.jonswap_gamma), sea, config.design, spectral_solve->variables);
    p.has_spectral = true;
    p.spectral_standard = s.standard;
    p.spectral_lead_lag = s.lead_lag;
    p.spectral_zero_displacement = s.zero_displacement;
    p.spectral_pole_zero = s.pole_zero;
    p.spectral_solve = *spectral_solve;
  }
  return p;
}

SweepResult run_sweep(const SweepConfig& config, const RunOptions& options) {
  const auto wp = config.omega_p.values(), amp = config.amplitude.values(), s2 = config.sigma2.values();
  SweepResult result;
  result.points.resize(config.point_count());
  std::vector<int> lines;
  const int line_count = config.amplitude.count * config.sigma2.count;
  for (int line = 0; line < line_count; ++line)
    if (line % options.shard_count == options.shard_index - 1) lines.push_back(line);
  const std::size_t total = lines.size() * static_cast<std::size_t>(config.omega_p.count);

  std::atomic<std::size_t> next_line{0}, done{0};
  std::mutex progress_mutex;
  auto worker = [&]() {
    for (std::size_t l = next_line++; l < lines.size(); l = next_line++) {
      const int j = lines[l] / config.sigma2.count, k = lines[l] % config.sigma2.count;
      std::optional<design::PoleZeroVariables> warm, spectral_warm;
      for (int i = 0; i < config.omega_p.count; ++i) {
        const design::SeaState sea{wp[static_cast<std::size_t>(i)], amp[static_cast<std::size_t>(j)],
                                   s2[static_cast<std::size_t>(k)], config.design.sensor.intensity_m2_s5()};
        design::SolveReport solve;
        const design::Design pole_zero = design::pole_zero_design(sea, config.design, warm ? &*warm : nullptr, solve);
        warm = solve.variables;
        // The spectral pole-zero variant, from the (31) optimum, its own neighbour and the standard
        // filter; skipped for a header without them (the (31) designs do not depend on it).
        design::SolveReport spectral;
        if (config.output.spectral) {
          const design::SpectralSea spectral_sea = design::table_point_sea(sea, config.design.lead_lag.jonswap_gamma);
          std::vector<design::PoleZeroVariables> starts{solve.variables};
          if (spectral_warm) starts.push_back(*spectral_warm);
          starts.push_back(design::global_starts(sea, config.design, nullptr).front());
          design::spectral_pole_zero_from(spectral_sea, design::variant_grid(spectral_sea), config.design, starts, spectral);
          spectral_warm = spectral.variables;
        }
        PointRecord& record = result.points[point_index(config, i, j, k)];
        record.design = rebuild_point(config, sea, solve, &pole_zero, config.output.spectral ? &spectral : nullptr);
        record.computed = true;
        if (options.cross_check_ipopt) {
          const design::IpoptResult ip = design::solve_pole_zero_ipopt(sea, config.design);
          record.ipopt_rel_diff = (ip.J - record.design.pole_zero.J) / record.design.pole_zero.J;
          record.ipopt_status = ip.status;
        }
        const std::size_t d = ++done;
        if (options.progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          options.progress(d, total);
        }
      }
    }
  };
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(lines.size())));
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  return result;
}

InterpolationQuality interpolation_quality(const SweepConfig& config, const SweepResult& result) {
  InterpolationQuality q;
  const std::vector<double> axes[3] = {config.omega_p.values(), config.amplitude.values(), config.sigma2.values()};
  const Axis* axis_config[3] = {&config.omega_p, &config.amplitude, &config.sigma2};
  runtime::GridView grid;
  for (int k = 0; k < 3; ++k) grid.axes[k] = {axes[k].data(), axes[k].size(), axis_config[k]->log_spacing};
  std::vector<double> table[4];
  for (const PointRecord& r : result.points) {
    const design::Design& d = r.design.pole_zero;
    table[0].push_back(d.omega_c_rad_s);
    table[1].push_back(d.gain);
    table[2].push_back(d.zero_rad_s);
    table[3].push_back(d.pole_rad_s);
  }
  std::vector<double> excess;
  for (int n = 1; n <= config.interpolation_samples; ++n) {
    double x[3];
    const int bases[3] = {2, 3, 5};
    for (int k = 0; k < 3; ++k) {
      const double t = halton(n, bases[k]);
      const Axis& a = *axis_config[k];
      x[k] = a.log_spacing ? std::exp(std::log(a.min) + t * (std::log(a.max) - std::log(a.min))) : a.min + t * (a.max - a.min);
    }
    runtime::AxisPosition<double> pos[3];
    for (int k = 0; k < 3; ++k) pos[k] = runtime::locate(grid.axes[k], x[k]);
    const design::SeaState sea{x[0], x[1], x[2], config.design.sensor.intensity_m2_s5()};
    const double wc = runtime::interpolate(grid, table[0].data(), pos), K = runtime::interpolate(grid, table[1].data(), pos);
    const double z = runtime::interpolate(grid, table[2].data(), pos), p = runtime::interpolate(grid, table[3].data(), pos);
    const TransferFunction h = transfer_function(PoleZeroFilter{wc, K, z, p, config.design.zeta});
    if (h.stability() != Stability::stable) ++q.unstable;
    const double J_interp = design::cost(h, sea, config.design.cost);
    const design::PoleZeroVariables warm{std::log(wc / x[0]), K, z / wc, p / wc};
    design::SolveReport solve;
    const double J_direct = design::pole_zero_design(sea, config.design, &warm, solve).J;
    const double e = J_interp / J_direct - 1.0;
    excess.push_back(e);
    if (e <= 0.01) ++q.within_one_percent;
    if (J_direct < 0.5 * x[1] * x[1]) {
      ++q.useful_samples;
      if (e <= 0.01) ++q.useful_within_one_percent;
      q.useful_max_rel_excess = std::max(q.useful_max_rel_excess, e);
    }
    if (e >= q.max_rel_excess || q.worst_at.empty()) {
      q.max_rel_excess = std::max(e, q.max_rel_excess);
      q.worst_at = {{"omega_p_rad_s", x[0]}, {"amplitude_m", x[1]}, {"sigma2", x[2]}};
    }
  }
  q.samples = static_cast<int>(excess.size());
  q.median_rel_excess = median(excess);
  return q;
}

SweepSummary summarize(const SweepResult& result) {
  SweepSummary s;
  std::vector<double> evaluations, ratios;
  for (const PointRecord& r : result.points) {
    if (!r.computed) continue;
    const design::PointDesign& p = r.design;
    ++s.points;
    for (const design::Design* d : {&p.standard, &p.lead_lag, &p.zero_displacement, &p.pole_zero}) {
      s.all_stable = s.all_stable && d->stable;
      s.max_variance_check_rel_diff = std::max(s.max_variance_check_rel_diff, d->variance_check_rel_diff);
    }
    s.all_admissible = s.all_admissible && p.pole_zero.admissible;
    s.all_solver_ok = s.all_solver_ok && p.solve.status == "ok";
    if (p.pole_zero.J > p.standard.J * (1 + 1e-9)) ++s.pole_zero_worse_than_standard;
    if (p.lead_lag.admissible) {
      ++s.lead_lag_admissible;
      if (p.pole_zero.J > p.lead_lag.J * (1 + 1e-9)) ++s.pole_zero_worse_than_lead_lag;
    }
    evaluations.push_back(p.solve.evaluations);
    ratios.push_back(p.pole_zero.J / p.standard.J);
    if (r.ipopt_rel_diff)
      s.max_ipopt_rel_diff = std::max(s.max_ipopt_rel_diff.value_or(0.0), std::abs(*r.ipopt_rel_diff));
  }
  s.median_evaluations = median(evaluations);
  s.median_J_ratio_pole_zero_to_standard = median(ratios);
  return s;
}

}  // namespace heavekit::sweep
