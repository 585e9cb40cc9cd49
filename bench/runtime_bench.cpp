// Per-sample cost of the runtime's discretized heave filter at 100 Hz.
#include <benchmark/benchmark.h>

#include <cmath>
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
// The observer per sample at 100 Hz, amortized over 9 hours of input: its estimator, its
// spectrum fits and Riccati solves (every 128 s once settled), the time-varying gain from
// power-on; compare with BM_DiscreteHeaveFilterStep<double>, and see BM_ObserverRedesign.
template <class T>
void BM_ObserverStep(benchmark::State& state) {
  using namespace heavekit::runtime;
  static HeaveObserver<T> observer{ObserverOptions<T>{}};
  const auto& input = wave_input();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(observer.step(T(9.80665 + input[k++ & 0xffff])));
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
