// Per-sample cost of the runtime's discretized heave filter at 100 Hz.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "heavekit/runtime/discrete_filter.h"
#include "heavekit/runtime/sea_state_estimator.h"

namespace {
using namespace heavekit::runtime;

// A precomputed wave (no libm call inside the timed loop). Not an alternating ±u: the
// filters' states decay towards denormals on it, and the timings with them (2-3×).
const std::vector<double>& wave_input() {
  static const std::vector<double> input = [] {
    std::vector<double> v(1 << 16);
    // 65 periods in the 2^16 samples (0.623 rad/s): the input repeats without a jump, which
    // the bias-step detector would rightly take for one.
    const double omega = 2.0 * M_PI * 65.0 / (double(v.size()) * 0.01);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = -1.2 * std::sin(omega * 0.01 * double(k));
    return v;
  }();
  return input;
}

// A sea, for the observer: it fits a model to the spectrum and refuses a line, so on
// wave_input() it stays at its defaults and re-fits at every estimate (99 fits an hour
// against 9-22 on JONSWAP seas, measured). JONSWAP Hs 4 m, Tp 11 s, γ 3.3, as heave
// acceleration, by components on the record's own frequency grid (so it repeats without a
// jump), with white noise of 0.01 m/s² a sample (σn² 1e-6) that repeats with it.
const std::vector<double>& sea_input() {
  static const std::vector<double> input = [] {
    const std::size_t n = std::size_t(1) << 17;  // 1310.72 s at 100 Hz
    const double dt = 0.01, d_omega = 2.0 * M_PI / (double(n) * dt), omega_p = 2.0 * M_PI / 11.0;
    std::vector<double> omega, power, phase;  // power: the shape's S(ω) Δω
    std::mt19937 random(7);
    std::uniform_real_distribution<double> uniform(0.0, 2.0 * M_PI);
    double m0 = 0.0;
    for (std::size_t k = std::size_t(0.35 / d_omega); double(k) * d_omega < 2.5; ++k) {
      const double w = double(k) * d_omega, sigma = w <= omega_p ? 0.07 : 0.09;
      const double shape = std::pow(w, -5.0) * std::exp(-1.25 * std::pow(omega_p / w, 4.0)) *
                           std::pow(3.3, std::exp(-(w - omega_p) * (w - omega_p) / (2.0 * sigma * sigma * omega_p * omega_p)));
      omega.push_back(w), power.push_back(shape * d_omega), phase.push_back(uniform(random));
      m0 += shape * d_omega;
    }
    const double hs_m = 4.0, scale = (hs_m / 4.0) * (hs_m / 4.0) / m0;  // m0 = (Hs/4)²
    std::vector<double> v(n);
    std::normal_distribution<double> noise(0.0, 0.01);
    for (std::size_t j = 0; j < n; ++j) v[j] = noise(random);
    for (std::size_t i = 0; i < omega.size(); ++i) {
      const double a = std::sqrt(2.0 * power[i] * scale) * omega[i] * omega[i];
      for (std::size_t j = 0; j < n; ++j) v[j] -= a * std::cos(omega[i] * dt * double(j) + phase[i]);
    }
    return v;
  }();
  return input;
}

template <class T>
void BM_DiscreteHeaveFilterStep(benchmark::State& state) {
  FilterDesign<T> d;
  d.family = FilterFamily::pole_zero;
  d.omega_c_rad_s = T(0.1);
  d.gain = T(0.86);
  d.zero_rad_s = T(-0.33);
  d.pole_rad_s = T(-0.025);
  const FilterCoefficients<T> c = make_coefficients(d, T(0.01), T(0.63));
  DiscreteHeaveFilter<T> f;
  const auto& input = wave_input();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(f.step(c, T(input[k++ & 0xffff])));
}
BENCHMARK_TEMPLATE(BM_DiscreteHeaveFilterStep, double);
BENCHMARK_TEMPLATE(BM_DiscreteHeaveFilterStep, float);

// The higher-order family (order 8: two more sections than pole-zero's first order);
// the ratio to BM_DiscreteHeaveFilterStep is its runtime cost (docs/limit.md).
template <class T>
void BM_HigherOrderFilterStep(benchmark::State& state) {
  FilterDesign<T> d;
  d.family = FilterFamily::higher_order;
  d.pole_pairs = 4;
  const T w[4] = {T(0.03), T(0.1), T(0.21), T(0.3)}, z[4] = {T(1), T(0.6), T(0.3), T(0.1)};
  for (int k = 0; k < 4; ++k) d.pole_omega_rad_s[k] = w[k], d.pole_zeta[k] = z[k];
  d.zero_c_rad_s[0] = T(0.08), d.zero_d_rad2_s2[0] = T(0.12);
  d.zero_c_rad_s[1] = T(0.2), d.zero_d_rad2_s2[1] = T(0.01);
  d.omega_c_rad_s = T(0.1);
  const FilterCoefficients<T> c = make_coefficients(d, T(0.01), T(0.63));
  DiscreteHeaveFilter<T> f;
  const auto& input = wave_input();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(f.step(c, T(input[k++ & 0xffff])));
}
BENCHMARK_TEMPLATE(BM_HigherOrderFilterStep, double);
BENCHMARK_TEMPLATE(BM_HigherOrderFilterStep, float);

void BM_MakeCoefficients(benchmark::State& state) {
  FilterDesign<double> d;
  d.family = FilterFamily::pole_zero;
  d.gain = 0.86;
  d.zero_rad_s = -0.33;
  d.pole_rad_s = -0.025;
  double wp = 0.63;
  for (auto _ : state) {
    wp += 1e-9;
    benchmark::DoNotOptimize(make_coefficients(d, 0.01, wp));
  }
}
BENCHMARK(BM_MakeCoefficients);
}  // namespace

