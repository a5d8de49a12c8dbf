/* What the contour targets share: read a file, walk every polyline, write it as text and read it back. */
#ifndef TBLD_FUZZ_CONTOURS_H
#define TBLD_FUZZ_CONTOURS_H
#include <math.h>

#include "fuzz.h"

/* Touches every point (so a short array shows under the sanitizers) and sums them. */
static inline double fuzz_walk_contours(tbld_context *ctx, const tbld_contours *c) {
  double sum = 0;
  for (size_t i = 0; i < tbld_contours_count(ctx, c); i++) {
    size_t n = 0;
    const double *p = tbld_contours_points(ctx, c, i, &n);
    for (size_t k = 0; k < 3 * n; k++) sum += p[k];
    sum += tbld_contours_elevation(ctx, c, i) + tbld_contours_is_closed(ctx, c, i);
  }
  size_t ns = 0;
  const double *s = tbld_contours_spots(ctx, c, &ns);
  for (size_t k = 0; k < 3 * ns; k++) sum += s[k];
  return sum;
}

static inline void fuzz_read_contours(const uint8_t *data, size_t size, const char *ext) {
  tbld_context *ctx = fuzz_ctx();
  const char *path = fuzz_file(data, size, ext);
  tbld_contours *c = NULL, *back = NULL;
  int rc = tbld_contours_read(ctx, path, NULL, &c);
  fuzz_expect_message(ctx, rc);
  if (rc == TBLD_OK) {
    if (isnan(fuzz_walk_contours(ctx, c))) abort(); /* accepted contours are finite */
    char out[600];
    snprintf(out, sizeof out, "%s.back.txt", path);
    if (tbld_contours_write(ctx, c, out, TBLD_CONTOURS_TEXT, NULL) != TBLD_OK ||
        tbld_contours_read(ctx, out, NULL, &back) != TBLD_OK ||
        tbld_contours_count(ctx, back) != tbld_contours_count(ctx, c)) {
      fprintf(stderr, "fuzz: accepted contours do not survive the text format: %s\n", tbld_context_errmsg(ctx));
      abort();
    }
    unlink(out);
  }
  tbld_contours_free(back);
  tbld_contours_free(c);
}
#endif
