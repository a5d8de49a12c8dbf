/* Fuzz target: tbld_footprints_add() on rings drawn from the input (crossing, touching, repeated, NaN), then
 * the accessors over what was kept. */
#include "fuzz.h"

#define MAX_RINGS 4
#define MAX_POINTS 24

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  tbld_context *ctx = fuzz_ctx();
  fuzz_cursor c = {data, size};
  tbld_footprints *fp = NULL;
  if (tbld_footprints_new(ctx, NULL, &fp) != TBLD_OK) abort();
  double xy[2 * MAX_RINGS * MAX_POINTS];
  while (c.n) {
    size_t sizes[MAX_RINGS], nrings = 1 + fuzz_byte(&c) % MAX_RINGS, total = 0;
    for (size_t r = 0; r < nrings; r++) {
      sizes[r] = fuzz_byte(&c) % (MAX_POINTS + 1);
      for (size_t k = 0; k < 2 * sizes[r]; k++) xy[2 * total + k] = fuzz_coord(&c);
      total += sizes[r];
    }
    double height = fuzz_coord(&c) * 8, min_height = fuzz_byte(&c) < 32 ? fuzz_coord(&c) : 0;
    int rc = tbld_footprints_add(ctx, fp, "f", xy, sizes, nrings, height, min_height);
    fuzz_expect_message(ctx, rc);
  }
  double sum = 0;
  for (size_t i = 0; i < tbld_footprints_count(ctx, fp); i++)
    for (size_t r = 0; r < tbld_footprints_num_rings(ctx, fp, i); r++) {
      size_t n = 0;
      const double *p = tbld_footprints_ring(ctx, fp, i, r, &n);
      if (n < 3) abort(); /* a kept ring has at least three points */
      for (size_t k = 0; k < 2 * n; k++) sum += p[k];
    }
  if (sum != sum) abort(); /* kept coordinates are finite */
  tbld_footprints_free(fp);
  return 0;
}
