/* The C interface as firmware written in C uses it, compiled as C99 with every warning an
 * error (tests/CMakeLists.txt). Reads reals from argv[1], runs heavekit_step on each with
 * the family argv[3] (3 pole-zero, 4 higher order) and the delayed output at D = 30 s,
 * writes per sample heave, heave rate, status, delayed heave, delayed status to argv[2].
 * Then checks what C++ cannot check for it: the init errors, and that reset starts over. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "heavekit_runtime.h"

static heavekit_filter filter;

typedef struct row {
  float heave_m, heave_rate_m_s;
  unsigned status;
  float delayed_heave_m;
  unsigned delayed_status;
} row;

static int fail(const char* what) {
  fprintf(stderr, "c_interface: %s\n", what);
  return 1;
}

int main(int argc, char** argv) {
  if (argc != 5) return fail("usage: c_interface input.f32 output.bin family sigma2");
  FILE* in = fopen(argv[1], "rb");
  if (!in) return fail("cannot read the input");
  fseek(in, 0, SEEK_END);
  const long bytes = ftell(in);
  fseek(in, 0, SEEK_SET);
  const size_t n = (size_t)bytes / sizeof(float);
  float* input = malloc(n * sizeof(float));
  row* rows = malloc(n * sizeof(row));
  if (!input || !rows || fread(input, sizeof(float), n, in) != n) return fail("cannot read the input");
  fclose(in);

  heavekit_options o;
  heavekit_default_options(&o);
  o.family = (heavekit_family)atoi(argv[3]);
  o.sigma2_m2_s3 = (float)atof(argv[4]);
  o.delay_s = 30.0f;
  if (heavekit_init(&filter, &o) != HEAVEKIT_OK) return fail("init refused good options");
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t k = 0; k < n; ++k) {
      const heavekit_output y = heavekit_step(&filter, input[k]);
      const row r = {y.heave_m, y.heave_rate_m_s, y.status, y.delayed_heave_m, y.delayed_status};
      if (pass == 0) rows[k] = r;
      else if (memcmp(&rows[k], &r, sizeof r) != 0) return fail("reset did not start over");
    }
    heavekit_reset(&filter);
  }
  FILE* out = fopen(argv[2], "wb");
  if (!out || fwrite(rows, sizeof(row), n, out) != n || fclose(out) != 0) return fail("cannot write the output");

  /* Bad options are refused, naming what is wrong, and leave the filter as it was. */
  heavekit_options bad = o;
  bad.sample_rate_hz = 0.0f;
  if (heavekit_init(&filter, &bad) != HEAVEKIT_ERROR_SAMPLE_RATE) return fail("a zero sample rate was taken");
  bad = o;
  bad.sigma2_m2_s3 = -1.0f;
  if (heavekit_init(&filter, &bad) != HEAVEKIT_ERROR_SIGMA2) return fail("a negative sigma2 was taken");
  bad = o;
  bad.family = (heavekit_family)7;
  if (heavekit_init(&filter, &bad) != HEAVEKIT_ERROR_FAMILY) return fail("family 7 was taken");
  bad = o;
  bad.delay_s = -1.0f;
  if (heavekit_init(&filter, &bad) != HEAVEKIT_ERROR_DELAY) return fail("a negative delay was taken");
  if (heavekit_init(NULL, &o) != HEAVEKIT_ERROR_NULL) return fail("a null filter was taken");
  if (heavekit_init_checked(&filter, &o, sizeof filter - 1, sizeof(heavekit_real), HEAVEKIT_C_FFT_SIZE,
                            HEAVEKIT_C_DELAY_SAMPLES) != HEAVEKIT_ERROR_BUILD_MISMATCH)
    return fail("a storage of another size was taken");
  {
    const heavekit_output y = heavekit_step(&filter, input[n - 1]);
    if (y.heave_m != y.heave_m) return fail("the filter was broken by a refused init");
  }
  printf("c_interface: %zu samples, storage %zu of %zu bytes, max delay %.1f s, table: %.40s\n", n,
         heavekit_filter_used_bytes(), sizeof(heavekit_filter), (double)heavekit_max_delay_s(100.0f),
         heavekit_table_generated_by());
  free(input);
  free(rows);
  return 0;
}
