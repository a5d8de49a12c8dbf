/* What every fuzz target shares: one quiet context, the input as a scratch file, and a byte cursor that
 * turns the input into counts and coordinates for the array entry points. */
#ifndef TBLD_FUZZ_H
#define TBLD_FUZZ_H
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <terrabld.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char fuzz_path[512];

static inline void fuzz_cleanup(void) {
  if (fuzz_path[0]) unlink(fuzz_path);
}

/* One context for the whole run, logging nothing (a fuzzer prints only what goes wrong). */
static inline tbld_context *fuzz_ctx(void) {
  static tbld_context *ctx;
  if (!ctx) {
    if (tbld_context_new(&ctx) != TBLD_OK) abort();
    tbld_context_set_log(ctx, NULL, NULL, 0);
    tbld_context_set_threads(ctx, 1);
  }
  tbld_context_clear_error(ctx);
  return ctx;
}

/* Writes the input to this process's scratch file named *.ext (in $TMPDIR, else /dev/shm, else /tmp). */
static inline const char *fuzz_file(const uint8_t *data, size_t size, const char *ext) {
  if (!fuzz_path[0]) {
    const char *dir = getenv("TMPDIR");
    if (!dir || !*dir) dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(fuzz_path, sizeof fuzz_path, "%s/tbld-fuzz-%ld.%s", dir, (long)getpid(), ext);
    atexit(fuzz_cleanup);
  }
  FILE *f = fopen(fuzz_path, "wb");
  if (!f || (size && fwrite(data, 1, size, f) != size) || fclose(f) != 0) abort();
  return fuzz_path;
}

/* Reads values off the input; past its end every value is 0. */
typedef struct {
  const uint8_t *p;
  size_t n;
} fuzz_cursor;

static inline unsigned fuzz_byte(fuzz_cursor *c) {
  if (!c->n) return 0;
  c->n--;
  return *c->p++;
}

/* A coordinate: mostly small integers (so that points coincide, edges cross and rings touch), sometimes
 * any double the next eight bytes spell (NaN, infinities, 1e308, subnormals). */
static inline double fuzz_coord(fuzz_cursor *c) {
  unsigned b = fuzz_byte(c);
  if (b < 0xf0) return (double)((int)(b % 64) - 32) + (b >= 0xc0 ? 0.5 : 0.0);
  double d = 0;
  unsigned char raw[8] = {0};
  for (int i = 0; i < 8; i++) raw[i] = (unsigned char)fuzz_byte(c);
  memcpy(&d, raw, sizeof d);
  return d;
}

/* Every public reader must either succeed or fail with an error code and a message. */
static inline void fuzz_expect_message(tbld_context *ctx, int rc) {
  if (rc != TBLD_OK && !*tbld_context_errmsg(ctx)) {
    fprintf(stderr, "fuzz: error %d without a message\n", rc);
    abort();
  }
}
#endif
