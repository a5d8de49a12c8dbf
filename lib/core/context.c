/* The context: last error, log and progress callbacks, thread count; error strings; version. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "internal.h"
#include "test_knobs.h"

unsigned int tbld_version_number(void) { return TBLD_VERSION_NUMBER; }
const char *tbld_version_string(void) { return TBLD_VERSION_STRING; }

const char *tbld_strerror(int code) {
  switch (code) {
    case TBLD_OK: return "success";
    case TBLD_EINVAL: return "invalid argument";
    case TBLD_ENOMEM: return "out of memory";
    case TBLD_EIO: return "input/output error";
    case TBLD_EFORMAT: return "malformed data";
    case TBLD_EBUFS: return "buffer too small";
    case TBLD_EDEGENERATE: return "degenerate geometry";
    case TBLD_ENONMANIFOLD: return "non-manifold mesh";
    case TBLD_ECANCELED: return "canceled";
    case TBLD_EUNSUPPORTED: return "unsupported";
    case TBLD_EINTERNAL: return "internal error";
    case TBLD_ESELFINTERSECT: return "self-intersection";
    default: return "unknown error code";
  }
}

int tbld_context_new(tbld_context **out) {
  if (!out) return TBLD_EINVAL;
  *out = calloc(1, sizeof(tbld_context));
  if (!*out) return TBLD_ENOMEM;
  (*out)->log_level = TBLD_LOG_WARNING;
  return TBLD_OK;
}

void tbld_context_free(tbld_context *ctx) { free(ctx); }

int tbld_context_errcode(const tbld_context *ctx) { return ctx ? ctx->code : TBLD_EINVAL; }
const char *tbld_context_errmsg(const tbld_context *ctx) { return ctx ? ctx->msg : ""; }

void tbld_context_clear_error(tbld_context *ctx) {
  if (!ctx) return;
  ctx->code = TBLD_OK;
  ctx->msg[0] = '\0';
}

void tbld_context_set_log(tbld_context *ctx, tbld_log_fn fn, void *user, int max_level) {
  if (!ctx) return;
  ctx->log_fn = fn;
  ctx->log_user = user;
  ctx->log_level = max_level;
}

void tbld_context_set_progress(tbld_context *ctx, tbld_progress_fn fn, void *user) {
  if (!ctx) return;
  ctx->progress_fn = fn;
  ctx->progress_user = user;
}

int tbld_context_set_threads(tbld_context *ctx, int threads) {
  if (!ctx) return TBLD_EINVAL;
  if (threads < 0) return tbld__error(ctx, TBLD_EINVAL, "tbld_context_set_threads: %d is negative", threads);
  ctx->threads = threads;
  return tbld__ok(ctx);
}

int tbld_context_threads(const tbld_context *ctx) { return ctx ? ctx->threads : 0; }

void tbld_free(void *ptr) { free(ptr); }

int tbld__ok(tbld_context *ctx) {
  tbld_context_clear_error(ctx);
  return TBLD_OK;
}

int tbld__arg_error(tbld_context *ctx, const char *func, const char *what) {
  if (strstr(func, "__")) return tbld__error(ctx, TBLD_EINVAL, "%s", what);
  return tbld__error(ctx, TBLD_EINVAL, "%s: %s", func, what);
}

int tbld__error(tbld_context *ctx, int code, const char *fmt, ...) {
  if (!ctx) return code;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(ctx->msg, sizeof ctx->msg, fmt, ap);
  va_end(ap);
  ctx->code = code;
  if (ctx->log_fn && ctx->log_level >= TBLD_LOG_ERROR) ctx->log_fn(ctx->log_user, TBLD_LOG_ERROR, ctx->msg);
  return code;
}

void tbld__log(tbld_context *ctx, int level, const char *fmt, ...) {
  if (!ctx || !ctx->log_fn || level > ctx->log_level) return;
  char buf[TBLD_ERRMSG_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  ctx->log_fn(ctx->log_user, level, buf);
}

/* 1 is reported once, when the outermost stage ends: a callback may take it for the end. */
#define LAST_BEFORE_END 0.999

/* The stage running reports: the outermost one, or a part of it. */
static int reporting(const tbld_context *ctx) {
  return ctx->stage.depth == 1 || (ctx->stage.depth == 2 && ctx->stage.part);
}

int tbld__progress_on(const tbld_context *ctx) { return ctx && ctx->progress_fn && reporting(ctx); }