namespace {
// The sea-state estimator's per-sample cost at 100 Hz, amortized over its FFTs (one
// 2048-point FFT every 64 decimated samples, i.e. every 1600 input samples).
void BM_SeaStateEstimatorAdd(benchmark::State& state) {
  static heavekit::runtime::SeaStateEstimator<double> estimator;
  const auto& input = wave_input();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(estimator.add(input[k++ & 0xffff]));
}
BENCHMARK(BM_SeaStateEstimatorAdd)->Iterations(3200000);
}  // namespace

#include "../tables/heave_higher_order.hpp"
#include "../tables/heave_tables.hpp"
#include "heavekit/runtime/adaptive_heave_filter.h"

namespace {
// The whole adaptive filter per sample at 100 Hz (estimator, re-design on each estimate,
// filter), amortized over its FFTs; compare with BM_DiscreteHeaveFilterStep<double>.
void BM_AdaptiveHeaveFilterStep(benchmark::State& state) {
  using namespace heavekit::runtime;
  static AdaptiveHeaveFilter<double> filter(view_of<heavekit::tables::Table>(), AdaptiveOptions<double>{});
  const auto& input = wave_input();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(filter.step(9.80665 + input[k++ & 0xffff]));
}
BENCHMARK(BM_AdaptiveHeaveFilterStep)->Iterations(3200000);
}  // namespace

namespace {
// One design of the families' small-step watch (small_step_watch.h): the JONSWAP model at
// (ωp, Ap) sampled, its Riccati solve and its step signature (1600 filter steps), all in
// double; it runs on the sample that brings a sea state moved by 10 %.
void BM_SmallStepWatchDesign(benchmark::State& state) {
  using namespace heavekit::runtime;
  SmallStepWatch<double> watch;
  watch.configure(SmallStepWatchOptions{}, 100.0, 1e-6);
  for (auto _ : state) {
    watch.stop();
    benchmark::DoNotOptimize(watch.follow(0.57, 1.4, 0.0));
  }
}
BENCHMARK(BM_SmallStepWatchDesign)->Unit(benchmark::kMicrosecond);
}  // namespace

namespace {
// One re-design's state map for the sea (retune_map.h): pole-zero's start-up designs on a
// 20-s swell (0), the higher order's (1), in T; a re-design runs it once.
template <class T>
void BM_SeaRetuneMap(benchmark::State& state) {
  using namespace heavekit::runtime;
  static const DesignTableView view = view_with_higher_order<heavekit::tables::Table, heavekit::tables::higher_order::Table>();
  const FilterFamily family = state.range(0) ? FilterFamily::higher_order : FilterFamily::pole_zero;
  const FilterDesign<T> from = lookup_design(view, family, T(0.331), T(0.31), T(1e-6)).design;
  const FilterDesign<T> to = lookup_design(view, family, T(0.310), T(0.65), T(1e-6)).design;
  T amplitude = T(0.65);
  for (auto _ : state) {
    amplitude += T(1e-6);
    benchmark::DoNotOptimize(sea_retune_map(from, to, T(0.310), amplitude, T(0.05)));
  }
}
BENCHMARK_TEMPLATE(BM_SeaRetuneMap, double)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_SeaRetuneMap, float)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The map's predicted transient (retune_map.h), as each re-design asks it of the higher order:
// the first minute's block on those designs (0), and ten blocks on the 22-s swell's fragile
// re-design at σn² 1e-4 (1: its longest case, a 600-s warm-up's worth).
template <class T>
void BM_RetuneTransient(benchmark::State& state) {
  using namespace heavekit::runtime;
  static const DesignTableView view = view_with_higher_order<heavekit::tables::Table, heavekit::tables::higher_order::Table>();
  const bool fragile = state.range(0) != 0;
  const T s2 = fragile ? T(1e-4) : T(1e-6), wp1 = fragile ? T(0.364) : T(0.331), ap1 = fragile ? T(0.64) : T(0.31);
  const T wp2 = fragile ? T(0.362) : T(0.310), ap2 = fragile ? T(1.0) : T(0.65);
  const FilterDesign<T> from = lookup_design(view, FilterFamily::higher_order, wp1, ap1, s2).design;
  const FilterDesign<T> to = lookup_design(view, FilterFamily::higher_order, wp2, ap2, s2).design;
  const RetuneMap map = sea_retune_map(from, to, wp2, ap2, T(0.05));
  double rms[10];
  for (auto _ : state) {
    benchmark::DoNotOptimize(retune_transient_rms(map, to, wp2, T(60), fragile ? 0.0 : 1e9, rms));
    benchmark::DoNotOptimize(rms[0]);
  }
}
BENCHMARK_TEMPLATE(BM_RetuneTransient, double)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_RetuneTransient, float)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
}  // namespace

