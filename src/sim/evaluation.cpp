#include "sim/evaluation.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "codegen/table_reader.h"
#include "heavekit/runtime/delayed_heave.h"
#include "heavekit/runtime/fixed_lag_smoother.h"
#include "heavekit/runtime/heave_observer.h"

namespace heavekit::sim {

std::string RunOptions::validate() const {
  if (families.empty() && spectral_families.empty() && !higher_order && !observer) return "filters: at least one family is needed";
  if (!(sigma2_m2_s3 > 0.0 && sigma2_m2_s3 < 1.0)) return "sigma2 must be in (0, 1) (m/s²)²·s, got " + std::to_string(sigma2_m2_s3);
  if (!(nominal_omega_p_rad_s > 0.0 && nominal_omega_p_rad_s < 10.0))
    return "omega_p_rad_s must be in (0, 10) rad/s, got " + std::to_string(nominal_omega_p_rad_s);
  if (!(nominal_amplitude_m > 0.0 && nominal_amplitude_m < 100.0))
    return "amplitude_m must be in (0, 100) m, got " + std::to_string(nominal_amplitude_m);
  if (!(settling_cycles >= 1.0 && settling_cycles <= 100.0))
    return "settling cycles must be in [1, 100], got " + std::to_string(settling_cycles);
  if (estimator_window != 256 && estimator_window != 512 && estimator_window != 1024 && estimator_window != 2048)
    return "estimator window must be 256, 512, 1024 or 2048 samples, got " + std::to_string(estimator_window);
  for (double d : delays_s)
    if (!(d >= 1.0 && d <= 600.0)) return "delay must be in [1, 600] s, got " + std::to_string(d);
  if (!(design_latency_s == -1.0 || (design_latency_s >= 0.0 && design_latency_s <= 600.0)))
    return "design latency must be in [0, 600] s (or -1: within the sample), got " + std::to_string(design_latency_s);
  return {};
}

namespace {

template <std::size_t N>
double cutoff_of(const runtime::AdaptiveHeaveFilter<double, N>& f) { return f.design().omega_c_rad_s; }
template <std::size_t N>
double cutoff_of(const runtime::HeaveObserver<double, N>&) { return NAN; }  // no cutoff: a Kalman gain

// The observer's own delayed outputs, one fixed-lag smoother a delay, fed from inside it.
using Smoother = runtime::FixedLagSmoother<double, 60000>;  // 600 s at 100 Hz
template <class Filter>
std::vector<std::unique_ptr<Smoother>> smoothers(Filter&, const std::vector<double>&, double) { return {}; }
template <std::size_t N>
std::vector<std::unique_ptr<Smoother>> smoothers(runtime::HeaveObserver<double, N>& filter, const std::vector<double>& delays_s, double rate) {
  std::vector<std::unique_ptr<Smoother>> out;
  for (double d : delays_s) {
    out.push_back(std::make_unique<Smoother>(d, rate));
    filter.attach(*out.back());
  }
  return out;
}

// The controller's worker, for the observer with background_design: it runs a re-design
// `latency` samples after step() asked for it (the result takes over at the next step).
template <class Filter>
void serve_background_design(Filter&, long, long, long&) {}
template <std::size_t N>
void serve_background_design(runtime::HeaveObserver<double, N>& f, long k, long latency, long& asked) {
  if (latency < 0 || !f.design_pending()) return;
  if (asked < 0) asked = k;
  if (k - asked < latency) return;
  f.run_pending_design();
  asked = -1;
}

// Every sample through `filter` (and the delayed outputs beside it), recorded.
template <class Filter>
void record(Filter& filter, const std::vector<double>& a, double rate, const RunOptions& o, FilterRun& r) {
  r.heave_m.resize(a.size());
  r.status.resize(a.size());
  r.omega_p_rad_s.resize(a.size());
  r.amplitude_m.resize(a.size());
  r.omega_c_rad_s.resize(a.size());
  using Delayed = runtime::DelayedHeave<double, 384, 2400>;  // up to 600 s at the 4 Hz analysis rate
  std::vector<std::unique_ptr<Delayed>> delayed;
  for (double d : o.delays_s) {
    runtime::DelayedOptions<double> options;
    options.delay_s = d;
    delayed.push_back(std::make_unique<Delayed>(options));
    r.delayed.push_back({d, "fir", std::vector<double>(a.size(), NAN), std::vector<unsigned>(a.size(), runtime::heave_settling)});
  }
  const std::vector<std::unique_ptr<Smoother>> smoothed = smoothers(filter, o.delays_s, rate);
  for (std::size_t i = 0; i < smoothed.size(); ++i)
    r.delayed.push_back({o.delays_s[i], "fixed_lag", std::vector<double>(a.size(), NAN), std::vector<unsigned>(a.size(), runtime::heave_settling)});
  auto keep = [&](DelayedRun& run, double delay_s, std::size_t k, const runtime::DelayedOutput<double>& late) {
    const long at = static_cast<long>(k) - std::lround(delay_s * rate);
    if (at < 0) return;
    run.heave_m[static_cast<std::size_t>(at)] = late.heave_m;
    run.status[static_cast<std::size_t>(at)] = late.status;
  };
  const long latency = o.design_latency_s >= 0.0 ? std::lround(o.design_latency_s * rate) : -1;
  long asked = -1;  // the sample at which the waiting background re-design was asked for
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto out = filter.step(a[k]);
    serve_background_design(filter, static_cast<long>(k), latency, asked);
    for (std::size_t i = 0; i < delayed.size(); ++i) keep(r.delayed[i], delayed[i]->delay_s(), k, delayed[i]->step(filter, out));
    for (std::size_t i = 0; i < smoothed.size(); ++i)
      keep(r.delayed[delayed.size() + i], smoothed[i]->delay_s(), k, smoothed[i]->step(out));
    r.heave_m[k] = out.heave_m;
    r.status[k] = out.status;
    r.omega_p_rad_s[k] = static_cast<float>(filter.omega_p_rad_s());
    r.amplitude_m[k] = static_cast<float>(filter.amplitude_m());
    r.omega_c_rad_s[k] = static_cast<float>(cutoff_of(filter));
  }
  r.rejected_samples = filter.rejected_samples();
  r.bias_steps_detected = filter.bias_steps_detected();
  r.last_bias_step_m_s2 = double(filter.last_bias_step_m_s2());
  r.sea_changes_followed = filter.sea_state_estimator().changes_followed();
}

template <class Options>
void shorter_window_proportions(Options& ao, std::size_t N) {
  // Shorter windows (for short records) keep the default's proportions: 16 spectra per
  // window, averaging and smoothing time constants scaled with the window.
  ao.sea.update_every = N / 16;
  ao.sea.spectrum_time_constant_s *= double(N) / 2048.0;
  ao.sea.estimate_time_constant_s *= double(N) / 2048.0;
}

template <std::size_t N>
FilterRun run_one(const runtime::DesignTableView& table, const std::vector<double>& a, double rate, const RunOptions& o,
                  Family family, bool spectral, bool higher_order) {
  runtime::AdaptiveOptions<double> ao;
  ao.spectral = spectral;
  ao.sample_rate_hz = rate;
  ao.gravity_m_s2 = o.gravity_m_s2;
  ao.family = higher_order ? runtime::FilterFamily::higher_order : codegen::runtime_family(family);
  ao.sigma2 = o.sigma2_m2_s3;
  ao.adapt = o.adaptive;
  ao.sea.default_omega_p_rad_s = o.nominal_omega_p_rad_s;
  ao.sea.default_amplitude_m = o.nominal_amplitude_m;
  shorter_window_proportions(ao, N);
  ao.settling_cycles = o.settling_cycles;
  ao.transients.enabled = ao.bias_steps.enabled = o.transient_correction;
  ao.power_on_estimate = o.power_on_estimate;
  if (!o.power_on_hold) ao.power_on_hold_max_s = ao.power_on_max_s;
  ao.small_steps.enabled = o.transient_correction && o.small_step_watch;
  ao.sea_retune_map = o.sea_retune_map;
  if (!o.jump_retune) ao.jump_retune_agreement = 0.0;
  ao.power_on_bank = o.power_on_bank;
  ao.small_steps.bias_walk_m2_s5 = std::max(o.bias_walk_m2_s5, ao.small_steps.bias_walk_m2_s5);  // the sensor's walk, as the observer's
  if (!o.follow_sea_changes) ao.sea.recent_fraction = 0.0;
  auto filter = std::make_unique<runtime::AdaptiveHeaveFilter<double, N>>(table, ao);
  FilterRun r;
  r.family = family;
  r.spectral = spectral;
  r.higher_order = higher_order;
  record(*filter, a, rate, o, r);
  return r;
}

template <std::size_t N>
FilterRun run_observer(const std::vector<double>& a, double rate, const RunOptions& o) {
  runtime::ObserverOptions<double> ao;
  ao.sample_rate_hz = rate;
  ao.gravity_m_s2 = o.gravity_m_s2;
  ao.sigma2 = o.sigma2_m2_s3;
  ao.bias_walk_m2_s5 = o.bias_walk_m2_s5;
  ao.default_omega_p_rad_s = o.nominal_omega_p_rad_s;
  ao.default_amplitude_m = o.nominal_amplitude_m;
  ao.adapt = o.adaptive;  // fixed: the default sea's model throughout, as the families keep theirs
  shorter_window_proportions(ao, N);
  ao.bias_steps.enabled = o.transient_correction;
  if (!o.power_on_bank) ao.power_on_model_spread = 0.0;
  ao.background_design = o.design_latency_s >= 0.0;
  if (!o.follow_sea_changes) ao.sea.recent_fraction = 0.0;
  auto filter = std::make_unique<runtime::HeaveObserver<double, N>>(ao);
  FilterRun r;
  r.observer = true;
  record(*filter, a, rate, o, r);
  return r;
}

// Mean square of estimate[k] − reference[k − lag] over [begin, end), lag in samples.
double lagged_mse(const std::vector<double>& est, const std::vector<double>& ref, double ref_mean, std::size_t begin,
                  std::size_t end, long lag) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = begin; k < end; ++k) {
    const long j = static_cast<long>(k) - lag;
    if (j < 0 || j >= static_cast<long>(ref.size())) continue;
    const double e = est[k] - (ref[static_cast<std::size_t>(j)] - ref_mean);
    sum += e * e;
    ++n;
  }
  return n ? sum / n : INFINITY;
}

