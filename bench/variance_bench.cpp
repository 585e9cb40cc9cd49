// Cost of one noise-variance evaluation for a 5th-order heave filter (the pole-zero family),
// the inner loop of every optimization.
#include <benchmark/benchmark.h>

#include "filters/families.h"
#include "variance/phillips.h"
#include "variance/variance.h"

namespace {
using namespace heavekit;
const TransferFunction kPoleZero = transfer_function(PoleZeroFilter{0.08, 1.3, -0.02, -0.05});

void BM_PhillipsAnalyticOrder5(benchmark::State& state) {
  const auto& a = kPoleZero.denominator().coefficients();
  const auto& b = kPoleZero.numerator().coefficients();
  for (auto _ : state) {
    double value = 0.0;
    benchmark::DoNotOptimize(phillips_integral(a, b, value));
    benchmark::DoNotOptimize(value);
  }
}
BENCHMARK(BM_PhillipsAnalyticOrder5);

void BM_VarianceMethod(benchmark::State& state) {
  const auto method = static_cast<VarianceMethod>(state.range(0));
  state.SetLabel(to_string(method));
  for (auto _ : state) benchmark::DoNotOptimize(noise_variance(kPoleZero, 1.0, method).value);
}
BENCHMARK(BM_VarianceMethod)
    ->Arg(static_cast<int>(VarianceMethod::analytic))
    ->Arg(static_cast<int>(VarianceMethod::lyapunov))
    ->Arg(static_cast<int>(VarianceMethod::quadrature))
    ->Arg(static_cast<int>(VarianceMethod::ode));
}  // namespace

BENCHMARK_MAIN();