namespace {
// The same with the higher-order family (its table attached), on the same input.
void BM_AdaptiveHigherOrderStep(benchmark::State& state) {
  using namespace heavekit::runtime;
  static const DesignTableView view = view_with_higher_order<heavekit::tables::Table, heavekit::tables::higher_order::Table>();
  AdaptiveOptions<double> options;
  options.family = FilterFamily::higher_order;
  static AdaptiveHeaveFilter<double> filter(view, options);
  const auto& input = wave_input();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(filter.step(9.80665 + input[k++ & 0xffff]));
}
BENCHMARK(BM_AdaptiveHigherOrderStep)->Iterations(3200000);
}  // namespace

namespace {
// The adaptive pole-zero filter while a transient correction runs (its four basis filters
// and the 10 Hz fit): a power-on every 300 s, so that one is always in progress.
void BM_AdaptiveHeaveFilterCorrecting(benchmark::State& state) {
  using namespace heavekit::runtime;
  static AdaptiveHeaveFilter<double> filter(view_of<heavekit::tables::Table>(), AdaptiveOptions<double>{});
  const auto& input = wave_input();
  std::size_t k = 0;
  for (auto _ : state) {
    if (k % 30000 == 0) filter.reset();
    benchmark::DoNotOptimize(filter.step(9.80665 + input[k++ & 0xffff]));
  }
}
BENCHMARK(BM_AdaptiveHeaveFilterCorrecting)->Iterations(3000000);
}  // namespace

#include "heavekit/runtime/delayed_heave.h"

namespace {
// The adaptive pole-zero filter with a delayed output at D = 30 s beside it, amortized over
// the smoother's re-designs (one per sea-state estimate); subtract BM_AdaptiveHeaveFilterStep
// for the delayed output's own cost. T: float and double.
template <class T>
void BM_AdaptiveWithDelayed(benchmark::State& state) {
  using namespace heavekit::runtime;
  static AdaptiveHeaveFilter<T> filter(view_of<heavekit::tables::Table>(), AdaptiveOptions<T>{});
  static DelayedHeave<T, 384, 128> delayed;
  const auto& input = wave_input();
  std::size_t k = 0;
  for (auto _ : state) {
    const AdaptiveOutput<T> now = filter.step(T(9.80665 + input[k++ & 0xffff]));
    benchmark::DoNotOptimize(delayed.step(filter, now));
  }
}
BENCHMARK_TEMPLATE(BM_AdaptiveWithDelayed, double)->Iterations(3200000);
BENCHMARK_TEMPLATE(BM_AdaptiveWithDelayed, float)->Iterations(3200000);
}  // namespace

#include "heavekit/runtime/heave_observer.h"

namespace {
// The observer per sample at 100 Hz, amortized over 9 hours of a sea (sea_input): its estimator, its
// spectrum fits and Riccati solves (every 128 s once settled), the time-varying gain from
// power-on; compare with BM_DiscreteHeaveFilterStep<double>, and see BM_ObserverRedesign.
template <class T>
void BM_ObserverStep(benchmark::State& state) {
  using namespace heavekit::runtime;
  static HeaveObserver<T> observer{[] {
    ObserverOptions<T> o;
    o.sigma2 = T(1e-6);  // sea_input()'s noise
    return o;
  }()};
  const auto& input = sea_input();
  const std::size_t mask = input.size() - 1;
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(observer.step(T(9.80665 + input[k++ & mask])));
}
BENCHMARK_TEMPLATE(BM_ObserverStep, double)->Iterations(3200000);
BENCHMARK_TEMPLATE(BM_ObserverStep, float)->Iterations(3200000);

// One re-design alone: the fit from the cold start (40 evaluations) and the Riccati solve.
void BM_ObserverRedesign(benchmark::State& state) {
  using namespace heavekit::runtime;
  const SeaModel shape = jonswap_shape(3.3);
  SpectrumNodes<64> nodes;
  nodes.low_rad_s = 0.2, nodes.high_rad_s = 4.0;
  nodes.count = 64;
  for (std::size_t i = 0; i < 64; ++i) {
    const double w = 0.2 * std::pow(20.0, (double(i) + 0.5) / 64.0);
    nodes.omega[i] = w, nodes.weight[i] = w * std::log(20.0) / 64.0, nodes.target[i] = shape.power(w / 0.7);
  }
  SeaModelFitter<64> fitter;
  ObserverDesignOptions o;
  o.sigma2 = 1e-6;
  for (auto _ : state) {
    const SeaModelFitResult r = fitter.fit(nodes, start_around_peak(0.7, 3.0), SeaModelFitOptions{});
    benchmark::DoNotOptimize(design_observer(r.model, o));
  }
}
BENCHMARK(BM_ObserverRedesign);
}  // namespace
