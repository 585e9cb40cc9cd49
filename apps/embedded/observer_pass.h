/* The observer family (heave_observer.h) and its delayed heave (fixed_lag_smoother.h) for the
 * firmware's cost figures (observer_pass.cpp): C++ behind a C99 face, as cascade.h. */
#ifndef HEAVEKIT_OBSERVER_PASS_H
#define HEAVEKIT_OBSERVER_PASS_H
#include "heavekit_runtime.h"
#ifdef __cplusplus
extern "C" {
#endif
void observer_start(heavekit_real sample_rate_hz, heavekit_real sigma2_m2_s3);
/* a_z with gravity; the heave now, the heave delay_s ago (FIRMWARE_OBSERVER_DELAY_S, 5 s)
 * into *late, the status bits returned. */
unsigned observer_step(heavekit_real a_z_m_s2, heavekit_real* heave_m, heavekit_real* late_m);
/* The worker's side: runs a waiting re-design (the spectrum fits and the Riccati solve), 1 if
 * it ran one; the next observer_step takes it over. */
int observer_run_design(void);
unsigned long observer_fits(void); /* spectrum fits so far */
#ifdef __cplusplus
}
#endif
#endif
