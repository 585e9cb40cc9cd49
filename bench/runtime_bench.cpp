// Per-sample cost of the runtime's discretized heave filter at 100 Hz.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "heavekit/runtime/discrete_filter.h"
#include "heavekit/runtime/sea_state_estimator.h"

namespace {
using namespace heavekit::runtime;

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
  T u = T(0.1);
  for (auto _ : state) {
    u = -u;  // data dependence without a libm call in the loop
    benchmark::DoNotOptimize(f.step(c, u));
  }
}
BENCHMARK_TEMPLATE(BM_DiscreteHeaveFilterStep, double);
BENCHMARK_TEMPLATE(BM_DiscreteHeaveFilterStep, float);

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
// A precomputed input (no libm call inside the timed loop, like the bare cascade's).
const std::vector<double>& wave_input() {
  static const std::vector<double> input = [] {
    std::vector<double> v(1 << 16);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = -1.2 * std::sin(0.63 * 0.01 * double(k));
    return v;
  }();
  return input;
}

void BM_SeaStateEstimatorAdd(benchmark::State& state) {
  static heavekit::runtime::SeaStateEstimator<double> estimator;
  const auto& input = wave_input();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(estimator.add(input[k++ & 0xffff]));
}
BENCHMARK(BM_SeaStateEstimatorAdd)->Iterations(3200000);
}  // namespace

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
