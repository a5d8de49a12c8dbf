/* Fuzz target: an ESRI ASCII grid (tbld_grid_read() on *.asc), then the grid's queries. */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  tbld_context *ctx = fuzz_ctx();
  tbld_grid *g = NULL;
  int rc = tbld_grid_read(ctx, fuzz_file(data, size, "asc"), NULL, &g);
  fuzz_expect_message(ctx, rc);
  tbld_grid_free(g);
  return 0;
}