int tbld__progress(tbld_context *ctx, double f) {
  if (!tbld__progress_on(ctx)) return TBLD_OK;
  f = f < 0 ? 0 : f > 1 ? 1 : f;
  if (ctx->stage.depth == 2) f = ctx->stage.part_lo + (ctx->stage.part_hi - ctx->stage.part_lo) * f;
  if ((ctx->stage.depth == 2 || !ctx->stage.ending) && f > LAST_BEFORE_END) f = LAST_BEFORE_END;
  if (ctx->progress_fn(ctx->progress_user, f, ctx->stage.name))
    return tbld__error(ctx, TBLD_ECANCELED, "%s: canceled by the progress callback", ctx->stage.name);
  return TBLD_OK;
}

int tbld__progress_items(tbld_context *ctx, double lo, double hi, size_t done, size_t total) {
  if (done & 0xffff || !tbld__progress_on(ctx)) return TBLD_OK;
  return tbld__progress(ctx, lo + (hi - lo) * (total ? (double)done / (double)total : 0));
}

void tbld__progress_jobs(tbld_context *ctx, double lo, double hi) {
  if (ctx && reporting(ctx)) ctx->stage.jobs = 1, ctx->stage.lo = lo, ctx->stage.hi = hi;
}

void tbld__progress_part(tbld_context *ctx, double lo, double hi) {
  if (ctx && ctx->stage.depth == 1) ctx->stage.part_pending = 1, ctx->stage.part_lo = lo, ctx->stage.part_hi = hi;
}

int tbld__progress_take_jobs(tbld_context *ctx, double *lo, double *hi) {
  if (!tbld__progress_on(ctx) || !ctx->stage.jobs) return 0;
  ctx->stage.jobs = 0, *lo = ctx->stage.lo, *hi = ctx->stage.hi;
  return 1;
}

int tbld__stage_begin(tbld_context *ctx, const char *name) {
  if (!ctx) return TBLD_OK;
  if (ctx->stage.depth++ == 1) { /* inside the outermost stage: its part, if one was given */
    ctx->stage.part = ctx->stage.part_pending, ctx->stage.part_pending = 0;
    return TBLD_OK;
  }
  if (ctx->stage.depth > 1) return TBLD_OK;
  ctx->stage.name = name, ctx->stage.jobs = 0, ctx->stage.part = ctx->stage.part_pending = 0;
  return tbld__progress(ctx, 0);
}

int tbld__stage_end(tbld_context *ctx, int rc) {
  if (!ctx) return rc;
  if (reporting(ctx) && rc == TBLD_OK) {
    ctx->stage.ending = 1;
    rc = tbld__progress(ctx, 1);
    ctx->stage.ending = 0;
  }
  if (ctx->stage.depth == 2) ctx->stage.part = 0;
  if (ctx->stage.depth > 0 && --ctx->stage.depth == 0) ctx->stage.name = NULL;
  return rc;
}

void *tbld__malloc(size_t n, size_t size) {
  if (size && n > SIZE_MAX / size) return NULL;
  return malloc(n && size ? n * size : 1);
}

double tbld__now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void *tbld__calloc(size_t n, size_t size) { return calloc(n ? n : 1, size ? size : 1); }

char *tbld__strdup(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

int tbld_test_set(tbld_context *ctx, int knob, long value) {
  if (!ctx || value < 0) return TBLD_EINVAL;
  switch (knob) {
    case TBLD_TEST_USTAR_BATCH_FACES: ctx->test.batch_faces = value; return TBLD_OK;
    case TBLD_TEST_GREEDY_NO_AVX2: ctx->test.no_avx2 = value != 0; return TBLD_OK;
    case TBLD_TEST_UNION_JOIN_FACES: ctx->test.union_join_faces = value; return TBLD_OK;
    case TBLD_TEST_UNION_BIG_GROUP: ctx->test.union_big_group = value; return TBLD_OK;
    case TBLD_TEST_UNION_STRICT: ctx->test.union_strict = value; return TBLD_OK;
    case TBLD_TEST_UNION_TRUST_JOINS: ctx->test.union_trust_joins = value; return TBLD_OK;
    case TBLD_TEST_PIPE_LIMIT: ctx->test.pipe_limit = value; return TBLD_OK;
    default: return TBLD_EINVAL;
  }
}
