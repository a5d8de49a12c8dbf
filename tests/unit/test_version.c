/* Version macros against the loaded library, and the fixed values of the error codes. */
#include "tbld_test.h"

static void header_matches_library(void **state) {
  (void)state;
  assert_int_equal(tbld_version_number(), TBLD_VERSION_NUMBER);
  assert_string_equal(tbld_version_string(), TBLD_VERSION_STRING);
  char buf[32];
  snprintf(buf, sizeof buf, "%d.%d.%d", TBLD_VERSION_MAJOR, TBLD_VERSION_MINOR, TBLD_VERSION_PATCH);
  assert_string_equal(buf, tbld_version_string());
  assert_true(TBLD_AT_LEAST_VERSION(0, 1, 0));
  assert_false(TBLD_AT_LEAST_VERSION(TBLD_VERSION_MAJOR + 1, 0, 0));
}

static void error_codes_are_pinned(void **state) {
  (void)state;
  /* these values are ABI: they never change */
  assert_int_equal(TBLD_OK, 0);
  assert_int_equal(TBLD_EINVAL, -1);
  assert_int_equal(TBLD_ENOMEM, -2);
  assert_int_equal(TBLD_EIO, -3);
  assert_int_equal(TBLD_EFORMAT, -4);
  assert_int_equal(TBLD_EBUFS, -5);
  assert_int_equal(TBLD_EDEGENERATE, -6);
  assert_int_equal(TBLD_ENONMANIFOLD, -7);
  assert_int_equal(TBLD_ECANCELED, -8);
  assert_int_equal(TBLD_EUNSUPPORTED, -9);
  assert_int_equal(TBLD_EINTERNAL, -10);
  assert_int_equal(TBLD_ESELFINTERSECT, -11);
  assert_int_equal(TBLD_LABEL_TERRAIN, 1);
  assert_int_equal(TBLD_LABEL_WALL, 2);
  assert_int_equal(TBLD_LABEL_ROOF, 3);
  assert_int_equal(TBLD_LABEL_BASE, 4);
}

static void strerror_names_every_code(void **state) {
  (void)state;
  for (int c = 0; c >= TBLD_ESELFINTERSECT; c--) {
    const char *s = tbld_strerror(c);
    assert_non_null(s);
    assert_string_not_equal(s, "unknown error code");
  }
  assert_string_equal(tbld_strerror(-999), "unknown error code");
  assert_string_equal(tbld_strerror(TBLD_EFORMAT), "malformed data");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(header_matches_library),
      cmocka_unit_test(error_codes_are_pinned),
      cmocka_unit_test(strerror_names_every_code),
  };
  return cmocka_run_group_tests_name("version", tests, NULL, NULL);
}
