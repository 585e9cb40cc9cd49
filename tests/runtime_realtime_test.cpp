// Real-time guarantees of the runtime, in a translation unit built with -fno-exceptions
// -fno-rtti (tests/CMakeLists.txt): it includes the runtime headers and the generated
// tables, replaces the global allocation functions with counting ones, and requires zero
// heap allocations in coefficient computation, table interpolation, the sea-state
// estimator (FFTs included), the adaptive filter (with rejected, stuck and spiking samples,
// gaps and coasting), the observer (its spectrum fits, Riccati solves, bias-step replays and
// time-varying gain included), its delayed output (its re-designs included) and every per-sample step (Drake's LimitMalloc idea). No test
// framework: frameworks allocate.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "../tables/heave_higher_order.hpp"
#include "../tables/heave_tables.hpp"
#include "heavekit/runtime/design_table.h"
#include "heavekit/runtime/adaptive_heave_filter.h"
#include "heavekit/runtime/delayed_heave.h"
#include "heavekit/runtime/fixed_lag_smoother.h"
#include "heavekit/runtime/heave_observer.h"
#include "heavekit/runtime/sea_state_estimator.h"

namespace {
bool counting = false;
long allocations = 0;
}  // namespace

void* operator new(std::size_t size) {
  if (counting) ++allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  std::abort();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

template <class T>
bool run_one(const char* name) {
  using namespace heavekit;
  namespace ht = heavekit::tables;
  counting = true;
  allocations = 0;
  const runtime::DesignTableView view = runtime::view_with_higher_order<ht::Table, ht::higher_order::Table>();
  runtime::DiscreteHeaveFilter<T> filter;
  runtime::SeaStateOptions<T> sea_options;
  static runtime::SeaStateEstimator<T> estimator;  // ~57 kB of fixed storage: static, not on the stack
  estimator = runtime::SeaStateEstimator<T>(sea_options);
  static runtime::AdaptiveHeaveFilter<T> adaptive(view, runtime::AdaptiveOptions<T>{});
  adaptive = runtime::AdaptiveHeaveFilter<T>(view, runtime::AdaptiveOptions<T>{});
  runtime::AdaptiveOptions<T> higher_options;
  higher_options.family = runtime::FilterFamily::higher_order;
  static runtime::AdaptiveHeaveFilter<T> adaptive_higher(view, higher_options);
  adaptive_higher = runtime::AdaptiveHeaveFilter<T>(view, higher_options);
  runtime::DelayedOptions<T> delayed_options;
  delayed_options.delay_s = T(30);
  static runtime::DelayedHeave<T, 384, 128> delayed(delayed_options);  // D = 30 s: 128 slots at 4 Hz
  delayed = runtime::DelayedHeave<T, 384, 128>(delayed_options);
  std::size_t delayed_valid = 0;
  static runtime::HeaveObserver<T> observer{runtime::ObserverOptions<T>{}};
  observer = runtime::HeaveObserver<T>(runtime::ObserverOptions<T>{});
  static runtime::FixedLagSmoother<T, 512> smoother(T(5), T(100));  // the observer's delayed heave, D = 5 s
  smoother = runtime::FixedLagSmoother<T, 512>(T(5), T(100));
  observer.attach(smoother);
  std::size_t smoothed_valid = 0;
  runtime::ObserverOptions<T> background_options;
  background_options.background_design = true;
  static runtime::HeaveObserver<T> background{background_options};  // its worker run after each sample, under the counter too
  background = runtime::HeaveObserver<T>(background_options);
  runtime::FilterCoefficients<T> ch = runtime::make_coefficients(runtime::FilterDesign<T>{}, T(0.01), T(0.63));
  runtime::DiscreteHeaveFilter<T> filter_higher;
  runtime::FilterCoefficients<T> c = runtime::make_coefficients(runtime::FilterDesign<T>{}, T(0.01), T(0.63));
  T worst = T(0);
  bool finite = true;
  runtime::FilterDesign<T> last_higher;
  for (int k = 0; k < 200000; ++k) {
    if (k % 1000 == 0) {  // re-design every 10 s, as the adaptive loop does
      const T wp = T(0.5) + T(0.3) * T(std::sin(k * 1e-5));
      const auto looked_up = runtime::lookup_design(view, runtime::FilterFamily::pole_zero, wp, T(2.0), T(1e-4));
      c = runtime::make_coefficients(looked_up.design, T(0.01), wp);
      if (!c.valid) finite = false;
      const auto higher_design = runtime::lookup_design(view, runtime::FilterFamily::higher_order, wp, T(2.0), T(1e-4));
      const auto next = runtime::make_coefficients(higher_design.design, T(0.01), wp);
      if (!next.valid) finite = false;
      filter_higher.retune(last_higher, higher_design.design, next, wp);
      last_higher = higher_design.design;
      ch = next;
    }
    // A bias step of 1 m/s² at 1525 s: the detector and the transient correction's
    // episode run under the counter too (a power-on episode runs from the first sample).
    const T u = T(-2.0 * 0.4 * std::sin(0.63 * k * 0.01)) + (k >= 152500 ? T(1) : T(0));
    estimator.add(u);
    // Every path of the sample screen and of coasting: a bad sample now and then, a 3 s
    // gap, a stuck sensor for 2.5 s, a spike.
    T a_z = (k % 5000 == 17 || (k >= 50000 && k < 50300)) ? T(NAN) : u + T(9.80665);
    if (k >= 80000 && k < 80250) a_z = T(9.9);
    if (k == 120000) a_z += T(20);
    const auto adapted = adaptive.step(a_z);
    finite = finite && std::isfinite(adapted.heave_m);
    const auto late = delayed.step(adaptive, adapted);
    finite = finite && std::isfinite(late.heave_m);
    delayed_valid += !(late.status & runtime::heave_settling);
    const auto observed = observer.step(a_z);
    finite = finite && std::isfinite(observed.heave_m) && std::isfinite(observed.heave_rate_m_s);
    finite = finite && std::isfinite(background.step(a_z).heave_m);
    background.run_pending_design();
    const auto smoothed = smoother.step(observed);
    finite = finite && std::isfinite(smoothed.heave_m);
    smoothed_valid += !(smoothed.status & runtime::heave_settling);
    const auto adapted_higher = adaptive_higher.step(a_z);
    finite = finite && std::isfinite(adapted_higher.heave_m) && !(adapted_higher.status & runtime::heave_design_refused);
    finite = finite && std::isfinite(filter_higher.step(ch, u).heave_m);
    const auto out = filter.step(c, u);
    worst = std::fmax(worst, std::fabs(out.heave_m));
    finite = finite && std::isfinite(out.heave_m);
  }
  counting = false;
  finite = finite && std::isfinite(estimator.omega_p_rad_s()) && std::isfinite(estimator.amplitude_m());
  // At least the step (the stuck sensor's first 200 samples, not yet known to be stuck,
  // are a jump as well).
  const bool detected = adaptive.bias_steps_detected() >= 1 && adaptive_higher.bias_steps_detected() >= 1 &&
                        observer.bias_steps_detected() >= 1 && observer.fits() >= 10 && background.fits() >= 10;
  // The delayed output designed and running for most of the record: valid once the
  // estimator's window is full (about 9 of the record's 33 minutes).
  // The observer's smoother only where the observer's model is firm: on this record of one
  // line and a fault every 50 s, for 10 450 samples (measured); it is scored in smoother_test.
  const bool delayed_ran = delayed.taps() > 0 && delayed_valid > 140000 && smoothed_valid > 5000;
  const bool ok = allocations == 0 && finite && filter.finite() && worst < T(100) && detected && delayed_ran;
  std::printf("%s: %s (%ld heap allocations, output bounded by %g m, bias steps detected %zu and %zu, delayed output "
              "valid for %zu samples with %zu taps, observer: %zu fits, %zu steps, its smoother valid for %zu samples)\n", name,
              ok ? "passed" : "FAILED", allocations, double(worst), adaptive.bias_steps_detected(), adaptive_higher.bias_steps_detected(),
              delayed_valid, delayed.taps(), observer.fits(), observer.bias_steps_detected(), smoothed_valid);
  return ok;
}

int main() {
  const int failed = (run_one<double>("double") ? 0 : 1) + (run_one<float>("float") ? 0 : 1);
  std::printf("%d passed, %d failed\n", 2 - failed, failed);
  return failed == 0 ? 0 : 1;
}
