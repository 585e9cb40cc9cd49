/* heavekit_runtime.h: the runtime's C99 interface, for firmware written in C.
 *
 * One heavekit_filter holds the adaptive heave filter (AdaptiveHeaveFilter), its sea-state
 * estimator and, when asked for, the delayed output (DelayedHeave). The caller owns its
 * storage: a fixed-size object with a compile-time size, placed where the caller likes
 * (static, stack, a linker section). Nothing allocates, nothing throws.
 *
 *   static heavekit_filter filter;
 *   heavekit_options o;
 *   heavekit_default_options(&o);
 *   o.sigma2_m2_s3 = 1e-6f;            (the IMU's noise density, Snn(w) = sigma2)
 *   o.delay_s = 30.0f;                 (0: no delayed output)
 *   if (heavekit_init(&filter, &o) != HEAVEKIT_OK) ...
 *   for (;;) { heavekit_output y = heavekit_step(&filter, a_z_m_s2); ... }
 *
 * The implementation (heavekit_runtime.cpp) is compiled by the user with the generated table
 * headers it is to carry; these macros must be the same for it and for every C file:
 *   HEAVEKIT_C_DOUBLE          heavekit_real is double (default float)
 *   HEAVEKIT_C_FFT_SIZE        the sea-state estimator's FFT length N (default 2048)
 *   HEAVEKIT_C_DELAY_SAMPLES   the delayed output's longest lag in estimator samples (default
 *                              256: 64 s at 100 Hz; 0 leaves the delayed output out)
 *   HEAVEKIT_C_POWER_ON_MODELS the power-on estimate's sea models, 1 or 3 (default 1: each is
 *                              10.3 kB and 0.33 M instructions a sample on an M4F while it
 *                              runs; 3 on a host or an M7 for long swells: power_on_bank.h)
 * heavekit_init checks that they match and returns HEAVEKIT_ERROR_BUILD_MISMATCH if not.
 *
 * Units are SI: accelerations in m/s^2 (earth frame, gravity included), heave in m, noise
 * density sigma2 in (m/s^2)^2 s with Snn(w) = sigma2 (two-sided, rad/s). */
#ifndef HEAVEKIT_RUNTIME_H
#define HEAVEKIT_RUNTIME_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#ifdef HEAVEKIT_C_DOUBLE
typedef double heavekit_real;
#define HEAVEKIT_C_REAL_BYTES 8
#else
typedef float heavekit_real;
#define HEAVEKIT_C_REAL_BYTES 4
#endif
#ifndef HEAVEKIT_C_FFT_SIZE
#define HEAVEKIT_C_FFT_SIZE 2048
#endif
#ifndef HEAVEKIT_C_DELAY_SAMPLES
#define HEAVEKIT_C_DELAY_SAMPLES 256
#endif
#ifndef HEAVEKIT_C_POWER_ON_MODELS
#define HEAVEKIT_C_POWER_ON_MODELS 1
#endif

/* An upper bound of the C++ objects' size in bytes, R the bytes of a real (static_assert-ed
 * by the implementation; a test holds it within 15 % of the size on the host): the filter
 * and its estimator, 6.5 N reals and some state; its power-on estimate, 10.3 kB in double
 * whatever R, per model; its small-step watch, 1.9 kB in double and 240 reals; the delayed output's
 * ring, kernels and design buffers, about 4000 reals, 6 kB of indices and (R + 1) bytes per
 * lag sample. */
#define HEAVEKIT_FILTER_BYTES                                                                  \
  (HEAVEKIT_C_REAL_BYTES * (7 * HEAVEKIT_C_FFT_SIZE + 1024) +                                 \
   (HEAVEKIT_C_DELAY_SAMPLES                                                                  \
        ? (HEAVEKIT_C_REAL_BYTES + 1) * HEAVEKIT_C_DELAY_SAMPLES + 4000 * HEAVEKIT_C_REAL_BYTES + 6400 \
        : 0) +                                                                                 \
   10304 * HEAVEKIT_C_POWER_ON_MODELS + 1920 + 240 * HEAVEKIT_C_REAL_BYTES + 512)

typedef struct heavekit_filter {
  union {
    unsigned char bytes[HEAVEKIT_FILTER_BYTES];
    double align_double;
    long long align_long_long;
    void* align_pointer;
  } storage;
} heavekit_filter;

typedef enum heavekit_family {
  HEAVEKIT_STANDARD = 0,
  HEAVEKIT_LEAD_LAG = 1,
  HEAVEKIT_ZERO_DISPLACEMENT = 2,
  HEAVEKIT_POLE_ZERO = 3,
  HEAVEKIT_HIGHER_ORDER = 4
} heavekit_family;