// The delay minimizing the lagged error within ±2 s: a coarse search at 20 Hz, then every
// sample around the best, then a parabola through the three best.
double best_lag_s(const std::vector<double>& est, const std::vector<double>& ref, double ref_mean, std::size_t begin,
                  std::size_t end, double rate) {
  const long range = static_cast<long>(2.0 * rate), stride = std::max(1L, static_cast<long>(rate / 20.0));
  long best = 0;
  double best_mse = INFINITY;
  auto visit = [&](long lag) {
    const double m = lagged_mse(est, ref, ref_mean, begin, end, lag);
    if (m < best_mse) best_mse = m, best = lag;
  };
  for (long lag = -range; lag <= range; lag += stride) visit(lag);
  const long coarse = best;
  for (long lag = coarse - stride; lag <= coarse + stride; ++lag) visit(lag);
  const double lo = lagged_mse(est, ref, ref_mean, begin, end, best - 1), hi = lagged_mse(est, ref, ref_mean, begin, end, best + 1);
  const double curvature = lo - 2.0 * best_mse + hi;
  const double offset = curvature > 0.0 ? std::clamp(0.5 * (lo - hi) / curvature, -0.5, 0.5) : 0.0;
  return (static_cast<double>(best) + offset) / rate;
}

}  // namespace

