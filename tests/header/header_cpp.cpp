// Header test: terrabld.h alone compiles as C++ (-pedantic -Werror) with C linkage.
#include <terrabld.h>

int main() {
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  tbld_context *ctx = nullptr;
  if (tbld_context_new(&ctx) != TBLD_OK) return 1;
  tbld_context_free(ctx);
  return r.version == TBLD_CHECK_REPORT_VERSION ? 0 : 1;
}
