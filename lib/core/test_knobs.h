/* The library's own test knobs, set per context: not installed, no stability promise (the unit tests include it). */
#ifndef TBLD_CORE_TEST_KNOBS_H
#define TBLD_CORE_TEST_KNOBS_H

#include "terrabld/context.h"

enum {
  TBLD_TEST_USTAR_BATCH_FACES = 1, /* U*'s batches of about this many faces (0: the default size) */
  TBLD_TEST_GREEDY_NO_AVX2 = 2,    /* 1: the adaptive terrain's rasteriser in its SSE2 version even on AVX2 */
  TBLD_TEST_UNION_JOIN_FACES = 3,  /* the union's joins with more faces than this on the side added fail (0: none) */
  TBLD_TEST_UNION_BIG_GROUP = 4,   /* the union makes groups of this many solids or more as trees (0: 64) */
  TBLD_TEST_UNION_STRICT = 5,      /* 1: the union checks every join in full (as before the check near the cuts) */
  TBLD_TEST_UNION_TRUST_JOINS = 6, /* 1: the union's check near the cuts tests the topology only (its full check
                                      of each group must then catch what it lets through) */
  TBLD_TEST_PIPE_LIMIT = 7         /* bytes a pipe or device may send to the mesh reader (0: 1 GiB) */
};

/* Sets test knob `knob` of ctx (and of the worker contexts made from it) to value. TBLD_EINVAL for an unknown
 * knob or a negative value. */
TBLD_API int tbld_test_set(tbld_context *ctx, int knob, long value);

#endif /* TBLD_CORE_TEST_KNOBS_H */
