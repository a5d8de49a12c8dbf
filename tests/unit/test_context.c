/* The context: error state and messages, log and progress callbacks, cancellation, threads. */
#include "tbld_test.h"

static void errors_are_recorded_and_cleared(void **state) {
  tbld_context *ctx = *state;
  assert_int_equal(tbld_context_errcode(ctx), TBLD_OK);
  assert_string_equal(tbld_context_errmsg(ctx), "");
  tbld_mesh *m = NULL;
  const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint32_t bad[] = {0, 1, 5};
  assert_int_equal(tbld_mesh_new(ctx, xyz, 3, bad, 1, NULL, NULL, &m), TBLD_EINVAL);
  assert_null(m);
  assert_int_equal(tbld_context_errcode(ctx), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "triangle 0 uses vertex 5"));
  tbld_context_clear_error(ctx);
  assert_int_equal(tbld_context_errcode(ctx), TBLD_OK);
  /* a successful call clears the previous error too */
  assert_int_equal(tbld_mesh_new(ctx, xyz, 3, bad, 1, NULL, NULL, &m), TBLD_EINVAL);
  const uint32_t good[] = {0, 1, 2};
  assert_int_equal(tbld_mesh_new(ctx, xyz, 3, good, 1, NULL, NULL, &m), TBLD_OK);
  assert_string_equal(tbld_context_errmsg(ctx), "");
  tbld_mesh_free(m);
}

typedef struct { int calls, level; char last[256]; } logrec;
static void logger(void *user, int level, const char *msg) {
  logrec *r = user;
  r->calls++;
  r->level = level;
  snprintf(r->last, sizeof r->last, "%s", msg);
}

static void log_callback_gets_errors(void **state) {
  tbld_context *ctx = *state;
  logrec r = {0, -1, ""};
  tbld_context_set_log(ctx, logger, &r, TBLD_LOG_DEBUG);
  double nan_xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0.0 / 0.0};
  const uint32_t t[] = {0, 1, 2};
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_new(ctx, nan_xyz, 3, t, 1, NULL, NULL, &m), TBLD_EINVAL);
  assert_int_equal(r.calls, 1);
  assert_int_equal(r.level, TBLD_LOG_ERROR);
  assert_non_null(strstr(r.last, "vertex 2 has a non-finite coordinate"));
  tbld_context_set_log(ctx, NULL, NULL, 0);
  assert_int_equal(tbld_mesh_new(ctx, nan_xyz, 3, t, 1, NULL, NULL, &m), TBLD_EINVAL);
  assert_int_equal(r.calls, 1);
}

typedef struct { int calls; double last; int stop_after; } progrec;
static int progress(void *user, double f, const char *stage) {
  progrec *p = user;
  assert_non_null(stage);
  assert_true(f >= 0 && f <= 1);
  assert_true(f >= p->last);
  p->last = f;
  return ++p->calls >= p->stop_after;
}

static void progress_reports_and_cancels(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = tt_cube(ctx, 12);
  progrec p = {0, 0, 1000};
  tbld_context_set_progress(ctx, progress, &p);
  tbld_check_report rep = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, m, NULL, &rep), TBLD_OK);
  assert_true(p.calls >= 3);
  assert_true(p.last == 1.0);
  progrec stop = {0, 0, 2};
  tbld_context_set_progress(ctx, progress, &stop);
  assert_int_equal(tbld_mesh_check(ctx, m, NULL, &rep), TBLD_ECANCELED);
  assert_int_equal(tbld_context_errcode(ctx), TBLD_ECANCELED);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "canceled"));
  assert_int_equal(stop.calls, 2);
  tbld_mesh_free(m);
}

static void threads_setting(void **state) {
  tbld_context *ctx = *state;
  assert_int_equal(tbld_context_threads(ctx), 0);
  assert_int_equal(tbld_context_set_threads(ctx, 2), TBLD_OK);
  assert_int_equal(tbld_context_threads(ctx), 2);
  assert_int_equal(tbld_context_set_threads(ctx, -1), TBLD_EINVAL);
  assert_int_equal(tbld_context_threads(ctx), 2);
}

/* The private test knobs: known ones take values of 0 or more; anything else is refused. */
static void test_knobs(void **state) {
  tbld_context *ctx = *state;
  assert_int_equal(tbld_test_set(ctx, TBLD_TEST_USTAR_BATCH_FACES, 40), TBLD_OK);
  assert_int_equal(tbld_test_set(ctx, TBLD_TEST_USTAR_BATCH_FACES, 0), TBLD_OK);
  assert_int_equal(tbld_test_set(ctx, TBLD_TEST_GREEDY_NO_AVX2, 1), TBLD_OK);
  assert_int_equal(tbld_test_set(ctx, TBLD_TEST_GREEDY_NO_AVX2, 0), TBLD_OK);
  assert_int_equal(tbld_test_set(ctx, TBLD_TEST_USTAR_BATCH_FACES, -1), TBLD_EINVAL);
  assert_int_equal(tbld_test_set(ctx, 99, 1), TBLD_EINVAL);
  assert_int_equal(tbld_test_set(NULL, TBLD_TEST_GREEDY_NO_AVX2, 1), TBLD_EINVAL);
}

static void null_safety(void **state) {
  (void)state;
  tbld_context_free(NULL);
  tbld_mesh_free(NULL);
  tbld_lists_free(NULL);
  tbld_locator_free(NULL);
  tbld_free(NULL);
  assert_int_equal(tbld_context_new(NULL), TBLD_EINVAL);
  assert_int_equal(tbld_context_errcode(NULL), TBLD_EINVAL);
  assert_string_equal(tbld_context_errmsg(NULL), "");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      TT(errors_are_recorded_and_cleared), TT(log_callback_gets_errors), TT(progress_reports_and_cancels),
      TT(threads_setting), TT(test_knobs), TT(null_safety),
  };
  return cmocka_run_group_tests_name("context", tests, NULL, NULL);
}
