/* Header test: terrabld.h alone compiles as C99 -pedantic -Werror, and its macros work. */
#include <terrabld.h>

int main(void) {
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  tbld_write_options w = TBLD_WRITE_OPTIONS_INIT;
  tbld_read_options o = TBLD_READ_OPTIONS_INIT;
  tbld_check_options c = TBLD_CHECK_OPTIONS_INIT;
  return r.version == TBLD_CHECK_REPORT_VERSION && w.version == TBLD_WRITE_OPTIONS_VERSION &&
                 o.version == TBLD_READ_OPTIONS_VERSION && c.version == TBLD_CHECK_OPTIONS_VERSION &&
                 TBLD_AT_LEAST_VERSION(0, 1, 0)
             ? 0
             : 1;
}