std::vector<FilterRun> run_filters(const runtime::DesignTableView& table, const std::vector<double>& a, double rate,
                                   const RunOptions& o) {
  if (const std::string e = o.validate(); !e.empty()) throw std::invalid_argument(e);
  std::vector<FilterRun> runs;
  if (o.higher_order && !table.higher_order) throw std::invalid_argument("filters: higher-order needs its table (sweep-higher-order)");
  auto run = [&](Family f, bool spectral, bool higher) {
    switch (o.estimator_window) {
      case 256: runs.push_back(run_one<256>(table, a, rate, o, f, spectral, higher)); break;
      case 512: runs.push_back(run_one<512>(table, a, rate, o, f, spectral, higher)); break;
      case 1024: runs.push_back(run_one<1024>(table, a, rate, o, f, spectral, higher)); break;
      default: runs.push_back(run_one<2048>(table, a, rate, o, f, spectral, higher)); break;
    }
  };
  for (Family f : o.families) run(f, false, false);
  for (Family f : o.spectral_families) run(f, true, false);
  if (o.higher_order) run(Family::pole_zero, false, true);
  if (o.observer) switch (o.estimator_window) {
      case 256: runs.push_back(run_observer<256>(a, rate, o)); break;
      case 512: runs.push_back(run_observer<512>(a, rate, o)); break;
      case 1024: runs.push_back(run_observer<1024>(a, rate, o)); break;
      default: runs.push_back(run_observer<2048>(a, rate, o)); break;
    }
  return runs;
}