/* The adaptive filter's options that firmware sets; the rest keep the C++ defaults. */
typedef struct heavekit_options {
  heavekit_real sample_rate_hz;   /* 100 */
  heavekit_real gravity_m_s2;     /* 9.80665, subtracted before filtering */
  heavekit_real saturation_m_s2;  /* 50: |a_z - g| beyond this is rejected */
  heavekit_real sigma2_m2_s3;     /* 1e-4: the IMU's noise density, a table axis */
  heavekit_family family;         /* HEAVEKIT_POLE_ZERO */
  int spectral;                   /* 0: the family's (31) design; 1: its spectral variant */
  int transients;                 /* 1: power-on and bias-step corrections on */
  heavekit_real delay_s;          /* 0: no delayed output; else 1 s .. heavekit_max_delay_s() */
  /* The delayed output's kernel design, spread over steps: this many units of its work a
   * step (DelayedOptions::design_units_per_step). 1 (the default): no step holds more than
   * four spectrum bins over half the lags, or one Levinson row; 0: a whole design in one
   * step, as on a host. */
  unsigned delayed_design_units_per_step;
  /* The sea-state estimator's update (window, FFT, spectra, estimate), spread over samples:
   * this many of its stages a sample (SeaStateOptions::update_stages_per_sample; 13 stages
   * at N = 2048). 1 (the default): no sample holds more than one FFT pass; 0: all at once. */
  unsigned estimator_stages_per_sample;
  /* 1 (the default): the output from power-on blends from a Kalman estimate on the default
   * sea's model (power_on_estimate.h; 0.11 m over the first 300 s of the transients record
   * against 0.19 m without); it costs 0.33 M instructions a sample in software double on an
   * M4F for up to 120 s. 0: the transient correction alone. */
  int power_on_estimate;
  /* 1 (the default): after each full spectrum the estimator tests its newest half window for
   * a sea that changed within minutes, and follows it (SeaStateOptions::recent_fraction; a
   * second FFT every 32 s). 0: the full window's own test alone. */
  int follow_sea_changes;
  /* 0 (the default here; the C++ default is on): bias steps too small for the acceleration
   * alone (1 mg under Hs 4 m) are left to the drift monitor. 1: with the transient
   * corrections, they are found in the innovations of a Kalman filter on the estimated sea's
   * model (small_step_watch.h; the 1 mg step's peak 1.65 -> 0.66 m for pole-zero on the
   * transients record). Its filter is 13 states at 20 Hz, but its design, a Riccati solve in
   * software double, runs within the sample that brings a sea state moved by 10 %, and
   * needs more than the 24 kB of stack the filter families' firmware builds link (it
   * overflowed them, measured): turn it on where the stack and that sample's time allow. */
  int small_step_watch;
} heavekit_options;

typedef struct heavekit_output {
  heavekit_real heave_m;          /* now */
  heavekit_real heave_rate_m_s;
  unsigned status;                /* HEAVEKIT_STATUS_* bits */
  heavekit_real delayed_heave_m;  /* the heave at t - delay_s (0 without the delayed output) */
  unsigned delayed_status;        /* HEAVEKIT_STATUS_* bits of the delayed output */
} heavekit_output;

/* Status bits: heavekit::runtime::HeaveStatus (adaptive_heave_filter.h), same values. */
#define HEAVEKIT_STATUS_SETTLING (1u << 0)
#define HEAVEKIT_STATUS_CALM_SEA (1u << 1)
#define HEAVEKIT_STATUS_OUT_OF_TABLE (1u << 2)
#define HEAVEKIT_STATUS_SAMPLE_REJECTED (1u << 3)
#define HEAVEKIT_STATUS_GAP (1u << 4)
#define HEAVEKIT_STATUS_DESIGN_REFUSED (1u << 5)
#define HEAVEKIT_STATUS_SENSOR_STUCK (1u << 6)
#define HEAVEKIT_STATUS_SPIKE (1u << 7)
#define HEAVEKIT_STATUS_SATURATED (1u << 8)
#define HEAVEKIT_STATUS_RECOVERING (1u << 9)
#define HEAVEKIT_STATUS_DRIFT (1u << 10)
#define HEAVEKIT_STATUS_REDESIGNING (1u << 11)
#define HEAVEKIT_STATUS_BIAS_STEP (1u << 12)

typedef enum heavekit_result {
  HEAVEKIT_OK = 0,
  HEAVEKIT_ERROR_NULL = 1,            /* a null filter or options */
  HEAVEKIT_ERROR_BUILD_MISMATCH = 2,  /* the macros above differ from the implementation's */
  HEAVEKIT_ERROR_SAMPLE_RATE = 3,     /* sample_rate_hz not in [10, 1000] Hz */
  HEAVEKIT_ERROR_SIGMA2 = 4,          /* sigma2_m2_s3 not positive and finite */
  HEAVEKIT_ERROR_FAMILY = 5,          /* not a heavekit_family, or the higher order without its table */
  HEAVEKIT_ERROR_DELAY = 6            /* delay_s negative, or a delay without the delayed output built in */
} heavekit_result;

void heavekit_default_options(heavekit_options* options);
/* Validates the options (nothing is touched on an error) and starts the filter from rest. */
heavekit_result heavekit_init_checked(heavekit_filter* filter, const heavekit_options* options, size_t filter_bytes,
                                      size_t real_bytes, size_t fft_size, size_t delay_samples);
#define heavekit_init(filter, options)                                                                   \
  heavekit_init_checked((filter), (options), sizeof(heavekit_filter), sizeof(heavekit_real), HEAVEKIT_C_FFT_SIZE, \
                        HEAVEKIT_C_DELAY_SAMPLES)
/* One acceleration sample in, heave out. Bad samples are rejected and held (status says so). */
heavekit_output heavekit_step(heavekit_filter* filter, heavekit_real a_z_m_s2);
/* Back to the state after init (same options). */
void heavekit_reset(heavekit_filter* filter);
/* The last step's status, the sea state it estimates, and the longest delay this build holds. */
unsigned heavekit_status(const heavekit_filter* filter);
heavekit_real heavekit_omega_p_rad_s(const heavekit_filter* filter);
heavekit_real heavekit_amplitude_m(const heavekit_filter* filter);
heavekit_real heavekit_max_delay_s(heavekit_real sample_rate_hz);
/* The bytes of heavekit_filter the implementation uses (at most HEAVEKIT_FILTER_BYTES). */
size_t heavekit_filter_used_bytes(void);
/* Line 1 of the compiled-in table header: its generator and its input's hash. */
const char* heavekit_table_generated_by(void);

#ifdef __cplusplus
}
#endif

#endif /* HEAVEKIT_RUNTIME_H */
