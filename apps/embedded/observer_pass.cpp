// The observer family on the controller: HeaveObserver in heavekit_real (float on the M4F,
// its design and time-varying covariance in software double there) with its fixed-lag
// smoother at D = 5 s attached, for the firmware's instruction counts. Its re-designs run
// in the background (ObserverOptions::background_design): observer_step is what a sample
// interrupt runs, observer_run_design what the main loop runs between samples.
#include "observer_pass.h"

#include <new>
#include <type_traits>

#include "heavekit/runtime/fixed_lag_smoother.h"
#include "heavekit/runtime/heave_observer.h"

#ifndef FIRMWARE_OBSERVER_DELAY_S
#define FIRMWARE_OBSERVER_DELAY_S 5
#endif

namespace {
using namespace heavekit::runtime;
using Real = heavekit_real;
// One model at power-on, as the C interface keeps (HEAVEKIT_C_POWER_ON_MODELS): the bank would
// take 20.6 kB more RAM and two time-varying Kalman steps a sample until the first fit.
using Observer = HeaveObserver<Real, HEAVEKIT_C_FFT_SIZE, 2048, 1>;
using Smoother = FixedLagSmoother<Real, 512>;  // D ≤ 5.1 s at 100 Hz
// Built in place: a temporary of either would be most of a controller's stack.
static_assert(std::is_trivially_destructible_v<Observer> && std::is_trivially_destructible_v<Smoother>,
              "a second start builds over the first without destroying it");
alignas(Observer) unsigned char observer_bytes[sizeof(Observer)];
alignas(Smoother) unsigned char smoother_bytes[sizeof(Smoother)];
Observer* observer = nullptr;
Smoother* smoother = nullptr;
}  // namespace

extern "C" void observer_start(heavekit_real sample_rate_hz, heavekit_real sigma2_m2_s3) {
  ObserverOptions<Real> o;
  o.sample_rate_hz = sample_rate_hz;
  o.sigma2 = sigma2_m2_s3;
  o.background_design = true;
  o.sea.update_stages_per_sample = 1;  // the estimator's update spread over samples, as the C interface does
  observer = new (observer_bytes) Observer(o);
  smoother = new (smoother_bytes) Smoother(Real(FIRMWARE_OBSERVER_DELAY_S), sample_rate_hz);
  observer->attach(*smoother);
}

extern "C" unsigned observer_step(heavekit_real a_z_m_s2, heavekit_real* heave_m, heavekit_real* late_m) {
  const AdaptiveOutput<Real> now = observer->step(a_z_m_s2);
  const DelayedOutput<Real> late = smoother->step(now);
  *heave_m = now.heave_m;
  *late_m = late.heave_m;
  return now.status;
}

extern "C" int observer_run_design(void) { return observer && observer->run_pending_design() ? 1 : 0; }

extern "C" unsigned long observer_fits(void) { return observer ? static_cast<unsigned long>(observer->fits()) : 0ul; }