ReferenceStats reference_stats(const std::vector<double>& ref, std::size_t begin, std::size_t end) {
  ReferenceStats r;
  double square = 0.0;
  for (std::size_t k = begin; k < end; ++k) r.mean += ref[k];
  r.mean /= static_cast<double>(end - begin);
  for (std::size_t k = begin; k < end; ++k) square += (ref[k] - r.mean) * (ref[k] - r.mean);
  r.amplitude_m = std::sqrt(2.0 * square / static_cast<double>(end - begin));
  return r;
}

ErrorStats error_stats(const std::vector<double>& est, const std::vector<double>& ref, std::size_t begin, std::size_t end,
                       double ref_mean, double tolerance) {
  ErrorStats s;
  double sum = 0.0;
  std::size_t within = 0;
  for (std::size_t k = begin; k < end; ++k) {
    const double e = std::fabs(est[k] - (ref[k] - ref_mean));
    sum += e * e;
    s.max_m = std::max(s.max_m, e);
    within += e <= tolerance;
  }
  s.rms_m = std::sqrt(sum / static_cast<double>(end - begin));
  s.within_share = static_cast<double>(within) / static_cast<double>(end - begin);
  return s;
}

DelayedScore score_delayed(const DelayedRun& run, const std::vector<double>& ref, double rate, bool remove_reference_mean) {
  DelayedScore s;
  s.delay_s = run.delay_s;
  std::size_t end = std::min(run.heave_m.size(), ref.size());
  while (end > 0 && std::isnan(run.heave_m[end - 1])) --end;  // the last D: not produced yet
  std::size_t begin = end;
  while (begin > 0 && !(run.status[begin - 1] & runtime::heave_settling)) --begin;
  if (begin >= end) return s;
  s.settled = true;
  s.settling_time_s = static_cast<double>(begin) / rate;
  s.scored_s = static_cast<double>(end - begin) / rate;
  const ReferenceStats reference = reference_stats(ref, begin, end);
  s.spec_tolerance_m = std::max(0.02, 0.02 * reference.amplitude_m);
  const ErrorStats e = error_stats(run.heave_m, ref, begin, end, remove_reference_mean ? reference.mean : 0.0, s.spec_tolerance_m);
  s.rms_m = e.rms_m, s.max_m = e.max_m, s.within_spec_share = e.within_share;
  return s;
}

Score score(const FilterRun& run, const std::vector<double>& ref, double rate, bool remove_reference_mean) {
  Score s;
  const std::size_t n = std::min(run.heave_m.size(), ref.size());
  if (n > 0) {
    double whole_mean = 0.0, whole_sum = 0.0;
    if (remove_reference_mean)
      for (std::size_t k = 0; k < n; ++k) whole_mean += ref[k] / static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double e = std::fabs(run.heave_m[k] - (ref[k] - whole_mean));
      whole_sum += e * e;
      s.max_from_start_m = std::max(s.max_from_start_m, e);
    }
    s.rms_from_start_m = std::sqrt(whole_sum / static_cast<double>(n));
  }
  std::size_t begin = n;
  while (begin > 0 && !(run.status[begin - 1] & runtime::heave_settling)) --begin;
  if (begin >= n) return s;  // never settled
  s.settled = true;
  s.settling_time_s = static_cast<double>(begin) / rate;
  s.scored_s = static_cast<double>(n - begin) / rate;
  const ReferenceStats reference = reference_stats(ref, begin, n);
  const double ref_mean = remove_reference_mean ? reference.mean : 0.0;
  s.spec_tolerance_m = std::max(0.05, 0.05 * reference.amplitude_m);
  const ErrorStats e = error_stats(run.heave_m, ref, begin, n, ref_mean, s.spec_tolerance_m);
  s.rms_m = e.rms_m, s.max_m = e.max_m, s.within_spec_share = e.within_share;
  double wp = 0.0, ap = 0.0, wc = 0.0;
  for (std::size_t k = begin; k < n; ++k) {
    wp += run.omega_p_rad_s[k];
    ap += run.amplitude_m[k];
    wc += run.omega_c_rad_s[k];
    s.status_seen |= run.status[k];
  }
  const double count = static_cast<double>(n - begin);
  s.omega_p_mean_rad_s = wp / count;
  s.amplitude_mean_m = ap / count;
  s.omega_c_mean_rad_s = wc / count;
  s.best_lag_s = best_lag_s(run.heave_m, ref, ref_mean, begin, n, rate);
  return s;
}

}  // namespace heavekit::sim
