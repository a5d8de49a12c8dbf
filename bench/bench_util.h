/* What the C benchmarks share: a monotonic clock and leaving on a library error. */
#ifndef TBLD_BENCH_UTIL_H
#define TBLD_BENCH_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <terrabld.h>

/* Seconds on a monotonic clock. */
static inline double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Prints "prog: what: the context's message" and exits with 2. */
static inline void bench_die(const char *prog, tbld_context *ctx, const char *what) {
  fprintf(stderr, "%s: %s: %s\n", prog, what, tbld_context_errmsg(ctx));
  exit(2);
}

#endif
