/* A heave firmware in C99 on the C interface (heavekit_runtime.h), the one program behind
 * every figure of `make embedded`. It reads a record (a_z samples with gravity, from
 * heavekit_record), runs the bare cascade and then the whole adaptive filter with its
 * delayed output for each family this build carries (and the pole-zero filter without
 * it: realtime_pole_zero), and, built with FIRMWARE_OBSERVER, the observer family with its
 * fixed-lag smoother at D = 5 s (observer_pass.h; the sample's work is timed as the rest,
 * its re-designs, run after the sample as a main loop would, apart: design_*), writes the
 * heave it gets to heave_<family>.bin, and prints one line per pass of instruction counts:
 *
 *   pass=<name> samples=<n> ticks_total=<t> ticks_worst=<w> worst_sample=<k> status_or=<s>
 *
 * Ticks are board_ticks() (board.h); embedded.sh turns them into instructions. Built for
 * the host too (board_host.c): the same code, the reference the QEMU runs are compared with. */
#include <stdint.h>
#include <string.h>

#include "board.h"
#include "cascade.h"
#include "heavekit_runtime.h"
#ifdef FIRMWARE_OBSERVER
#include "observer_pass.h"
#endif

#ifndef FIRMWARE_DELAY_S
#define FIRMWARE_DELAY_S 30
#endif
#define CHUNK 256

typedef struct record_header {
  char magic[8]; /* "HKREC01" */
  uint32_t count;
  uint32_t real_bytes;
  float sample_rate_hz;
  float sigma2_m2_s3;
  float omega_p_rad_s; /* the sea's, for the bare cascade's one design */
  float amplitude_m;
} record_header;

static heavekit_filter filter; /* the caller's storage: here, static */
static heavekit_real input[CHUNK];
static heavekit_real output[2 * CHUNK];

static char* append_text(char* out, const char* text) {
  while (*text) *out++ = *text++;
  return out;
}

static char* append_unsigned(char* out, uint64_t value) {
  char digits[24];
  int n = 0;
  do {
    digits[n++] = (char)('0' + (int)(value % 10u));
    value /= 10u;
  } while (value);
  while (n) *out++ = digits[--n];
  return out;
}

static void print_pair(const char* key, uint64_t value) {
  char line[64];
  char* p = append_text(line, key);
  p = append_unsigned(p, value);
  *p++ = ' ';
  *p = 0;
  board_print(line);
}

static int open_record(record_header* h) {
  const int in = board_open("record.bin", 0);
  if (in < 0) return -1;
  if (board_read(in, h, sizeof *h) != (long)sizeof *h || memcmp(h->magic, "HKREC01", 8) != 0 ||
      h->real_bytes != sizeof(heavekit_real)) {
    board_print("firmware: record.bin is not a record of this build's reals\n");
    board_close(in);
    return -1;
  }
  return in;
}

#define OBSERVER_PASS 100 /* the observer family with its smoother (observer_pass.h), as a pass's family */

