#include "sweep/higher_order_sweep.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "core/halton.h"
#include "sweep/parallel.h"

namespace heavekit::sweep {
namespace {

// Nodes 1/per_decade of a decade apart from lo, the grid's low corner (which the Ap and σn²
// maxima and the ωp maximum fix), to the first at or past hi: a grid reaching further
// (a lower ωp minimum, say) adds nodes and moves none of the old ones.
std::vector<double> log_axis(double lo, double hi, double per_decade) {
  const int count = std::max(2, static_cast<int>(std::ceil(std::log10(hi / lo) * per_decade - 1e-9)) + 1);
  std::vector<double> v(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) v[static_cast<std::size_t>(i)] = lo * std::pow(10.0, double(i) / per_decade);
  return v;
}

const HigherOrderSection& section(const SweepConfig& c) {
  if (!c.higher_order) throw std::invalid_argument("config: higher_order: missing (the higher-order table's section)");
  if (c.design.constraints.settling_max_s)
    throw std::invalid_argument("config: higher_order: needs constraints.settling_max_s null (a time in seconds breaks "
                                "the scaling with ωp the dimensionless table rests on)");
  return *c.higher_order;
}

// The extremes of σn²/(Ap² ωp^k) over the grid: a corner of it.
std::pair<double, double> reach(const SweepConfig& c, double numerator_lo, double numerator_hi, int k) {
  const double lo = numerator_lo / (c.amplitude.max * c.amplitude.max * std::pow(c.omega_p.max, k));
  const double hi = numerator_hi / (c.amplitude.min * c.amplitude.min * std::pow(c.omega_p.min, k));
  return {lo, hi};
}

}  // namespace

std::vector<double> noise_number_axis(const SweepConfig& c) {
  const auto [lo, hi] = reach(c, c.sigma2.min, c.sigma2.max, 3);
  return log_axis(lo, hi, section(c).points_per_decade);
}

std::vector<double> drift_number_axis(const SweepConfig& c) {
  const double q = c.design.sensor.intensity_m2_s5();
  if (!(q > 0.0)) return {0.0};
  const auto [lo, hi] = reach(c, q, q, 5);
  return log_axis(lo, hi, section(c).points_per_decade);
}

HigherOrderPoint higher_order_point(const SweepConfig& c, double noise_number, double drift_number,
                                    const design::HigherOrderFilter* warm) {
  const design::SeaState unit{1.0, 1.0, noise_number, drift_number};
  const design::SpectralSea sea = design::table_point_sea(unit, c.design.lead_lag.jonswap_gamma);
  design::HigherOrderOptions ho;
  ho.order = section(c).order;
  ho.panels = 48;  // variant_grid's: 0.1 % of E (tests/spectral_test.cpp)
  ho.max_evaluations = 6000;
  ho.rounds = warm ? 1 : 3;
  ho.error_gain_max = section(c).error_gain_max;
  const design::HigherOrderDesign d = design::higher_order_design(sea, c.design, ho, warm);
  HigherOrderPoint p;
  p.filter = d.filter;
  p.omega_c_ratio = d.pole_zero_omega_c_rad_s;
  p.rms_over_amplitude = d.spectral_rms_m;
  p.start_rms_over_amplitude = d.start_rms_m;
  p.evaluations = d.evaluations;
  return p;
}

HigherOrderColumns columns_of(const HigherOrderSweepResult& r, double drift_m2_s5) {
  HigherOrderColumns c;
  c.pole_pairs = r.order / 2;
  c.drift_m2_s5 = drift_m2_s5;
  c.noise_number = r.noise_number;
  c.drift_number = r.drift_number;
  for (const HigherOrderPoint& p : r.points) {
    c.gain.push_back(p.filter.gain);
    c.omega_c_ratio.push_back(p.omega_c_ratio);
    for (int k = 0; k < c.pole_pairs; ++k) {
      c.pole_omega_ratio[k].push_back(p.filter.pole_omega_rad_s[static_cast<std::size_t>(k)]);
      c.pole_zeta[k].push_back(p.filter.pole_zeta[static_cast<std::size_t>(k)]);
    }
    for (int j = 0; j + 2 < c.pole_pairs; ++j) {
      c.zero_c_ratio[j].push_back(p.filter.zero_c_rad_s[static_cast<std::size_t>(j)]);
      c.zero_d_ratio[j].push_back(p.filter.zero_d_rad2_s2[static_cast<std::size_t>(j)]);
    }
  }
  return c;
}

runtime::HigherOrderTableView HigherOrderColumns::view() const {
  runtime::HigherOrderTableView v;
  v.grid = {{{noise_number.data(), noise_number.size(), true},
             {drift_number.data(), drift_number.size(), drift_number.size() > 1},
             {single.data(), 1, false}}};
  v.pole_pairs = pole_pairs;
  v.drift_m2_s5 = drift_m2_s5;
  v.gain = gain.data();
  v.omega_c_ratio = omega_c_ratio.data();
  for (int k = 0; k < pole_pairs; ++k) v.pole_omega_ratio[k] = pole_omega_ratio[k].data(), v.pole_zeta[k] = pole_zeta[k].data();
  for (int j = 0; j + 2 < pole_pairs; ++j) v.zero_c_ratio[j] = zero_c_ratio[j].data(), v.zero_d_ratio[j] = zero_d_ratio[j].data();
  return v;
}

design::HigherOrderFilter filter_of(const runtime::FilterDesign<double>& d) {
  design::HigherOrderFilter f;
  f.gain = d.gain;
  for (int k = 0; k < d.pole_pairs; ++k) f.pole_omega_rad_s.push_back(d.pole_omega_rad_s[k]), f.pole_zeta.push_back(d.pole_zeta[k]);
  for (int j = 0; j + 2 < d.pole_pairs; ++j) f.zero_c_rad_s.push_back(d.zero_c_rad_s[j]), f.zero_d_rad2_s2.push_back(d.zero_d_rad2_s2[j]);
  return f;
}

design::HigherOrderFilter nearest_point_filter(const runtime::HigherOrderTableView& view, double noise_number,
                                              double drift_number, double& omega_c_ratio) {
  // The runtime's own code, at ωp = 1, Ap = 1, where ν = σn² and β = q.
  runtime::HigherOrderTableView at_unit = view;
  at_unit.drift_m2_s5 = drift_number;
  const auto d = runtime::higher_order_design_at(at_unit, 1.0, 1.0, noise_number);
  omega_c_ratio = d.omega_c_rad_s;
  return filter_of(d);
}

HigherOrderSweepResult run_higher_order_sweep(const SweepConfig& c, int jobs,
                                              const std::function<void(std::size_t, std::size_t)>& progress) {
  HigherOrderSweepResult r;
  r.order = section(c).order;
  r.noise_number = noise_number_axis(c);
  r.drift_number = drift_number_axis(c);
  const std::size_t nn = r.noise_number.size(), nb = r.drift_number.size();
  r.points.resize(nn * nb);
  const std::size_t extra = static_cast<std::size_t>(section(c).interpolation_samples), total = 2 * nn * nb + extra;
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  auto tick = [&]() {
    const std::size_t d = ++done;
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress(d, total);
  };
  parallel_for(nb, jobs, [&](std::size_t b) {  // a line of constant β, in ascending ν
    for (std::size_t i = 0; i < nn; ++i) {
      const design::HigherOrderFilter* warm = i ? &r.points[(i - 1) * nb + b].filter : nullptr;
      r.points[i * nb + b] = higher_order_point(c, r.noise_number[i], r.drift_number[b], warm);
      tick();
    }
  });

  // One consensus pass (Jacobi, so thread-independent): each point re-solved from each of its
  // four neighbours' optima, keeping the best. Neighbouring lines that found different local
  // optima mostly agree afterwards.
  const std::vector<HigherOrderPoint> first = r.points;
  parallel_for(first.size(), jobs, [&](std::size_t idx) {
    const std::size_t i = idx / nb, b = idx % nb;
    const std::size_t neighbours[4] = {i ? idx - nb : idx, i + 1 < nn ? idx + nb : idx, b ? idx - 1 : idx,
                                       b + 1 < nb ? idx + 1 : idx};
    for (std::size_t n : neighbours) {
      if (n == idx) continue;
      HigherOrderPoint p = higher_order_point(c, r.noise_number[i], r.drift_number[b], &first[n].filter);
      if (p.rms_over_amplitude < r.points[idx].rms_over_amplitude * (1.0 - 1e-9)) {
        p.evaluations += r.points[idx].evaluations;
        r.points[idx] = p;
      }
    }
    tick();
  });

  // Lookup quality: at Halton points in the axes' log coordinates, E of the runtime's
  // nearest-point design against that filter re-optimized there (so excess ≥ 0).
  const HigherOrderColumns columns = columns_of(r, c.design.sensor.intensity_m2_s5());
  const runtime::HigherOrderTableView view = columns.view();
  std::vector<double> excess(extra, 0.0), rms(extra, 0.0), where_nu(extra), where_beta(extra);
  std::vector<int> unstable(extra, 0);
  parallel_for(extra, jobs, [&](std::size_t s) {
    const int index = static_cast<int>(s) + 1;
    const double nu = r.noise_number.front() * std::pow(r.noise_number.back() / r.noise_number.front(), halton(index, 2));
    const double beta = nb > 1 ? r.drift_number.front() * std::pow(r.drift_number.back() / r.drift_number.front(), halton(index, 3))
                               : r.drift_number.front();
    where_nu[s] = nu, where_beta[s] = beta;
    double ratio = 0.0;
    const design::HigherOrderFilter f = nearest_point_filter(view, nu, beta, ratio);
    const design::SpectralSea sea = design::table_point_sea({1.0, 1.0, nu, beta}, c.design.lead_lag.jonswap_gamma);
    const design::SpectralError looked_up = design::spectral_error(f.transfer_function(), sea);
    const HigherOrderPoint direct = higher_order_point(c, nu, beta, &f);
    if (!looked_up.ok) unstable[s] = 1;
    else excess[s] = looked_up.total_m2() / (direct.rms_over_amplitude * direct.rms_over_amplitude) - 1.0;
    rms[s] = direct.rms_over_amplitude;
    tick();
  });
  HigherOrderLookupQuality& q = r.lookup_quality;
  q.samples = static_cast<int>(extra);
  std::vector<double> useful;
  for (std::size_t s = 0; s < extra; ++s) {
    q.unstable += unstable[s];
    if (excess[s] > q.max_rel_excess) q.max_rel_excess = excess[s], q.worst_noise_number = where_nu[s], q.worst_drift_number = where_beta[s];
    if (rms[s] < 0.1) useful.push_back(excess[s]);
  }
  q.median_rel_excess = median(excess);
  q.useful_samples = static_cast<int>(useful.size());
  q.useful_max_rel_excess = useful.empty() ? 0.0 : *std::max_element(useful.begin(), useful.end());
  q.useful_median_rel_excess = median(useful);
  return r;
}

}  // namespace heavekit::sweep
