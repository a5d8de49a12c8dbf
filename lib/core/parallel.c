/* Jobs on worker threads: as many as the context allows (0: the online cores), each with its own context. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "internal.h"

/* The log lines of one job, replayed on the caller's context in job order once all are done. */
typedef struct {
  int *level;
  char **msg;
  size_t n, cap;
} job_log;

static void keep_line(void *user, int level, const char *msg) {
  job_log *l = user;
  void **const p[] = {(void **)&l->level, (void **)&l->msg};
  const size_t elem[] = {sizeof *l->level, sizeof *l->msg};
  if (!tbld__grow_arrays(&l->cap, l->n + 1, p, elem, 2)) return; /* a line lost to a lack of memory */
  char *d = tbld__strdup(msg);
  if (d) l->level[l->n] = level, l->msg[l->n++] = d;
}

typedef struct {
  pthread_mutex_t lock;
  size_t next, njobs;
  int (*job)(tbld_context *, size_t, void *);
  void *user;
  int *rc;                /* per job */
  tbld_context **ctx;     /* per worker */
  size_t *failed_at;      /* per worker: the first job that failed there */
  job_log *logs;          /* per job, when the caller logs */
  tbld_context *caller;   /* when it reports progress: the jobs done, from this thread (worker 0), into [lo, hi] */
  double lo, hi;
  size_t done;
  int canceled;
} pool;

static void *worker(void *arg) {
  void **a = arg;
  pool *p = a[0];
  size_t w = (size_t)(uintptr_t)a[1];
  p->failed_at[w] = SIZE_MAX;
  for (;;) {
    pthread_mutex_lock(&p->lock);
    size_t i = p->next < p->njobs ? p->next++ : SIZE_MAX;
    pthread_mutex_unlock(&p->lock);
    if (i == SIZE_MAX) break;
    if (p->logs) tbld_context_set_log(p->ctx[w], keep_line, &p->logs[i], p->ctx[w]->log_level);
    p->rc[i] = p->job(p->ctx[w], i, p->user);
    size_t done = 0;
    if (p->caller) { /* the jobs done, counted only when they are reported */
      pthread_mutex_lock(&p->lock);
      done = ++p->done;
      pthread_mutex_unlock(&p->lock);
    }
    double f = p->lo + (p->hi - p->lo) * (double)done / (double)p->njobs;
    if (w == 0 && p->caller && p->rc[i] == TBLD_OK && tbld__progress(p->caller, f) != TBLD_OK) {
      p->canceled = 1;
      pthread_mutex_lock(&p->lock);
      p->next = p->njobs;
      pthread_mutex_unlock(&p->lock);
      break;
    }
    if (p->rc[i] != TBLD_OK) {
      p->failed_at[w] = i;
      pthread_mutex_lock(&p->lock);
      p->next = p->njobs; /* the others stop after their current job */
      pthread_mutex_unlock(&p->lock);
      break;
    }
  }
  return NULL;
}

int tbld__parallel(tbld_context *ctx, size_t njobs, int (*job)(tbld_context *, size_t, void *), void *user) {
  double lo = 0, hi = 1;
  int report = tbld__progress_take_jobs(ctx, &lo, &hi);
  if (!njobs) return TBLD_OK;
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  size_t nt = ctx->threads > 0 ? (size_t)ctx->threads : cores > 0 ? (size_t)cores : 1;
  if (nt > njobs) nt = njobs;
  if (nt > 64) nt = 64;
  pool p;
  memset(&p, 0, sizeof p);
  p.njobs = njobs, p.job = job, p.user = user, p.caller = report ? ctx : NULL, p.lo = lo, p.hi = hi;
  p.rc = tbld__calloc(njobs, sizeof(int));
  p.ctx = tbld__calloc(nt, sizeof(tbld_context *));
  p.failed_at = tbld__calloc(nt, sizeof(size_t));
  pthread_t *th = tbld__calloc(nt, sizeof(pthread_t));
  void *(*args)[2] = tbld__calloc(nt, sizeof *args);
  if (ctx->log_fn) p.logs = tbld__calloc(njobs, sizeof(job_log));
  int rc = p.rc && p.ctx && p.failed_at && th && args && (p.logs || !ctx->log_fn) ? TBLD_OK : TBLD_ENOMEM;
  for (size_t w = 0; w < nt && rc == TBLD_OK; w++) rc = tbld_context_new(&p.ctx[w]);
  if (rc != TBLD_OK || pthread_mutex_init(&p.lock, NULL) != 0) {
    for (size_t w = 0; p.ctx && w < nt; w++) tbld_context_free(p.ctx[w]);
    free(p.rc), free(p.ctx), free(p.failed_at), free(th), free(args), free(p.logs);
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory starting %zu worker threads", nt);
  }
  size_t started = 0;
  for (size_t w = 0; w < nt; w++) {
    p.ctx[w]->threads = 1;
    p.ctx[w]->log_level = ctx->log_level;
    p.ctx[w]->test = ctx->test;
    args[w][0] = &p, args[w][1] = (void *)(uintptr_t)w;
    if (w == 0 || pthread_create(&th[w], NULL, worker, args[w]) == 0) started = w + 1;
    else break;
  }
  worker(args[0]); /* this thread is worker 0 */
  for (size_t w = 1; w < started; w++) pthread_join(th[w], NULL);
  pthread_mutex_destroy(&p.lock);
  /* the error of the lowest failed job, so the message does not depend on the threads' timing */
  size_t first = SIZE_MAX, fw = 0;
  for (size_t w = 0; w < started; w++)
    if (p.failed_at[w] < first) first = p.failed_at[w], fw = w;
  for (size_t i = 0; p.logs && i < njobs; i++) { /* the jobs' log lines, in job order */
    for (size_t k = 0; k < p.logs[i].n; k++) {
      tbld__log(ctx, p.logs[i].level[k], "%s", p.logs[i].msg[k]);
      free(p.logs[i].msg[k]);
    }
    free(p.logs[i].level), free(p.logs[i].msg);
  }
  free(p.logs);
  rc = p.canceled ? TBLD_ECANCELED : TBLD_OK; /* the caller's context says so already */
  if (first != SIZE_MAX && !p.canceled) rc = tbld__error(ctx, p.rc[first], "%s", p.ctx[fw]->msg);
  for (size_t w = 0; w < nt; w++) tbld_context_free(p.ctx[w]);
  free(p.rc), free(p.ctx), free(p.failed_at), free(th), free(args);
  return rc;
}