/* family < 0: the bare cascade of -family - 1; delay_s 0: the real-time output alone. */
static int run_pass(const char* name, int family, int delay_s, const char* out_name) {
  record_header h;
  const int in = open_record(&h);
  if (in < 0) return 1;
  const int out = out_name ? board_open(out_name, 1) : -1;
  if (family == OBSERVER_PASS) {
#ifdef FIRMWARE_OBSERVER
    observer_start(h.sample_rate_hz, h.sigma2_m2_s3);
#else
    return 1;
#endif
  } else if (family >= 0) {
    heavekit_options o;
    heavekit_default_options(&o);
    o.sample_rate_hz = h.sample_rate_hz;
    o.sigma2_m2_s3 = h.sigma2_m2_s3;
    o.family = (heavekit_family)family;
    o.delay_s = (heavekit_real)delay_s;
    if (heavekit_init(&filter, &o) != HEAVEKIT_OK) {
      board_print("firmware: heavekit_init refused the options\n");
      return 1;
    }
  } else if (cascade_start((heavekit_family)(-family - 1), h.sample_rate_hz, h.omega_p_rad_s, h.amplitude_m,
                           h.sigma2_m2_s3) != 0) {
    board_print("firmware: the table has no such family\n");
    return 1;
  }
  const heavekit_real g = (heavekit_real)9.80665;
  uint64_t total = 0;
  uint32_t worst = 0, worst_at = 0, k = 0;
  unsigned status_or = 0;
  uint64_t design_total = 0; /* the observer's re-designs, run between samples (its worker) */
  uint32_t designs = 0, design_worst = 0;
  /* The counter's own cost: two reads back to back. */
  const unsigned long c0 = board_ticks();
  const uint32_t overhead = (uint32_t)(board_ticks() - c0);
  for (;;) {
    const long got = board_read(in, input, sizeof input);
    const long n = got / (long)sizeof(heavekit_real);
    if (n <= 0) break;
    for (long i = 0; i < n; ++i, ++k) {
      heavekit_real heave = 0, late = 0;
      const unsigned long t0 = board_ticks();
      if (family == OBSERVER_PASS) {
#ifdef FIRMWARE_OBSERVER
        status_or |= observer_step(input[i], &heave, &late);
#endif
      } else if (family >= 0) {
        const heavekit_output y = heavekit_step(&filter, input[i]);
        heave = y.heave_m;
        late = y.delayed_heave_m;
        status_or |= y.status;
      } else {
        heave = cascade_step(input[i] - g);
      }
      const uint32_t dt = (uint32_t)(board_ticks() - t0) - overhead;
      total += dt;
      if (dt > worst) {
        worst = dt;
        worst_at = k;
      }
#ifdef FIRMWARE_OBSERVER
      if (family == OBSERVER_PASS) { /* the main loop's share: a waiting re-design, after the sample */
        const unsigned long d0 = board_ticks();
        if (observer_run_design()) {
          const uint32_t held = (uint32_t)(board_ticks() - d0) - overhead;
          design_total += held;
          ++designs;
          if (held > design_worst) design_worst = held;
        }
      }
#endif
      output[2 * i] = heave;
      output[2 * i + 1] = late;
    }
    if (out >= 0) board_write(out, output, (size_t)n * 2 * sizeof(heavekit_real));
  }
  board_close(in);
  if (out >= 0) board_close(out);
  board_print("pass=");
  board_print(name);
  board_print(" ");
  print_pair("samples=", k);
  print_pair("ticks_total=", total);
  print_pair("ticks_worst=", worst);
  print_pair("worst_sample=", worst_at);
  print_pair("status_or=", status_or);
  print_pair("stack_bytes=", board_stack_used_bytes());
  if (designs) {
    print_pair("designs=", designs);
    print_pair("design_ticks_total=", design_total);
    print_pair("design_ticks_worst=", design_worst);
  }
  board_print("\n");
  return k == h.count ? 0 : 1;
}

int main(void) {
  int failed = 0;
  print_pair("calibration ticks_per_2M_instructions=", board_calibration_ticks());
  board_print("\n");
  failed |= run_pass("cascade_pole_zero", -HEAVEKIT_POLE_ZERO - 1, 0, 0);
  failed |= run_pass("realtime_pole_zero", HEAVEKIT_POLE_ZERO, 0, 0);
  failed |= run_pass("adaptive_pole_zero", HEAVEKIT_POLE_ZERO, FIRMWARE_DELAY_S, "heave_pole_zero.bin");
#ifdef FIRMWARE_OBSERVER
  failed |= run_pass("observer", OBSERVER_PASS, 0, "heave_observer.bin");
#endif
#ifdef HEAVEKIT_HIGHER_ORDER_HEADER
  failed |= run_pass("cascade_higher_order", -HEAVEKIT_HIGHER_ORDER - 1, 0, 0);
  failed |= run_pass("adaptive_higher_order", HEAVEKIT_HIGHER_ORDER, FIRMWARE_DELAY_S, "heave_higher_order.bin");
#endif
  board_print(failed ? "firmware: FAILED\n" : "firmware: done\n");
  return failed;
}
